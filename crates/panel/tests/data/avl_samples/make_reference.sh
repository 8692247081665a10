#!/usr/bin/env bash
# AVL's own results on its sample files: for each NAME.avl, NAME_alphaA_betaB.txt at the two
# conditions below, AVL's total forces and stability-axis derivatives (OPER, X, ST).
#
# AVL 3.32 built from the public source snapshot (RobotLocomotion/avl, commit b67837f; cmake, make,
# gfortran 12 from Debian), run in this folder so that AFILE/BFIL names resolve:
#     AVL=/path/to/avl bash make_reference.sh
set -euo pipefail
cd "$(dirname "$0")"
AVL=${AVL:-avl}

# Runs AVL on the commands in $1 and keeps the print after its last ST in file $2: its total
# forces and its derivatives, through the neutral point.
st_print() {
  printf "$1" | timeout 60 "$AVL" > /tmp/avl_full.txt 2>&1 || true
  python3 - "$2" <<'PY'
import sys
text = open("/tmp/avl_full.txt", errors="replace").read()
start = text.rfind(" Vortex Lattice Output -- Total Forces")
end = text.find("Neutral point", start)
if start < 0 or end < 0:
    sys.exit(f"no ST print for {sys.argv[1]}")
end = text.find("\n", end)
open(sys.argv[1], "w").write(text[start:end + 1])
PY
}

for file in *.avl; do
  name=${file%.avl}
  for case in "3 2" "6 -4"; do
    set -- $case
    out="${name}_alpha${1}_beta${2}.txt"
    st_print "LOAD $file\nOPER\nA A $1\nB B $2\nX\nST\n\nQUIT\n" "$out"
  done
done
# The half models (IYsym = 1: ellip, ellip2, testcd, testdes) also at β = 0: at β ≠ 0 AVL's half
# model is a half wing in sideslip beside a mirror wall, not an aircraft in sideslip.
for name in ellip ellip2 testcd testdes; do
  for alpha in 3 6; do
    out="${name}_alpha${alpha}_beta0.txt"
    st_print "LOAD $name.avl\nOPER\nA A $alpha\nX\nST\n\nQUIT\n" "$out"
  done
done
# The Prandtl–Glauert cases: the 737 at Mach 0.3 and 0.6 and the square wing at 0.5 (OPER's
# parameter menu M, then MN), at both conditions.
for mach_case in "b737 0.3" "b737 0.6" "square 0.5"; do
  set -- $mach_case
  name=$1 mach=$2
  for case in "3 2" "6 -4"; do
    set -- $case
    out="${name}_mach${mach}_alpha${1}_beta${2}.txt"
    st_print "LOAD $name.avl\nOPER\nM\nMN $mach\n\nA A $1\nB B $2\nX\nST\n\nQUIT\n" "$out"
  done
done
# AVL's strip table (FS) at α = 3° of vanilla.avl (the strip loads) and testcd.avl (its CDCL
# polar: each strip's viscous cd).
for name in vanilla testcd; do
  printf "LOAD $name.avl\nOPER\nA A 3\nX\nFS\n\nQUIT\n" | timeout 60 "$AVL" > /tmp/avl_full.txt 2>&1 || true
  sed -n "/Surface and Strip Forces by surface/,/^ ------/p" /tmp/avl_full.txt | sed "$ d" > "${name}_strips_alpha3.txt"
done
# AVL's solution of every run case of every run file (CASE, then each case selected and executed).
for run in *.run; do
  name=${run%.run}
  n=$(grep -c "Run case" "$run")
  cmds="LOAD $name.avl\nCASE $run\nOPER\n"
  for i in $(seq 1 "$n"); do cmds="$cmds$i\nX\n"; done
  printf "${cmds}\nQUIT\n" | timeout 60 "$AVL" 2>/dev/null | sed -n "/Vortex Lattice Output -- Total Forces/,/^ ------/p" > "${name}_run.txt" || true
done
# AVL's MODE about run case 1 (and the rest) of every sample with a mass and a run file, graphics
# off (PLOP G), the run file's own mass properties (CASE after MSET, as AVL applies them).
for run in *.run; do
  name=${run%.run}
  [ -f "$name.mass" ] || continue
  rm -f /tmp/avl_mode.eig
  printf "PLOP\nG\n\nLOAD $name.avl\nMASS $name.mass\nMSET\n0\nCASE $run\nOPER\nX\n\nMODE\nN\nW\n/tmp/avl_mode.eig\n\n\nQUIT\n" | timeout 60 "$AVL" > /dev/null 2>&1 || true
  cp /tmp/avl_mode.eig "${name}_mode.eig"
done
