#!/usr/bin/env bash
# Side-by-side wall time of AVL and `morph avl` on the two wings of this folder (NACA 2412, 20 × 40
# and 30 × 60 per half: 1600 and 3600 vortices) at α = 3°: AVL's piped LOAD, OPER, X, ST against
# `morph avl FILE --alpha 3` (read, AVL's placement, the derivative set, JSON), whole processes,
# alternating, RUNS pairs a file (default 3); each pair's `morph avl` time is the median of
# MORPH_RUNS runs straight after AVL's (default 5: one run of a few tenths of a second on a shared
# machine varies by a third). AVL 3.32 built from the public source snapshot
# (RobotLocomotion/avl, commit b67837f; cmake, make, gfortran 12 from Debian):
#     AVL=/path/to/avl MORPH=/path/to/morph bash time_avl.sh
set -euo pipefail
cd "$(dirname "$0")"
AVL=${AVL:-avl}
MORPH=${MORPH:-morph}
RUNS=${RUNS:-3}
MORPH_RUNS=${MORPH_RUNS:-5}
wall() { local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null 2>&1; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }
for n in 1600 3600; do
  file=wing_$n.avl
  for _ in $(seq "$RUNS"); do
    avl=$(wall bash -c "printf 'LOAD $file\nOPER\nA A 3\nX\nST\n\nQUIT\n' | '$AVL'")
    ours=$(for _ in $(seq "$MORPH_RUNS"); do wall "$MORPH" avl "$file" --alpha 3; done | sort -n | sed -n "$(((MORPH_RUNS + 1) / 2))p")
    printf '%s vortices: AVL %.3f s, morph avl %.3f s, ratio %.0f\n' "$n" "$avl" "$ours" "$(echo "$avl / $ours" | bc -l)"
  done
done
