"""Every number the package gives is the command line's: the same drop, sweep and
optimisation through `rotordrop` (the binary) and through Python give the same results."""

import csv
import json
import math

import numpy as np
import pytest

import rotordrop
from conftest import PAPER, without_wall_time


@pytest.mark.parametrize("options", [
    dict(kf=1e6, cf=2000, rpm=20000),
    dict(kf=5e4, cf=0, rpm=30000, duration=0.05),
    dict(),
])
def test_simulate_metrics_equal_the_json_of_simulate(run_cli, options):
    args = [f"--{k}={v}" for k, v in options.items()]
    shown = run_cli("simulate", PAPER, *args, "--json")
    assert shown.returncode == 0, shown.stderr
    expected = json.loads(shown.stdout)
    metrics = rotordrop.load(PAPER).simulate(**options).metrics
    assert list(metrics) == list(expected), "the same keys in the same order"
    assert without_wall_time(metrics) == without_wall_time(expected)
    assert metrics["wall_time_s"] > 0


def test_the_printed_peak_force_is_the_command_lines_digit_for_digit(run_cli):
    shown = run_cli("simulate", PAPER, "--kf", "1e6", "--cf", "2000", "--rpm", "20000", "--json")
    line = next(l for l in shown.stdout.splitlines() if '"peak_contact_force_n"' in l)
    printed = line.split(":", 1)[1].strip().rstrip(",")
    peak = rotordrop.load(PAPER).simulate(kf=1e6, cf=2000, rpm=20000).metrics["peak_contact_force_n"]
    assert str(peak) == printed


def test_overrides_act_as_set_options(run_cli):
    keys = {"model.friction": "regularised", "rotor.speed_rpm": 25000,
            "simulation.duration_s": 0.03}
    shown = run_cli("simulate", PAPER, *(f"--set={k}={v}" for k, v in keys.items()), "--json")
    assert shown.returncode == 0, shown.stderr
    problem = rotordrop.load(PAPER, **{"model.friction": "regularised"})
    problem = problem.with_(**{"rotor.speed_rpm": 25000, "simulation.duration_s": 0.03})
    assert without_wall_time(problem.simulate().metrics) == without_wall_time(json.loads(shown.stdout))


def test_the_trace_holds_the_numbers_of_the_trace_file(run_cli, tmp_path):
    written = tmp_path / "cli.csv"
    shown = run_cli("simulate", PAPER, "--duration", "0.01", "--trace", written)
    assert shown.returncode == 0, shown.stderr
    trace = rotordrop.load(PAPER).simulate(duration=0.01, trace=True).trace
    with open(written, encoding="utf-8") as f:
        names = f.readline().strip().split(",")
    table = np.loadtxt(written, delimiter=",", skiprows=1)
    assert list(trace) == names
    for i, name in enumerate(names):
        np.testing.assert_array_equal(trace[name], table[:, i], err_msg=name)


def cell_value(cell: str):
    """A sweep file's cell as the package gives it."""
    if cell == "":
        return None
    if cell in ("true", "false"):
        return cell == "true"
    try:
        return float(cell)
    except ValueError:
        return cell


def test_sweep_rows_equal_the_command_lines_file(run_cli, small, tmp_path):
    written = tmp_path / "cli.sweep.csv"
    shown = run_cli("sweep", small, "--out", written)
    assert shown.returncode == 0, shown.stderr
    rows = rotordrop.load(small).sweep(out=tmp_path / "py.sweep.csv", progress=False)
    assert rows.cases == 12 and rows.evaluated == 12 and rows.skipped == 0
    with open(written, encoding="utf-8") as f:
        assert f.readline().startswith("# rotordrop sweep")
        table = list(csv.DictReader(f))
    axes = ["buffer.stiffness_n_per_m", "buffer.damping_n_s_per_m"]
    # The file's columns, with each scenario key added as a column of its own before
    # `scenario` (test_results.py checks their values).
    scenario_keys = ["amb.drop_phase_deg", "rotor.speed_rpm"]
    file_columns = [name for name in table[0] if name != "case_id"]
    at = file_columns.index("scenario")
    assert list(rows) == file_columns[:at] + scenario_keys + file_columns[at:]
    by_case = {(float(r[axes[0]]), float(r[axes[1]]), r["scenario"]): r for r in table}
    assert len(by_case) == len(rows["scenario"]) == 12
    for i in range(12):
        expected = by_case[(rows[axes[0]][i], rows[axes[1]][i], rows["scenario"][i])]
        for name in file_columns:
            got = rows[name][i]
            want = cell_value(expected[name])
            if want is None:
                assert got is None or (isinstance(got, float) and math.isnan(got)), name
            else:
                assert got == want, f"row {i}, {name}: {got!r} != {want!r}"


def test_sweep_gives_a_dataframe(small, tmp_path):
    pandas = pytest.importorskip("pandas")
    rows = rotordrop.load(small).sweep(out=tmp_path / "s.csv", progress=False)
    frame = rows.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert frame.shape == (12, len(rows))
    assert frame["peak_contact_force_n"].dtype == np.float64


