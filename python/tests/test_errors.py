"""Errors reach Python as the command line reports them: bad input as `InputError` (a
`ValueError`) with the exit-2 message, a failed drop as `SimulationError` with its cause."""

import os
import re

import pytest

import rotordrop
from conftest import PAPER, REPO


def cli_message(run_cli, *args):
    """The command line's error message and exit code for `args`."""
    shown = run_cli(*args)
    assert shown.stderr.startswith("error: "), shown.stderr
    return shown.stderr[len("error: "):].strip(), shown.returncode


#: Each command-line option of these tests as Python spells it in a message.
PYTHON_SPELLING = {"--kf": "kf=", "--rpm": "rpm=", "--set": "overrides", "--method": "method="}


def in_python(message):
    """The command line's `message` with its options spelt as Python's parameters."""
    return re.sub(r"--[a-z-]+", lambda m: PYTHON_SPELLING.get(m.group(0), m.group(0)), message)


def test_a_missing_file_is_a_file_not_found_input_error_with_the_command_lines_message(run_cli):
    missing = REPO / "problems" / "missing.toml"
    message, code = cli_message(run_cli, "simulate", missing)
    assert code == 2
    with pytest.raises(FileNotFoundError) as raised:
        rotordrop.load(missing)
    assert str(raised.value) == message
    assert isinstance(raised.value, rotordrop.InputError)
    assert isinstance(raised.value, rotordrop.MissingFileError)
    assert isinstance(raised.value, ValueError)
    assert isinstance(raised.value, rotordrop.RotordropError)
    assert str(raised.value.filename) == str(missing)


def test_a_missing_shard_file_to_merge_is_a_file_not_found_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere.csv"):
        rotordrop.merge([tmp_path / "nowhere.csv"], tmp_path / "merged.csv")


@pytest.mark.parametrize("cli_args, call", [
    (["--kf", "-1"], lambda p: p.simulate(kf=-1)),
    (["--rpm", "nan"], lambda p: p.simulate(rpm=float("nan"))),
    (["--set", "rotor.mass_kg=0"], lambda p: p.with_(**{"rotor.mass_kg": 0})),
    (["--set", "rotor.mass=3"], lambda p: p.with_(**{"rotor.mass": 3})),
    (["--set", "model.friction=sticky"], lambda p: p.with_(**{"model.friction": "sticky"})),
    (["--set", "speed_rpm=3"], lambda p: p.with_(**{"speed_rpm": 3})),
    (["--set", "sweep.axis=[]"], lambda p: p.with_(**{"sweep.axis": []}).simulate()),
    (["--set", "buffer.stiffness_n_per_m=3e6", "--kf", "2e6"],
     lambda p: p.with_(**{"buffer.stiffness_n_per_m": 3e6}).simulate(kf=2e6)),
])
def test_bad_input_raises_the_command_lines_exit_2_message_in_python_names(run_cli, cli_args,
                                                                          call):
    message, code = cli_message(run_cli, "simulate", PAPER, *cli_args)
    assert code == 2
    with pytest.raises(rotordrop.InputError) as raised:
        call(rotordrop.load(PAPER))
    assert str(raised.value) == in_python(message)
    assert "--" not in str(raised.value)


@pytest.mark.parametrize("call, named", [
    (lambda p: p.simulate(kf=-1), "kf=: `buffer.stiffness_n_per_m` = -1"),
    (lambda p: p.simulate(rpm=float("nan")), "rpm=: `rotor.speed_rpm`"),
    (lambda p: p.with_(**{"rotor.mass_kg": 0}), "overrides: `rotor.mass_kg` = 0"),
    (lambda p: p.with_(**{"buffer.stiffness_n_per_m": 3e6}).simulate(kf=2e6),
     "give it either as kf= or as an override"),
])
def test_an_error_names_the_parameter_as_python_spells_it(call, named):
    with pytest.raises(rotordrop.InputError) as raised:
        call(rotordrop.load(PAPER))
    assert named in str(raised.value)


def test_a_bad_optimiser_option_is_an_input_error(run_cli, small, tmp_path):
    message, code = cli_message(run_cli, "optimize", small, "--method", "annealing")
    assert code == 2
    with pytest.raises(rotordrop.InputError) as raised:
        rotordrop.load(small).optimize(method="annealing", log=tmp_path / "o.jsonl")
    assert str(raised.value) == in_python(message)


def test_a_value_toml_cannot_hold_is_refused():
    with pytest.raises(rotordrop.InputError, match="rotor.speed_rpm"):
        rotordrop.load(PAPER, **{"rotor.speed_rpm": None})


