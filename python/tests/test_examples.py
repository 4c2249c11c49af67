"""The bundled problems come with the package: the same problems as the repository's files,
loadable from any folder."""

import pytest

import rotordrop
from conftest import REPO, without_wall_time


@pytest.mark.parametrize("name", ["paper", "paper_sweep", "no_buffer", "two_plane",
                                  "two_plane_paper", "flexible", "ross_rotor"])
def test_each_example_is_its_file_in_the_repository(name, tmp_path, monkeypatch):
    file = name.replace("_", "-") + ".toml"
    from_file = rotordrop.load(REPO / "problems" / file)
    monkeypatch.chdir(tmp_path)  # no problems/ here: the example comes from the package
    example = getattr(rotordrop.examples, name)()
    assert example.origin == f"problems/{file}"
    assert example.keys() == from_file.keys()
    for section in ("objective", "design", "scenarios", "sweep", "optimise", "uncertainty"):
        assert example.get(section) == from_file.get(section), section
    if example.get("model.rotor") == "flexible":  # the ROSS rotor's own file comes with it too
        assert example.modes()["modes"] == from_file.modes()["modes"]


def test_an_example_drops_as_its_file_does():
    example = rotordrop.examples.paper_sweep().simulate(duration=0.02)
    from_file = rotordrop.load(REPO / "problems" / "paper-sweep.toml").simulate(duration=0.02)
    assert without_wall_time(example.metrics) == without_wall_time(from_file.metrics)


def test_examples_are_listed_and_an_unknown_one_is_refused():
    assert rotordrop.examples.names() == ["paper.toml", "paper-sweep.toml", "no-buffer.toml",
                                          "two-plane.toml", "two-plane-paper.toml",
                                          "flexible.toml", "ross-rotor.toml"]
    assert sorted(rotordrop.examples.names()) == sorted(
        p.name for p in (REPO / "problems").glob("*.toml"))
    with pytest.raises(KeyError, match="paper.toml"):
        rotordrop.examples.load("nope.toml")
    assert rotordrop.examples.no_buffer()["model.buffer"] == "none"


def test_the_ross_rotor_on_amb_of_its_own_has_ross_modes_of_those_bearings():
    # ROSS's file carries unequal undamped bearings; AMBs given from Python replace them, and
    # the modes are ROSS's own of the same rotor on those (isotropic, damped) bearings.
    import json
    import math

    amb = [{"node": node, "stiffness_xx_n_per_m": 1e6, "damping_xx_n_s_per_m": 200.0}
           for node in (0, 6)]
    rotor = rotordrop.examples.ross_rotor().with_({"flexible.amb": amb})
    ross = json.loads((REPO / "tests/data/ross/isotropic_modes.json").read_text())
    for speed in ("0.0", "1000.0"):
        theirs = sorted(wd for _, wd, whirl in ross[speed] if whirl != "None")[:8]
        modes = sorted(rotor.modes(rpm=float(speed) * 30.0 / math.pi)["modes"],
                       key=lambda m: m["frequency_hz"])[:8]
        ours = [m["frequency_hz"] for m in modes]
        for a, b in zip(ours, theirs):
            assert abs(a - b) < 1e-4 * b, (speed, ours, theirs)
        # The file's bearings are undamped; the AMBs' damping reaches every one of these.
        assert all(m["damping_ratio"] > 1e-4 for m in modes), modes
