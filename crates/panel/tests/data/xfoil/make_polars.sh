#!/usr/bin/env bash
# Reference polars from XFoil 6.97 (the public snapshot github.com/RobotLocomotion/xfoil, commit
# d11a154, built with gfortran 12 and cmake: `mkdir build && cd build && cmake .. && make`), for
# the section solver's validation (crates/panel/tests/section_polars.rs): NACA 0012, 2412 and 4412
# at Re 2e5, 1e6 and 3e6, Mach 0, N_crit 9, free transition, 160 panels (XFoil's PANE default),
# alpha from -6 to 12 degrees by 1, each point started from the last (ASEQ).
#
#   XFOIL=/path/to/xfoil bash make_polars.sh
set -euo pipefail
cd "$(dirname "$0")"
xfoil=${XFOIL:-xfoil}
for naca in 0012 2412 4412; do
  for re in 2e5 1e6 3e6; do
    out="naca${naca}_re${re}.txt"
    rm -f "$out"
    # Graphics off; the section; its default panelling; viscous at Re; N_crit 9; the sequence.
    "$xfoil" > /dev/null <<XF
PLOP
G F

NACA $naca
PANE
OPER
VISC $re
VPAR
N 9

ITER 300
PACC
$out

ASEQ 0 12 1
INIT
ASEQ 0 -6 -1
PACC

QUIT
XF
  done
done
