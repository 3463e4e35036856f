#!/bin/bash
# The bare step of two builds, interleaved: the paper case at 50 Hz, STEPS steps of 1e-4 s
# (default 1e6), fast history (tol 1e-10) and memoryless, through the RHEODYN_BENCH_CHILD child
# of benches/time_domain.rs. Each round runs, per build, fast, memoryless, fast again: the
# round's ratio is the memoryless rate over the mean of the two fast rates, so that a drift of
# the machine's speed within the round (it swings by up to 2x) weighs on both sides alike.
# Printed per build: the medians of the rates, and the median and quartiles of the rounds'
# fast/memoryless ratios.
#
# FAST=one-exponential runs, in place of the fast history of the paper's kernels, the same case
# with both kernels at alpha = 1 (one exponential each): the memory's fixed cost per step (its
# products, window and ring), whatever the number of exponentials.
#
# usage: [FAST=one-exponential] scripts/bare_step.sh ROUNDS BENCH_A BENCH_B [STEPS]
#   BENCH_x: a time_domain bench executable (cargo bench --bench time_domain --no-run prints it;
#   build the other commit in its own worktree and target directory)
set -eu
R=$1; A=$2; B=$3; S=${4:-1000000}; F=${FAST:-fast}
rate() { RHEODYN_BENCH_CHILD="$1,$S" "$2" | cut -d' ' -f1; }
for _ in $(seq "$R"); do
  for x in A B; do
    exe=${!x}
    f1=$(rate "$F" "$exe"); m=$(rate memoryless "$exe"); f2=$(rate "$F" "$exe")
    echo "$x $f1 $m $f2"
  done
done | python3 -c '
import sys, statistics as st
d = {}
for line in sys.stdin:
    x, f1, m, f2 = line.split()
    d.setdefault(x, []).append((float(f1), float(m), float(f2)))
for x, v in sorted(d.items()):
    r = [2 * m / (a + b) for a, m, b in v]
    q = st.quantiles(r, n=4) if len(r) > 1 else [r[0]] * 3
    print(x, sys.argv[1], "%.2f M steps/s" % (st.median(y for a, m, b in v for y in (a, b)) / 1e6),
          "memoryless %.2f M steps/s" % (st.median(m for a, m, b in v) / 1e6),
          sys.argv[1] + "/memoryless per step: median %.2f, quartiles %.2f-%.2f" % (st.median(r), q[0], q[2]),
          "rounds", len(v))
' "$F"
