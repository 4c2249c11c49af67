"""The trace of a drop: one numpy array per trace column, units in the names, sampled at the
problem's output interval, and in agreement with the drop's metrics (which see every step)."""

import re

import numpy as np
import pytest

import rotordrop
from conftest import PAPER

#: Every trace column ends in its unit: seconds, metres, radians, metres or radians per
#: second, newtons, newtons per metre; `stick` is a flag.
UNIT = re.compile(r"_(s|m|rad|m_per_s|rad_per_s|n|n_per_m)$")


@pytest.fixture(scope="module")
def drop():
    return rotordrop.load(PAPER).simulate(kf=1e6, cf=2000, rpm=20000, duration=0.02, trace=True)


def test_every_column_has_its_unit_in_its_name_and_one_value_per_sample(drop):
    trace = drop.trace
    assert len(trace) == 25
    for name, column in trace.items():
        assert name == "stick" or UNIT.search(name), name
        assert column.shape == trace["t_s"].shape
    assert trace["stick"].dtype == np.bool_
    assert trace["race_force_n"].dtype == np.float64


def test_samples_are_at_the_output_interval_over_the_whole_drop(drop):
    t = drop.trace["t_s"]
    interval = 1.0e-5  # simulation.output_interval_s of problems/paper.toml
    assert t[0] == 0.0
    assert t[-1] == pytest.approx(0.02, abs=interval)
    assert len(t) == round(0.02 / interval) + 1
    np.testing.assert_allclose(np.diff(t), interval, rtol=1e-9)


def test_the_sampled_trace_agrees_with_the_peaks_of_the_metrics(drop):
    trace, metrics = drop.trace, drop.metrics
    # The metrics locate the contact-force peak on the dense output, the trace samples it at
    # the output interval: the two peaks agree to a fraction of a percent (measured: the
    # sampled contact force peaks 0.08 % below the metric's, 417.12 N against 417.43 N; the
    # largest rotor radius 2e-8 below it; rotor and sleeve never touch in this design).
    assert trace["race_force_n"].max() == pytest.approx(metrics["peak_contact_force_n"], rel=5e-3)
    assert trace["rotor_sleeve_force_n"].max() == pytest.approx(
        metrics["peak_rotor_sleeve_force_n"], rel=5e-3)
    radius = np.hypot(trace["rotor_x_m"], trace["rotor_y_m"])
    assert radius.max() == pytest.approx(metrics["max_rotor_radius_m"], rel=1e-3)


def test_without_trace_there_is_none_and_a_path_keeps_the_file(tmp_path):
    problem = rotordrop.load(PAPER)
    assert problem.simulate(duration=0.005).trace is None
    path = tmp_path / "trace.csv"
    drop = problem.simulate(duration=0.005, trace=path)
    assert path.read_text(encoding="utf-8").startswith("t_s,rotor_x_m,")
    assert len(drop.trace["t_s"]) == 501


def test_the_trace_as_a_dataframe_is_indexed_by_time(drop):
    pytest.importorskip("pandas")
    frame = drop.to_pandas()
    assert frame.index.name == "t_s"
    assert list(frame.columns) == list(drop.trace)[1:]
    assert len(frame) == len(drop.trace["t_s"])
    with pytest.raises(ValueError, match="trace=True"):
        rotordrop.load(PAPER).simulate(duration=0.001).to_pandas()


def test_a_two_plane_drop_traces_each_plane_and_lists_each_bearing():
    # The paper's rotor as a symmetric two-plane rotor: both planes carry the same half of
    # the planar drop, so their traces agree sample by sample and each bearing's peak is the
    # same; the top-level peak is the worse (here: either) bearing's.
    path = PAPER.parent / "two-plane-paper.toml"
    drop = rotordrop.load(path).simulate(duration=0.02, trace=True)
    trace, metrics = drop.trace, drop.metrics
    assert [b["plane"] for b in metrics["bearings"]] == ["a", "b"]
    assert len(trace) == 1 + 2 * 24
    for plane in "ab":
        assert trace[f"{plane}_stick"].dtype == np.bool_
        assert trace[f"{plane}_race_force_n"].shape == trace["t_s"].shape
    # To the trace's 10 digits, or to 2e-9 of the peak where the force is small (as the sleeve
    # leaves the race the planes' rounding differs in the last bits: measured 4.8e-8 N).
    atol = 2e-9 * trace["a_race_force_n"].max()
    np.testing.assert_allclose(trace["a_race_force_n"], trace["b_race_force_n"], rtol=1e-9, atol=atol)
    peaks = [b["peak_contact_force_n"] for b in metrics["bearings"]]
    assert metrics["peak_contact_force_n"] == max(peaks)
    assert peaks[0] == pytest.approx(peaks[1], rel=1e-9)
    assert trace["a_race_force_n"].max() == pytest.approx(peaks[0], rel=5e-3)
