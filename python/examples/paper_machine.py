"""The paper machine from a notebook: response, modes, tuning and a short start-up.

    pip install ./python            # from the repository root
    python python/examples/paper_machine.py

Each cell is one call; every result is a dict of numpy arrays (or a Simulation of them),
keyed as the command line's CSV columns.
"""

from pathlib import Path

import numpy as np

import rheodyn

CASES = Path(__file__).resolve().parents[2] / "cases"

# %% the case, and a variant: absorbers detuned to 49.5 Hz (the command line's --set)
case = rheodyn.Case.load(CASES / "paper_machine.toml")
detuned = case.set("absorber[*].tuned_hz", [49.5])
print(case.title)

# %% amplitude-frequency characteristic over the operating band
for c, label in [(case, "tuned to 50 Hz"), (detuned, "tuned to 49.5 Hz")]:
    r = c.response(from_hz=48, to_hz=51.25, points=326)
    level = r["paw1.x.level_db"]
    i = int(np.argmax(level))
    print(f"response ({label}): paw1.x max {level[i]:.2f} dB at {r['f_hz'][i]:.4f} Hz")

# %% complex natural frequencies
modes = case.modes()
for n, f, zeta, dom in zip(modes["mode"], modes["f_hz"], modes["damping_ratio"], modes["dominant"]):
    print(f"mode {n:2d}: {f:8.4f} Hz, damping ratio {zeta:.2e}  {dom}")

# %% minimax tuning of the absorbers over the band
t = case.tune(band=(48, 51.25))
print(f"optimum: {t['optimum_hz']:.4f} Hz, max level {t['max_level_db']:.2f} dB over 48:51.25")
print(f"  largest level at the optimum: {t['worst_channel']} at {t['worst_f_hz']:.4f} Hz")

# %% a short start-up: run up to 51.25 Hz in 3 s, 4 s in all
startup = rheodyn.Case.load(CASES / "paper_machine_startup.toml").set(
    "rotor.run_up", {"from_hz": 0.0, "to_hz": 51.25, "duration_s": 3.0}
)
sim = startup.simulate(duration=4.0, progress=lambda t, d: print(f"  t = {t:.2f} / {d} s"))
print(sim)
acc = sim["observe.paw1.acceleration.x"]
print(f"paw1 vertical acceleration: largest |a| {np.abs(acc).max():.4g} m/s^2 over {sim.time[-1]:.1f} s")
s = sim.summary
print(f"verdict: {s['verdict']}")
print(
    f"paw1.x: peak level {s['order1.paw1.x.peak_level_db']:.2f} dB at "
    f"{s['order1.paw1.x.peak_level_db_speed_hz']:.2f} Hz; in the band "
    f"{s['order1.paw1.x.band_peak_level_db']:.2f} dB"
)
