#!/bin/bash
# The bare step of two builds, interleaved: the paper case at 50 Hz, 1e6 steps of 1e-4 s, fast
# history (tol 1e-10) and memoryless, through the RHEODYN_BENCH_CHILD child of
# benches/time_domain.rs; ROUNDS rounds of (A fast, A memoryless, B fast, B memoryless), then
# per build the medians of the rates and of each round's memoryless/fast ratio.
#
# usage: scripts/bare_step.sh ROUNDS BENCH_A BENCH_B
#   BENCH_x: a time_domain bench executable (cargo bench --bench time_domain --no-run prints it;
#   build the other commit in its own worktree and target directory)
set -eu
R=$1; A=$2; B=$3
for _ in $(seq "$R"); do
  for x in A B; do
    exe=${!x}
    f=$(RHEODYN_BENCH_CHILD=fast,1000000 "$exe" | cut -d' ' -f1)
    m=$(RHEODYN_BENCH_CHILD=memoryless,1000000 "$exe" | cut -d' ' -f1)
    echo "$x $f $m"
  done
done | python3 -c '
import sys, statistics as st
d = {}
for line in sys.stdin:
    x, f, m = line.split()
    d.setdefault(x, []).append((float(f), float(m)))
for x, v in sorted(d.items()):
    print(x, "fast %.2f M steps/s" % (st.median(a for a, b in v) / 1e6),
          "memoryless %.2f M steps/s" % (st.median(b for a, b in v) / 1e6),
          "memoryless/fast %.2f" % st.median(b / a for a, b in v), "rounds", len(v))
'
