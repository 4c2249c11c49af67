"""Each run's result is an object: its tables as DataFrames (scenario keys as columns of their
own), the rest as the command line's JSON (and still a dict), and a figure that shows the
data it was given."""

import json

import numpy as np
import pytest

import rotordrop
from conftest import PAPER

pd = pytest.importorskip("pandas")
matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SPEEDS = {"rotor.speed_rpm=20000": 20000.0, "rotor.speed_rpm=30000": 30000.0}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """The small study's sweep, optimisation and uncertainty run, each run once."""
    from conftest import SMALL

    folder = tmp_path_factory.mktemp("results")
    path = folder / "small.toml"
    path.write_text(SMALL, encoding="utf-8")
    problem = rotordrop.load(path)
    quick = problem.with_({"uncertainty.samples": 8, "uncertainty.sensitivity_samples": 4})
    return {
        "sweep": problem.sweep(results=folder, progress=False),
        "optimize": problem.optimize(seed=1, max_evals=8, results=folder, progress=False),
        "uncertainty": quick.uncertainty(results=folder, progress=False),
    }


def labelled(ax):
    return ax.get_xlabel() and ax.get_ylabel() and ax.get_title()


def test_a_drops_figure_shows_its_orbit_forces_and_whirl():
    drop = rotordrop.load(PAPER).simulate(duration=0.03, trace=True)
    fig = drop.plot()
    orbit, force, whirl = fig.axes
    assert all(labelled(ax) for ax in fig.axes)
    t = drop.trace
    radius = np.hypot(t["rotor_x_m"], t["rotor_y_m"]).max() * 1e6
    rotor = next(line for line in orbit.get_lines() if line.get_label() == "rotor")
    assert np.hypot(rotor.get_xdata(), rotor.get_ydata()).max() == pytest.approx(radius)
    # The trace samples the drop, so its largest radius is the metric's at most (to the
    # trace file's digits).
    assert radius <= drop["max_rotor_radius_m"] * 1e6 * (1 + 1e-6)
    assert orbit.get_xlim()[0] < -radius and orbit.get_xlim()[1] > radius
    gap = next(line for line in orbit.get_lines() if line.get_label() == "AMB air gap")
    assert np.hypot(gap.get_xdata(), gap.get_ydata()).max() == pytest.approx(
        drop.problem["amb.air_gap_m"] * 1e6)
    assert force.get_lines()[0].get_ydata().max() == t["race_force_n"].max()
    assert whirl.get_title() == f"whirl: {drop['whirl_class']}"
    plt.close(fig)
    assert drop.to_dict() == drop.metrics


def test_a_drop_without_trace_has_no_figure():
    with pytest.raises(ValueError, match="trace=True"):
        rotordrop.load(PAPER).simulate(duration=0.01).plot()


def test_a_two_plane_drop_draws_each_plane():
    drop = rotordrop.examples.two_plane().simulate(duration=0.02, trace=True)
    fig = drop.plot()
    labels = [line.get_label() for line in fig.axes[0].get_lines()]
    assert "plane A rotor" in labels and "plane B rotor" in labels
    plt.close(fig)


def test_a_sweep_gives_its_scenario_keys_columns_of_their_own(study):
    rows = study["sweep"]
    # The paper's scenarios set the speed and, in both alike, the drop phase.
    assert list(rows)[:5] == ["buffer.stiffness_n_per_m", "buffer.damping_n_s_per_m",
                              "amb.drop_phase_deg", "rotor.speed_rpm", "scenario"]
    assert (rows["amb.drop_phase_deg"] == 0.0).all()
    np.testing.assert_array_equal(rows["rotor.speed_rpm"],
                                  [SPEEDS[label] for label in rows["scenario"]])
    table = rows.to_pandas()
    by_speed = table.pivot_table(index="buffer.stiffness_n_per_m", columns="rotor.speed_rpm",
                                 values="peak_contact_force_n")
    assert list(by_speed.columns) == [20000.0, 30000.0] and by_speed.shape == (3, 2)


def test_a_sweeps_map_is_the_worst_force_over_the_scenarios_with_the_feasible_ones(study):
    rows = study["sweep"]
    fig = rows.plot()
    ax = fig.axes[0]
    assert labelled(ax) and ax.get_xscale() == "log" and ax.get_yscale() == "linear"
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("buffer stiffness K_f (N/m)",
                                                  "buffer damping C_f (N s/m)")
    shown = np.asarray(ax.collections[0].get_array()).reshape(3, 2)
    table = rows.to_pandas()
    worst = table.groupby(["buffer.stiffness_n_per_m", "buffer.damping_n_s_per_m"])[
        "peak_contact_force_n"].max().to_numpy().reshape(3, 2)
    np.testing.assert_array_equal(shown, worst)
    feasible = table.groupby(["buffer.stiffness_n_per_m", "buffer.damping_n_s_per_m"])[
        "feasible"].all()
    marked = next(line for line in ax.get_lines() if line.get_label() == "feasible")
    assert len(marked.get_xdata()) == feasible.sum()
    plt.close(fig)


