"""Paired timing of commands (BENCHMARKS.md): ROUNDS interleaved rounds of every command, each
run's CPU time (user + system of the child, from os.wait4) and wall time, medians and ratios
against the first.

    python3 scripts/paired.py ROUNDS NAME1 "CMD1 ARGS" NAME2 "CMD2 ARGS" ...

(a command is split on spaces: no quoting inside it)."""
import os
import statistics
import subprocess
import sys
import time

rounds = int(sys.argv[1]); pairs = list(zip(sys.argv[2::2], sys.argv[3::2]))
cpu = {n: [] for n, _ in pairs}; wall = {n: [] for n, _ in pairs}
for r in range(rounds):
    for n, cmd in pairs:
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd.split(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        _, st, ru = os.wait4(p.pid, 0)
        wall[n].append(time.perf_counter() - t0)
        assert os.waitstatus_to_exitcode(st) == 0, (cmd, st)
        cpu[n].append(ru.ru_utime + ru.ru_stime)
b = pairs[0][0]
for n, _ in pairs:
    mc, mw = statistics.median(cpu[n]), statistics.median(wall[n])
    print(f"{n}: CPU median {mc:.3f} s ({mc/statistics.median(cpu[b]):.3f}x {b}), wall median {mw:.3f} s ({mw/statistics.median(wall[b]):.3f}x {b})")
    print("   CPU  " + " ".join(f"{x:.3f}" for x in cpu[n]))
    print("   wall " + " ".join(f"{x:.3f}" for x in wall[n]))
