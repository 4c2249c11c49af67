"""Python runs what the command line runs, shards included: a sweep or uncertainty study split
into shards and merged gives the rows of the whole run, and the shard count may come with an
index from the batch system's environment."""

import rotordrop


def sorted_rows(path):
    """A results file's rows, in a fixed order (shards store them as their cases finish)."""
    return sorted(path.read_text(encoding="utf-8").splitlines()[2:])


def test_sweep_shards_merged_hold_the_rows_of_the_whole_sweep(small, tmp_path):
    problem = rotordrop.load(small)
    first = problem.sweep(out=tmp_path / "1.csv", shard="1/2", progress=False)
    second = problem.sweep(out=tmp_path / "2.csv", shard="2/2", progress=False)
    assert (first.cases, second.cases) == (12, 12)
    assert first.shard_cases + second.shard_cases == 12 and first.shard_cases == 6
    merged = rotordrop.merge([first.path, second.path], tmp_path / "merged.csv", problem)
    assert merged["rows"] == 12 and merged["duplicates"] == 0
    whole = problem.sweep(out=tmp_path / "whole.csv", progress=False)
    assert sorted_rows(tmp_path / "merged.csv") == sorted_rows(whole.path)


def test_the_shard_count_goes_with_the_index_of_the_environment(small, tmp_path, monkeypatch,
                                                                run_cli):
    monkeypatch.setenv("JOB_COMPLETION_INDEX", "1")
    rows = rotordrop.load(small).sweep(out=tmp_path / "py.csv", shard_count=3, progress=False)
    shown = run_cli("sweep", small, "--shard", "2/3", "--out", tmp_path / "cli.csv")
    assert shown.returncode == 0, shown.stderr
    assert rows.shard_cases == 4 and rows.evaluated == 4
    assert sorted_rows(rows.path) == sorted_rows(tmp_path / "cli.csv")


def test_an_uncertainty_shard_gives_its_progress_as_the_command_line_counts_it(small, tmp_path,
                                                                             run_cli):
    shown = run_cli("uncertainty", small, "--shard", "1/2", "--out", tmp_path / "cli.csv")
    assert shown.returncode == 0, shown.stderr
    progress = rotordrop.load(small).uncertainty(out=tmp_path / "py.csv", shard="1/2",
                                                 progress=False)
    assert "failure_probability" not in progress
    assert progress["shard"] == "1/2" and progress["skipped"] == 0
    assert progress["simulated"] == progress["shard_drops"] < progress["drops"]
    counted = f"{progress['shard_drops']} of {progress['drops']} drops in shard 1/2"
    assert counted in shown.stdout
    assert sorted_rows(tmp_path / "py.csv") == sorted_rows(tmp_path / "cli.csv")