def test_an_optimisation_is_still_its_json_and_gives_its_tables(study):
    best = study["optimize"]
    assert isinstance(best, dict) and json.loads(json.dumps(best)) == best.to_dict()
    history = best.history_frame()
    assert list(history["evaluation"]) == list(range(1, len(best["history"]) + 1))
    assert (np.diff(history["best_objective"]) <= 0).all(), "the best so far never worsens"
    assert history["best_objective"].iloc[-1] == best["objective"]
    per = best.per_scenario_frame()
    assert list(per["rotor.speed_rpm"]) == [SPEEDS[s] for s in per["scenario"]]
    assert per["peak_contact_force_n"].tolist() == [
        s["metrics"]["peak_contact_force_n"] for s in best["per_scenario"]]
    evaluations = best.evaluations_frame()
    assert len(evaluations) == best["evaluations"]
    assert evaluations["objective"].min() == pytest.approx(best["objective"])
    assert set(best["best"]) <= set(evaluations.columns)


def test_an_optimisations_figure_is_its_convergence(study):
    best = study["optimize"]
    fig = best.plot()
    ax = fig.axes[0]
    assert labelled(ax)
    line = ax.get_lines()[0]
    np.testing.assert_array_equal(line.get_ydata(), best["history"])
    plt.close(fig)


def test_an_uncertainty_run_is_still_its_json_and_gives_its_tables(study):
    checked = study["uncertainty"]
    assert isinstance(checked, dict) and checked["samples"] == 8
    peaks = checked.peak_forces()
    assert len(peaks) == checked["samples"]
    assert peaks.max() == checked["peak_contact_force_n"]["max"]
    assert peaks.mean() == pytest.approx(checked["peak_contact_force_n"]["mean"], rel=1e-12)
    drops = checked.samples_frame()
    assert len(drops) == checked["drops"]
    assert (drops["rotor.speed_rpm"] == drops["scenario"].map(SPEEDS)).all()
    sobol = checked.sensitivity_frame()
    assert sobol["total"].to_dict() == checked["sensitivity"]["total"]
    failure = checked.failure_frame()
    assert failure.loc["any", "estimate"] == checked["failure_probability"]["any"]["estimate"]


def test_an_uncertainty_runs_figure_is_its_histogram_and_sobol_bars(study):
    checked = study["uncertainty"]
    fig = checked.plot()
    hist, bars = fig.axes
    assert labelled(hist) and labelled(bars)
    assert sum(p.get_height() for p in hist.patches) == checked["samples"]
    sobol = checked.sensitivity_frame()
    heights = [p.get_height() for p in bars.patches[:len(sobol)]]
    assert heights == pytest.approx(sobol["first_order"].tolist())
    names = [t.get_text() for t in bars.get_xticklabels()]
    assert "drop phase (°)" in names and "mass-centre eccentricity e_r (m)" in names
    plt.close(fig)


def test_plotting_without_matplotlib_says_how_to_get_it(monkeypatch):
    import builtins

    real = builtins.__import__

    def no_matplotlib(name, *args, **kwargs):
        if name.startswith("matplotlib"):
            raise ImportError(name)
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_matplotlib)
    with pytest.raises(ImportError, match=r"rotordrop\[plot\]"):
        rotordrop._plots.convergence(None, [])


def test_a_flexible_rotors_modes_are_the_command_lines_and_draw_a_campbell_diagram(run_cli):
    from conftest import REPO

    path = REPO / "tests" / "data" / "ross" / "rotor-example.problem.toml"
    shown = run_cli("modes", path, "--json")
    assert shown.returncode == 0, shown.stderr
    rotor = rotordrop.load(path)
    assert rotor.modes() == json.loads(shown.stdout)
    table = rotor.modes().to_pandas()
    assert len(table) == len(rotor.modes()["modes"]) + len(rotor.modes()["system_modes"])
    at_speed = run_cli("modes", path, "--rpm", "10000", "--json")
    assert at_speed.returncode == 0, at_speed.stderr
    assert rotor.modes(rpm=10000) == json.loads(at_speed.stdout)
    speeds = [0.0, 10000.0, 20000.0]
    campbell = rotor.campbell(speeds)
    assert [m["speed_rpm"] for m in campbell] == speeds
    fig = campbell.plot()
    ax = fig.axes[0]
    assert labelled(ax)
    shown_points = sum(len(line.get_xdata()) for line in ax.get_lines()
                       if line.get_label().endswith("whirl"))
    assert shown_points == sum(len(m["modes"]) for m in campbell)
    synchronous = next(line for line in ax.get_lines() if line.get_label() == "1X (spin)")
    np.testing.assert_array_equal(synchronous.get_ydata(), np.array(speeds) / 60.0)
    assert ax.get_ylim()[1] == pytest.approx(3 * 20000 / 60)
    plt.close(fig)
    with pytest.raises(rotordrop.InputError, match="model.rotor"):
        rotordrop.load(PAPER).modes()
