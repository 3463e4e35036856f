"""response, modes and tune against the command line on the shipped paper machine."""

import re

import numpy as np

import rheodyn
from conftest import CASES, floats, read_csv, same

PAPER = CASES / "paper_machine.toml"


def test_response_equals_the_cli_table(cli, tmp_path):
    out = tmp_path / "r.csv"
    cli("response", PAPER, "-o", out)
    want = read_csv(out)
    got = rheodyn.Case.load(PAPER).response()
    assert list(got) == list(want), "the same columns in the same order"
    for name, cells in want.items():
        assert isinstance(got[name], np.ndarray)
        assert same(got[name], floats(cells)), name
    assert len(got["f_hz"]) == len(want["f_hz"]) > 100


def test_response_options_and_overrides_equal_the_cli(cli, tmp_path):
    out = tmp_path / "r.csv"
    cli(
        "response", PAPER, "--from", 48, "--to", 51.25, "--points", 66,
        "--set", "absorber[*].tuned_hz=[49.5]", "--set", "materials.mount.A=0.012", "-o", out,
    )
    want = read_csv(out)
    case = rheodyn.Case.load(PAPER).set("absorber[*].tuned_hz", [49.5]).set("materials.mount.A", 0.012)
    got = case.response(from_hz=48, to_hz=51.25, points=66)
    assert list(got) == list(want)
    for name, cells in want.items():
        assert same(got[name], floats(cells)), name
    # the override changed the response (the comparison could have failed)
    plain = rheodyn.Case.load(PAPER).response(from_hz=48, to_hz=51.25, points=66)
    assert not same(plain["paw1.x.level_db"], got["paw1.x.level_db"])


def test_modes_equal_the_cli_table(cli, tmp_path):
    out = tmp_path / "m.modes.csv"
    cli("modes", PAPER, "-o", out)
    want = read_csv(out)
    got = rheodyn.Case.load(PAPER).modes()
    assert list(got) == ["mode", "f_hz", "decay_1_per_s", "damping_ratio", "dominant"]
    assert list(got) == list(want)
    assert got["mode"].tolist() == [int(c) for c in want["mode"]]
    for name in ["f_hz", "decay_1_per_s", "damping_ratio"]:
        assert same(got[name], floats(want[name])), name
    assert got["dominant"].tolist() == want["dominant"]
    # the vertical mode on the mounts is the paper's 18.79 Hz at most a few Hz away: a real
    # spectrum, ascending elastic frequencies from 8.9 Hz to the absorbers' 50-55 Hz
    assert 8 < got["f_hz"][0] < 10 and np.all(got["decay_1_per_s"] > 0)


def test_tune_equals_the_cli(cli, tmp_path):
    out = tmp_path / "t.tune.csv"
    p = cli("tune", PAPER, "--band", "48:51.25", "-o", out)
    want = read_csv(out)
    got = rheodyn.Case.load(PAPER).tune(band=(48, 51.25))
    assert same(got["tuned_hz"], floats(want["tuned_hz"]))
    assert same(got["max_level_db_curve"], floats(want["max_level_db"]))
    # the SPEC §6 line, as printed: `optimum: 50.3452 Hz, max level 37.81 dB over 48:51.25`
    m = re.search(r"^optimum: (\S+) Hz, max level (\S+) dB over 48:51.25$", p.stdout, re.M)
    assert m, p.stdout
    assert got["has_optimum"] is True
    assert f"{got['optimum_hz']:.4f}" == m.group(1)
    assert f"{got['max_level_db']:.2f}" == m.group(2)
    w = re.search(r"largest level at the optimum: (\S+) at (\S+) Hz", p.stdout)
    assert got["worst_channel"] == w.group(1) and f"{got['worst_f_hz']:.4f}" == w.group(2)
    ch = re.search(r"^channels: (.*)$", p.stdout, re.M).group(1)
    assert ", ".join(got["channels"]) == ch
    # the optimum is the minimum of the curve up to the curve's sampling
    assert got["max_level_db"] <= got["max_level_db_curve"].min() + 1e-9


def test_tune_search_and_quantity_options_equal_the_cli(cli, tmp_path):
    out = tmp_path / "t.tune.csv"
    p = cli("tune", PAPER, "--band", "48:51.25", "--search", "47:53", "--quantity", "velocity", "-o", out)
    want = read_csv(out)
    got = rheodyn.Case.load(PAPER).tune(band=(48, 51.25), search=(47, 53), quantity="velocity")
    assert same(got["tuned_hz"], floats(want["tuned_hz"]))
    assert same(got["max_level_db_curve"], floats(want["max_level_db"]))
    assert got["tuned_hz"][0] == 47 and got["tuned_hz"][-1] == 53
    m = re.search(r"^optimum: (\S+) Hz", p.stdout, re.M)
    assert f"{got['optimum_hz']:.4f}" == m.group(1)


def test_tune_channels_mistune_and_damping_equal_the_cli(cli, tmp_path):
    out = tmp_path / "t.tune.csv"
    p = cli("tune", PAPER, "--band", "48:51.25", "--channel", "paw1.x", "--mistune", 0.02,
            "--vary", "damping", "-o", out)
    want = read_csv(out)
    got = rheodyn.Case.load(PAPER).tune(band=(48, 51.25), channels="paw1.x", mistune=0.02, vary_damping=True)
    assert got["channels"] == ["paw1.x"]
    assert same(got["max_level_db_curve"], floats(want["max_level_db"]))
    m = re.search(r"^optimum: (\S+) Hz, max level (\S+) dB", p.stdout, re.M)
    assert (f"{got['optimum_hz']:.4f}", f"{got['max_level_db']:.2f}") == m.groups()
    rb = re.search(r"^robust optimum: (\S+) Hz, max level (\S+) dB", p.stdout, re.M)
    assert (f"{got['robust']['robust_hz']:.4f}", f"{got['robust']['robust_level_db']:.2f}") == rb.groups()
    worst = re.search(r"(\S+) dB worst; nominal \S+ Hz \S+ dB nominal, (\S+) dB worst", p.stdout)
    assert f"{got['robust']['robust_worst_db']:.2f}" == worst.group(1)
    assert f"{got['robust']['nominal_worst_db']:.2f}" == worst.group(2)
    # the robust optimum is worse at nominal tuning and better in the worst case
    assert got["robust"]["robust_level_db"] >= got["max_level_db"] - 1e-9
    assert got["robust"]["robust_worst_db"] <= got["robust"]["nominal_worst_db"] + 1e-9
    d = re.search(r"^optimum with damping: (.*)$", p.stdout, re.M).group(1)
    if d.startswith("none better"):
        assert got["damping"]["damping_ratio"] is None
    else:
        assert f"{got['damping']['tuned_hz']:.4f}" == re.match(r"(\S+) Hz", d).group(1)


def test_tune_channel_option_errors_name_the_option():
    case = rheodyn.Case.load(PAPER)
    import pytest

    with pytest.raises(ValueError) as e:
        case.tune(band=(48, 51.25), channels="paw9.x")
    assert e.value.option == "channels" and "paw9" in str(e.value)
    with pytest.raises(ValueError) as e:
        case.tune(band=(48, 51.25), mistune=0.7)
    assert e.value.option == "mistune"
