"""Case errors (rheodyn.CaseError with file, line, column, key) and option errors (ValueError
naming the keyword), the same checks as the command line's."""

import pytest

import rheodyn
from conftest import CASES

PAPER = CASES / "paper_machine.toml"


def test_an_unknown_key_names_file_line_column_and_key():
    text = PAPER.read_text().replace("[body]\n", "[body]\nmas = 350.0\n", 1)
    line = text.splitlines().index("mas = 350.0") + 1
    with pytest.raises(rheodyn.CaseError) as e:
        rheodyn.Case.from_toml(text, name="machine.toml")
    err = e.value
    assert isinstance(err, ValueError)
    assert (err.file, err.line, err.column) == ("machine.toml", line, 1)
    assert err.key == "mas"  # the library names the bare key, the line says where
    assert str(err).startswith(f"machine.toml:{line}:1: `mas`: unknown key")
    assert "`mass`" in str(err), "the nearest valid key is suggested"


def test_a_case_file_error_equals_the_cli_message(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(PAPER.read_text().replace("mass = 350.0", "mass = -350.0", 1))
    p = cli("check", bad, check=False)
    assert p.returncode == 2
    with pytest.raises(rheodyn.CaseError) as e:
        rheodyn.Case.load(bad)
    assert p.stderr.strip() == f"error: {e.value}"
    assert e.value.key == "body.mass" and e.value.line is not None


def test_an_override_error_equals_the_cli_message(cli):
    p = cli("response", PAPER, "--set", "absorber[1].tuned_hz=[-5]", check=False)
    assert p.returncode == 2
    case = rheodyn.Case.load(PAPER)
    with pytest.raises(rheodyn.CaseError) as e:
        case.set("absorber[1].tuned_hz", [-5])
    assert p.stderr.strip() == f"error: {e.value}"
    assert e.value.key == "absorber[1].tuned_hz"
    assert e.value.file == str(PAPER) and e.value.line is None
    # the case itself is unchanged (set returns a new case)
    assert case.overrides == []


def test_an_override_out_of_range_or_unknown_is_a_case_error():
    case = rheodyn.Case.load(PAPER)
    with pytest.raises(rheodyn.CaseError) as e:
        case.set("absorber[9].mass", [9.0])
    assert e.value.key == "absorber[9].mass"
    with pytest.raises(rheodyn.CaseError) as e:
        case.set("body.mas", 1.0)
    assert "body.mas" in str(e.value)
    with pytest.raises(TypeError):
        case.set("body.mass", object())


def test_set_takes_python_values_as_toml_values():
    case = rheodyn.Case.load(PAPER)
    c = case.set("time.history", "direct").set("absorber[*].tuned_hz", (49.0,)).set("time.every", 2)
    assert c.overrides == ['time.history="direct"', "absorber[*].tuned_hz=[49.0]", "time.every=2"]
    assert 'history = "direct"' in c.text and c.text != case.text
    import numpy as np

    c2 = case.set("absorber[*].tuned_hz", np.array([49.0]))
    assert c2.overrides == ["absorber[*].tuned_hz=[49.0]"]


def test_a_missing_file_is_file_not_found():
    with pytest.raises(FileNotFoundError):
        rheodyn.Case.load(CASES / "no_such_case.toml")


@pytest.mark.parametrize(
    "call, option",
    [
        (lambda c: c.response(points=0), "points"),
        (lambda c: c.response(from_hz=-1.0), "from_hz"),
        (lambda c: c.response(to_hz=-1.0), "to_hz"),
        (lambda c: c.response(order=2), "order"),
        (lambda c: c.tune(band=(51.25, 48)), "band"),
        (lambda c: c.tune(band=(48, 51.25), search=(0, 10)), "search"),
        (lambda c: c.tune(band=(48, 51.25), quantity="jerk"), "quantity"),
        (lambda c: c.simulate(dt=-1e-4), "dt"),
        (lambda c: c.simulate(duration=float("nan")), "duration"),
        (lambda c: c.simulate(duration=0.00015), "duration"),
        (lambda c: c.simulate(every=0), "every"),
        (lambda c: c.simulate(history="slow"), "history"),
        (lambda c: c.simulate(speed_hz=0.0), "speed_hz"),
        (lambda c: c.simulate(dt=0.02, speed_hz=50.0, duration=1.0), "dt"),
        (lambda c: c.validate(tolerance=2.0), "tolerance"),
        (lambda c: c.validate(at=[]), "at"),
    ],
)
def test_bad_options_raise_value_error_naming_the_option(call, option):
    case = rheodyn.Case.load(PAPER)
    with pytest.raises(ValueError) as e:
        call(case)
    assert not isinstance(e.value, rheodyn.CaseError)
    assert e.value.option == option
    assert option in str(e.value)


def test_what_a_command_needs_of_the_case_is_a_value_error():
    sdof = (CASES / "sdof.toml").read_text()
    with pytest.raises(ValueError) as e:
        rheodyn.Case.from_toml(sdof, name="sdof.toml").tune(band=(2, 4))
    assert str(e.value) == "sdof.toml: the case has no [[absorber]] to tune"
    assert e.value.option is None
    without_rotor = sdof.replace("[rotor]\nspeed_hz = 3.0\n", "")
    assert without_rotor != sdof
    case = rheodyn.Case.from_toml(without_rotor, name="sdof.toml")
    with pytest.raises(ValueError) as e:
        case.simulate(duration=0.1)
    assert "no [rotor] speed programme" in str(e.value) and "speed_hz" in str(e.value)
    # given a constant speed it runs
    assert case.simulate(duration=0.1, speed_hz=3.0).complete