def test_a_failed_drop_raises_simulation_error_with_its_cause_and_time(run_cli):
    message, code = cli_message(run_cli, "simulate", PAPER, "--set", "simulation.max_steps=10")
    assert code == 1
    problem = rotordrop.load(PAPER, **{"simulation.max_steps": 10})
    with pytest.raises(rotordrop.SimulationError) as raised:
        problem.simulate()
    error = raised.value
    assert str(error) == message
    assert not isinstance(error, ValueError)
    assert error.cause["kind"] == "step_budget"
    assert error.cause["max_steps"] == 10
    assert error.time_s == error.cause["t"]
    # The message prints the time to 7 significant digits.
    printed = float(re.search(r"at t = (\S+) s:", message).group(1))
    assert printed == pytest.approx(error.time_s, rel=1e-6)
    assert 0 < error.time_s < 0.1


@pytest.mark.parametrize("text", ["not a sweep file\n", "# rotordrop sweep format=1 junk\n"])
def test_an_unusable_results_file_is_an_input_error_naming_it(small, tmp_path, text):
    rows = tmp_path / "s.csv"
    rows.write_text(text, encoding="utf-8")
    with pytest.raises(rotordrop.InputError) as raised:
        rotordrop.load(small).sweep(out=rows, progress=False)
    assert str(rows) in str(raised.value)


@pytest.mark.parametrize("overrides", [
    {"rotor" + ".x" * 50_000: 1},
    {"rotor.mass_kg=6 #": 5},
    {"rotor.mass_kg": [[[[[[[[[[[[1]]]]]]]]]]]]},
])
def test_deep_or_malformed_overrides_are_input_errors_not_crashes(overrides):
    with pytest.raises(rotordrop.InputError):
        rotordrop.load(PAPER).with_(**overrides)


def test_a_deeply_nested_value_is_an_input_error_not_a_crash():
    value = 1
    for _ in range(100_000):
        value = [value]
    with pytest.raises(rotordrop.InputError, match="nested at most"):
        rotordrop.load(PAPER).with_(**{"rotor.mass_kg": value})


@pytest.mark.parametrize("name, value", [
    ("seed", -1), ("seed", 2**64), ("seed", 2**200), ("seed", True), ("max_evals", -1),
    ("max_evals", 2.5),
])
def test_an_integer_argument_out_of_range_names_its_parameter(small, tmp_path, name, value):
    with pytest.raises(rotordrop.InputError, match=f"^{name}=: `{name}`") as raised:
        rotordrop.load(small).optimize(**{name: value}, log=tmp_path / "o.jsonl")
    assert not isinstance(raised.value, OverflowError)


@pytest.mark.parametrize("run", [
    lambda p, d: p.sweep(out=d / "s.csv", shard_count=-1, progress=False),
    lambda p, d: p.uncertainty(out=d / "u.csv", samples=2**70, progress=False),
    lambda p, d: p.uncertainty(out=d / "u.csv", shard_count=2**64, progress=False),
])
def test_counts_of_every_command_are_refused_by_name_not_overflow(small, tmp_path, run):
    with pytest.raises(rotordrop.InputError, match=r"^(shard_count|samples)=") as raised:
        run(rotordrop.load(small), tmp_path)
    assert not isinstance(raised.value, OverflowError)


def test_a_bad_shard_names_python_s_parameter(small, tmp_path):
    with pytest.raises(rotordrop.InputError, match="^shard=") as raised:
        rotordrop.load(small).sweep(out=tmp_path / "s.csv", shard="3/2", progress=False)
    assert "--shard" not in str(raised.value)


def test_a_raising_callback_stops_the_sweep_at_the_cases_under_way(small, tmp_path):
    class Enough(Exception):
        pass

    def callback(event):
        if event["kind"] == "cases" and event["done"] >= 1:
            raise Enough()

    out = tmp_path / "s.csv"
    with pytest.raises(Enough):
        rotordrop.load(small).sweep(out=out, progress=callback)
    rows = out.read_text(encoding="utf-8").splitlines()[2:]
    # One case finished, and at most one more per worker thread was under way.
    assert 1 <= len(rows) <= 1 + os.cpu_count()


def test_an_exception_in_the_progress_callback_stops_the_run_and_is_raised(small, tmp_path):
    class Enough(Exception):
        pass

    def callback(event):
        if event["kind"] == "cases" and event["done"] >= 2:
            raise Enough()

    with pytest.raises(Enough):
        rotordrop.load(small).sweep(out=tmp_path / "s.csv", progress=callback)
    resumed = rotordrop.load(small).sweep(out=tmp_path / "s.csv", progress=False)
    assert resumed.skipped >= 2 and resumed.skipped + resumed.evaluated == 12
