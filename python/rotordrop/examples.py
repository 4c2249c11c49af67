"""The problems bundled with rotordrop, as loaded :class:`~rotordrop.Problem` objects: the
repository's ``problems/*.toml``, compiled into the package, so that they load from any
folder as ROSS's ``rotor_example()`` does::

    import rotordrop
    problem = rotordrop.examples.paper()
    problem["rotor.speed_rpm"] = 30000

Each is named ``problems/<file>`` in messages and results files, as the command line names it
from the repository root, so a run here and ``rotordrop sweep problems/<file>`` there share
their results files.
"""

from typing import Any, List

from . import Problem, _core

__all__ = ["paper", "paper_sweep", "no_buffer", "two_plane", "two_plane_paper", "flexible",
           "ross_rotor", "load", "names"]


def names() -> List[str]:
    """The bundled problem files, e.g. ``"paper.toml"``."""
    return list(_core.example_names())


def load(name: str, **overrides: Any) -> Problem:
    """The bundled problem file ``name`` (one of :func:`names`), with ``overrides`` as
    :func:`rotordrop.load` takes them.

    Raises:
        KeyError: no bundled problem has that name.
    """
    return Problem(_core.example(name), {})._changed(overrides)


def paper() -> Problem:
    """The paper's machine (``problems/paper.toml``): the buffer designed robustly over a
    tolerance box and the whole speed range (docs/robustness.md)."""
    return load("paper.toml")


def paper_sweep() -> Problem:
    """The paper's own K_f x C_f study (``problems/paper-sweep.toml``): the paper's machine at
    20000 and 30000 rpm, the AMBs cut at the orbit's lowest point, designs built exactly."""
    return load("paper-sweep.toml")


def no_buffer() -> Problem:
    """The paper's machine without a buffer (``problems/no-buffer.toml``, the paper's
    Fig. 6): the sleeve merged into the rotor."""
    return load("no-buffer.toml")


def two_plane() -> Problem:
    """An overhung compressor rotor on two bearing planes (``problems/two-plane.toml``),
    each plane with its own buffer."""
    return load("two-plane.toml")


def two_plane_paper() -> Problem:
    """The paper's rotor as a symmetric two-plane rotor (``problems/two-plane-paper.toml``):
    each bearing carries half the planar force."""
    return load("two-plane-paper.toml")


def flexible() -> Problem:
    """A slender finite-element rotor (``problems/flexible.toml``): a shaft of beam elements
    with two discs on two AMBs, dropped at a speed above its first bending mode."""
    return load("flexible.toml")


def ross_rotor() -> Problem:
    """ROSS's ``rotor_example()`` as ROSS saved it (``problems/ross-rotor.toml`` and
    ``problems/ross/rotor_example.toml``, carried with the package), dropped onto catcher
    bearings at its ends."""
    return load("ross-rotor.toml")
