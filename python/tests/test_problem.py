"""A problem reads like Python: keys by item and by attribute, changed as `--set` changes
them, and listed with the unit and range the library gives them."""

import pytest

import rotordrop
from conftest import PAPER


def test_a_key_reads_back_as_written_and_a_default_as_resolved():
    problem = rotordrop.load(PAPER)
    assert problem["rotor.mass_kg"] == problem.rotor.mass_kg
    assert problem["model.friction"] == problem.model.friction
    assert isinstance(problem["rotor"], dict)
    assert problem["sweep.axis"][0]["key"] == "buffer.stiffness_n_per_m"
    # A key the file leaves out reads as the value the drop uses: the schema's default.
    compressor = rotordrop.examples.two_plane()
    assert "rest_speed_rpm" not in compressor["simulation"]
    assert compressor["simulation.rest_speed_rpm"] == 100.0
    assert compressor.simulation.rest_speed_rpm == 100.0
    assert "rotor.mass_kg" in problem and "rotor.no_such_key" not in problem
    with pytest.raises(KeyError, match="rotor.no_such_key"):
        problem["rotor.no_such_key"]
    with pytest.raises(AttributeError, match="rotor.no_such_key"):
        problem.rotor.no_such_key


def test_assignment_changes_the_problem_and_acts_as_set():
    problem = rotordrop.load(PAPER)
    problem["rotor.speed_rpm"] = 25000
    problem.simulation.duration_s = 0.02
    assert problem["rotor.speed_rpm"] == 25000
    assert problem.overrides == {"rotor.speed_rpm": 25000, "simulation.duration_s": 0.02}
    same = rotordrop.load(PAPER).with_({"rotor.speed_rpm": 25000, "simulation.duration_s": 0.02})
    assert problem.simulate().metrics["peak_contact_force_n"] == \
        same.simulate().metrics["peak_contact_force_n"]


def test_a_refused_assignment_names_the_key_and_leaves_the_problem_as_it_was():
    problem = rotordrop.load(PAPER)
    before = problem["rotor.speed_rpm"]
    with pytest.raises(rotordrop.InputError, match="rotor.speed_rpm"):
        problem["rotor.speed_rpm"] = 1e9
    with pytest.raises(rotordrop.InputError, match="rotor.mass_kg"):
        problem.rotor.mass_kg = -1.0
    assert problem["rotor.speed_rpm"] == before
    assert problem.overrides == {}


def test_with_takes_a_mapping_and_leaves_the_original():
    problem = rotordrop.load(PAPER)
    faster = problem.with_({"rotor.speed_rpm": 30000})
    assert faster["rotor.speed_rpm"] == 30000
    assert problem["rotor.speed_rpm"] != 30000
    assert problem.with_(**{"rotor.speed_rpm": 30000}).overrides == faster.overrides


def test_keys_carry_the_key_tables_units_and_the_ranges_validation_enforces():
    problem = rotordrop.load(PAPER)
    keys = {k.key: k for k in problem.keys()}
    assert len(keys) > 40
    stiffness = keys["buffer.stiffness_n_per_m"]
    assert (stiffness.unit, stiffness.symbol, stiffness.name) == ("N/m", "K_f", "buffer stiffness")
    assert stiffness.value == problem["buffer.stiffness_n_per_m"]
    assert keys["rotor.speed_rpm"].unit == "rpm"
    assert keys["catcher_bearing.count"].allowed == "must be a whole number of bearings from 1 to 8"
    # The listed range is the one enforced: its upper end is allowed, just above it is not.
    mass = keys["rotor.mass_kg"]
    assert mass.allowed == "must be a finite number in (0, 100000] (kg)"
    problem.with_({"rotor.mass_kg": 1e5})
    with pytest.raises(rotordrop.InputError, match=r"\(0, 100000\]"):
        problem.with_({"rotor.mass_kg": 1.000001e5})
    for key in keys.values():
        assert key.allowed is None or key.allowed.startswith("must be"), key
    assert "buffer.stiffness_n_per_m" in str(problem.keys())


def test_the_keys_table_is_a_dataframe():
    pytest.importorskip("pandas")
    table = rotordrop.load(PAPER).keys().to_pandas()
    assert table.loc["buffer.damping_n_s_per_m", "unit"] == "N s/m"
    assert list(table.columns) == ["value", "unit", "symbol", "name", "allowed"]


def test_a_bearing_planes_own_key_reads_and_lists_by_its_plane():
    compressor = rotordrop.examples.two_plane()
    key = "two_plane.b.buffer.stiffness_n_per_m"
    compressor[key] = 5e6
    assert compressor[key] == 5e6
    assert compressor.two_plane.b.buffer.stiffness_n_per_m == 5e6
    listed = {k.key: k for k in compressor.keys()}
    assert listed[key].unit == "N/m" and listed[key].value == 5e6
