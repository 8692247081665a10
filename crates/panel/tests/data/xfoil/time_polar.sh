#!/usr/bin/env bash
# Wall time of a 30-point polar (NACA 2412, Re 1e6, N_crit 9, alpha -3 to 11.5 by 0.5) by XFoil 6.97
# (built as make_polars.sh says) and by `morph polar`, alternately, three runs each, whole
# processes (XFoil's with its console output to /dev/null).
#
#   XFOIL=/path/to/xfoil MORPH=/path/to/morph bash time_polar.sh
set -euo pipefail
xfoil=${XFOIL:-xfoil}
morph=${MORPH:-morph}
dir=$(mktemp -d)
for run in 1 2 3; do
  start=$(date +%s.%N)
  "$xfoil" > /dev/null 2>&1 <<XF
PLOP
G F

NACA 2412
PANE
OPER
VISC 1e6
VPAR
N 9

ITER 300
ASEQ -3 11.5 0.5

QUIT
XF
  middle=$(date +%s.%N)
  "$morph" polar --naca 2412 --re 1e6 --alpha-from -3 --alpha-to 11.5 --alpha-step 0.5 --out "$dir/polar.csv"
  end=$(date +%s.%N)
  python3 -c "x, m = $middle - $start, $end - $middle; print(f'run $run: XFoil {x:.3f} s, morph polar {m:.3f} s, ratio {x / m:.1f}')"
done
rm -rf "$dir"
