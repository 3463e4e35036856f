"""simulate and validate against the command line."""

import re

import numpy as np
import pytest

import rheodyn
from conftest import CASES, floats, read_csv, rust_e, same, same_value

STARTUP = CASES / "paper_machine_startup.toml"
# a run-up to the top speed in 3 s, 4 s in all: through every mount resonance and the band,
# with tracking windows, in 40000 steps
RUN_UP = {"from_hz": 0.0, "to_hz": 51.25, "duration_s": 3.0}
RUN_UP_TOML = "rotor.run_up={from_hz = 0.0, to_hz = 51.25, duration_s = 3.0}"


@pytest.fixture(scope="module")
def short_startup():
    case = rheodyn.Case.load(STARTUP).set("rotor.run_up", RUN_UP)
    return case.simulate(duration=4.0)


def test_simulate_summary_equals_the_hdf5_summary(cli, tmp_path, short_startup):
    h5py = pytest.importorskip("h5py")
    out = tmp_path / "s.h5"
    cli("simulate", STARTUP, "--set", RUN_UP_TOML, "--duration", 4, "-o", out, "--quiet")
    sim = short_startup
    assert sim.complete and sim.stop_reason == "completed"
    with h5py.File(out, "r") as f:
        want = {k: v for k, v in f["summary"].attrs.items()}
        assert f.attrs["dt_s"] == sim.dt_s and int(f.attrs["every"]) == sim.every
        assert (f.attrs["history"].decode() if isinstance(f.attrs["history"], bytes) else f.attrs["history"]) == sim.history
        # every trace channel: the dataset at its path, same values and units
        assert set(sim.paths) == set(sim.keys())
        for name, path in sim.paths.items():
            ds = f[path]
            assert same(sim[name], ds[...]), name
            u = ds.attrs["units"]
            assert (u.decode() if isinstance(u, bytes) else u) == sim.units[name], name
    assert sim.units["observe.paw1.acceleration.x"] == "m s-2"
    assert set(want) == set(sim.summary)
    for k, v in want.items():
        v = v.decode() if isinstance(v, bytes) else v
        v = v.item() if isinstance(v, np.generic) else v
        assert same_value(sim.summary[k], v), (k, sim.summary[k], v)
    # a real run-up: tracking windows and a level peak in the summary
    assert sim.summary["windows"] > 10
    assert np.isfinite(sim.summary["order1.paw1.x.peak_level_db"])
    assert len(sim.tracking["tracking/order1/time"]) == sim.summary["windows"]


def test_simulate_channels_equal_the_csv_trace(cli, tmp_path, short_startup):
    out = tmp_path / "s.csv"
    cli("simulate", STARTUP, "--set", RUN_UP_TOML, "--duration", 4, "-o", out, "--quiet")
    want = read_csv(out)
    sim = short_startup
    assert list(sim.keys()) == list(want)
    for name in ["time", "rotor.speed_hz", "body.displacement.x", "observe.paw1.acceleration.x",
                 "observe.paw3.velocity.x", "absorbers.A1.1.displacement"]:
        assert same(sim[name], floats(want[name])), name
    for name, cells in want.items():
        assert same(sim[name], floats(cells)), name
    assert sim.time[-1] == pytest.approx(4.0) and len(sim.time) == 4001
    assert np.abs(sim["observe.paw1.acceleration.x"]).max() > 0


def test_simulate_options_equal_the_cli(cli, tmp_path):
    out = tmp_path / "c.csv"
    cli("simulate", STARTUP, "--speed", 50, "--duration", 0.5, "--dt", 2e-4, "--every", 5,
        "--history", "direct", "-o", out, "--quiet")
    want = read_csv(out)
    sim = rheodyn.Case.load(STARTUP).simulate(speed_hz=50, duration=0.5, dt=2e-4, every=5, history="direct")
    assert sim.history == "direct" and sim.every == 5 and sim.dt_s == 2e-4
    for name, cells in want.items():
        assert same(sim[name], floats(cells)), name
    assert np.all(sim["rotor.speed_hz"] == 50.0)


def test_validate_equals_the_cli(cli):
    sdof = CASES / "sdof.toml"
    p = cli("validate", sdof, "--quiet")
    got = rheodyn.Case.load(sdof).validate()
    want = re.search(r"^max error (\S+)$", p.stdout, re.M).group(1)
    assert rust_e(got["max_error"], 3) == want
    assert got["settled"] and got["agrees"]
    assert [r["speed_hz"] for r in got["reports"]] == [3.0] == got["speeds"]
    r = got["reports"][0]
    assert re.search(rf"speed 3 Hz: dt {rust_e(r['dt'], 4)} s \(chosen", p.stdout), p.stdout
    assert r["max_error"] == got["max_error"] <= 1e-3


def test_validate_the_paper_machine_at_50_hz_equals_the_cli(cli):
    paper = CASES / "paper_machine.toml"
    p = cli("validate", paper, "--at", 50, "--tolerance", 1e-2, "--quiet")
    calls = []
    got = rheodyn.Case.load(paper).validate(at=[50], tolerance=1e-2, progress=lambda i, t, te: calls.append((i, t, te)))
    want = re.search(r"^max error (\S+)$", p.stdout, re.M).group(1)
    assert rust_e(got["max_error"], 3) == want
    worst = re.search(r"speed 50 Hz: max error \S+ \((\S+) order 1", p.stdout).group(1)
    assert got["reports"][0]["worst"] == worst
    assert calls and all(i == 0 for i, _, _ in calls)


def test_the_start_option_equals_the_cli(cli):
    sdof = CASES / "sdof.toml"
    case = rheodyn.Case.load(sdof)
    for start in ["steady", "rest"]:
        p = cli("validate", sdof, "--start", start, "--quiet")
        got = case.validate(start=start)
        want = re.search(r"^max error (\S+)$", p.stdout, re.M).group(1)
        assert rust_e(got["max_error"], 3) == want
        r = got["reports"][0]
        assert r["start"] == start
        simulated = re.search(r"simulated (\S+) s", p.stdout).group(1)
        assert f"{r['duration_s']:.2f}" == simulated
    steady, rest = case.validate()["reports"][0], case.validate(start="rest")["reports"][0]
    assert steady["duration_s"] < rest["duration_s"]
    with pytest.raises(ValueError, match="unknown start"):
        case.validate(start="now")


def test_the_scheme_option_equals_the_cli(cli, tmp_path):
    out = tmp_path / "e.csv"
    cli("simulate", STARTUP, "--speed", 50, "--duration", 0.2, "--dt", 4e-4, "--every", 5,
        "--scheme", "extrapolated", "-o", out, "--quiet")
    want = read_csv(out)
    case = rheodyn.Case.load(STARTUP)
    sim = case.simulate(speed_hz=50, duration=0.2, dt=4e-4, every=5, scheme="extrapolated")
    for name, cells in want.items():
        assert same(sim[name], floats(cells)), name
    newmark = case.simulate(speed_hz=50, duration=0.2, dt=4e-4, every=5)
    assert not same(sim["observe.paw1.acceleration.x"], newmark["observe.paw1.acceleration.x"])
    with pytest.raises(ValueError, match="unknown scheme"):
        case.simulate(duration=0.2, scheme="rk4")
