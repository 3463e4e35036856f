#!/usr/bin/env python3
"""The paper machine (cases/paper_machine.toml) with N more one-mass absorbers, for timing the
frequency-domain commands at many absorbers (issue 23, item 4; BENCHMARKS.md "Many absorbers").

The extra absorbers copy the paper's absorber (axis x, material "absorber") with slightly
different masses, tunings (40-60 Hz) and positions spread over the paw plane; every third one
is a two-stage chain, so both chain lengths are exercised. Deterministic (no random numbers).

    python3 scripts/many_absorbers.py 200 > /tmp/many200.toml
"""
import math
import pathlib
import sys


def case(n: int, two_stage: bool = True) -> str:
    root = pathlib.Path(__file__).resolve().parent.parent
    text = (root / "cases" / "paper_machine.toml").read_text()
    # the absorber entries go before [[force]] (TOML arrays of tables may be anywhere, but the
    # [rotor] etc. tables after them must not capture them)
    out = []
    for i in range(n):
        a = float(i)
        x = -0.25
        y = 0.2 * math.cos(1.3 * a)
        z = 0.35 * math.sin(0.9 * a)
        f = 40.0 + 20.0 * ((i * 0.618034) % 1.0)
        m = 0.1 + 0.05 * ((i * 0.414214) % 1.0)
        if two_stage and i % 3 == 2:
            out.append(
                f'[[absorber]]\nname = "X{i}"\nat = [{x:.4f}, {y:.4f}, {z:.4f}]\naxis = "x"\n'
                f'mass = [{m:.4f}, {0.5 * m:.4f}]\ntuned_hz = [{f:.4f}, {1.3 * f:.4f}]\n'
                f'material = "absorber"\n'
            )
        else:
            out.append(
                f'[[absorber]]\nname = "X{i}"\nat = [{x:.4f}, {y:.4f}, {z:.4f}]\naxis = "x"\n'
                f'mass = [{m:.4f}]\ntuned_hz = [{f:.4f}]\nmaterial = "absorber"\n'
            )
    head, sep, tail = text.partition("[[force]]")
    return head + "\n".join(out) + "\n" + sep + tail


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    sys.stdout.write(case(n))