def test_optimize_gives_the_json_of_optimize(run_cli, small, tmp_path):
    shown = run_cli("optimize", small, "--seed", "7", "--max-evals", "10",
                    "--log", tmp_path / "cli.jsonl", "--json")
    assert shown.returncode == 0, shown.stderr
    expected = json.loads(shown.stdout)
    result = rotordrop.load(small).optimize(seed=7, max_evals=10, log=tmp_path / "py.jsonl",
                                            progress=False)
    assert list(result) == list(expected)
    assert result.pop("log") == str(tmp_path / "py.jsonl")
    expected.pop("log")
    assert without_wall_time(result) == without_wall_time(expected)
    assert result["evaluations"] == 10


def test_optimize_takes_the_method_option(small, tmp_path):
    result = rotordrop.load(small).optimize(method="nelder-mead", max_evals=6,
                                            log=tmp_path / "nm.jsonl", progress=False)
    assert result["options"]["method"] == "nelder-mead"
    assert result["evaluations"] <= 6


def test_uncertainty_gives_the_json_of_uncertainty(run_cli, small, tmp_path):
    shown = run_cli("uncertainty", small, "--kf", "1e6", "--cf", "2000", "--duration", "0.03", "--out", tmp_path / "cli.csv", "--json")
    assert shown.returncode == 0, shown.stderr
    expected = json.loads(shown.stdout)
    result = rotordrop.load(small).uncertainty(kf=1e6, cf=2000, duration=0.03,
                                               out=tmp_path / "py.csv", progress=False)
    assert list(result) == list(expected)
    assert result.pop("results") == str(tmp_path / "py.csv")
    expected.pop("results")
    assert result == expected
    assert result["samples"] == 16
    assert set(result["failure_probability"]["any"]) == {"estimate", "ci_low", "ci_high"}
    # Run again, it reads every drop back from its file.
    again = rotordrop.load(small).uncertainty(kf=1e6, cf=2000, duration=0.03,
                                              out=tmp_path / "py.csv", progress=False)
    assert again["simulated"] == 0 and again["peak_contact_force_n"] == result["peak_contact_force_n"]
    # The speed is the study's scenario range here: a speed given as well is refused, named
    # as Python spells it.
    refused = run_cli("uncertainty", small, "--rpm", "25000", "--out", tmp_path / "no.csv")
    assert refused.returncode == 2 and "--rpm:" in refused.stderr
    with pytest.raises(rotordrop.InputError, match="rpm=: `rotor.speed_rpm` = 25000"):
        rotordrop.load(small).uncertainty(rpm=25000, out=tmp_path / "no.csv", progress=False)


def test_report_writes_the_command_lines_report(run_cli, small, tmp_path):
    # The spin-downs to rest end at 15000 rpm: every section of the report is still written,
    # in about half the time of spin-downs to 100 rpm.
    problem = tmp_path / "small-rest.toml"
    problem.write_text(f"extends = {json.dumps(str(small))}\n[simulation]\n"
                       "rest_speed_rpm = 15000.0\n", encoding="utf-8")
    shown = run_cli("report", problem, "--results", tmp_path / "cli-results", "--out",
                    tmp_path / "cli")
    assert shown.returncode == 0, shown.stderr
    html = rotordrop.load(problem).report(tmp_path / "py", results=tmp_path / "py-results",
                                          progress=False)
    assert html == tmp_path / "py" / "index.html"
    assert html.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")
    assert html.to_dict()["html"] == str(html) and html.sweep.is_file() and html.log.is_file()
    assert set(html.recommended) == {"buffer.stiffness_n_per_m", "buffer.damping_n_s_per_m"}
    expected = (tmp_path / "cli" / "report.md").read_text(encoding="utf-8")
    written = (tmp_path / "py" / "report.md").read_text(encoding="utf-8")
    # The results files are named in the report: the directories differ, nothing else.
    assert written == expected.replace("cli-results", "py-results")


def test_numpy_numbers_override_as_python_numbers():
    problem = rotordrop.load(PAPER, **{"simulation.duration_s": 0.01})
    plain = problem.with_(**{"rotor.speed_rpm": 25000.0, "simulation.max_steps": 1000000})
    numpy = problem.with_(**{"rotor.speed_rpm": np.float64(25000.0),
                             "simulation.max_steps": np.int64(1000000)})
    assert without_wall_time(numpy.simulate().metrics) == without_wall_time(plain.simulate().metrics)


def test_progress_shows_a_tqdm_bar_of_cases_and_evaluations(small, tmp_path, capsys):
    pytest.importorskip("tqdm")
    problem = rotordrop.load(small)
    problem.sweep(out=tmp_path / "s.csv")
    problem.optimize(seed=2, max_evals=4, log=tmp_path / "o.jsonl")
    shown = capsys.readouterr().err
    assert "12/12" in shown and "cases" in shown
    assert "4/4" in shown and "evaluations" in shown and "best" in shown
