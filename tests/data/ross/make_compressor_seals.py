"""ROSS's compressor_example() on isotropic, damped bearings, its seals kept, saved with ROSS's
own modes.

Run with ross-rotordynamics 2.3.0 (and plotly<6) installed:
    python make_compressor_seals.py
It writes
- compressor_seals.toml (ROSS's `save`): the compressor's shaft (with the hubs ROSS lays over
  it as elements sharing a number) and discs, both bearings replaced by kxx = kyy = 1e8 N/m,
  cxx = cyy = 1e5 N s/m, and its twelve seals with their coefficients at their speeds;
- compressor_seals_fixed.toml: the same with each seal's coefficients fixed at their value at
  1000 rad/s, read from the not-a-knot cubic spline through its points;
- compressor_seals_modes.json: for each rotor (`"seals"` at 500 and 1000 rad/s, `"fixed"` at
  1000 rad/s, and `"own"`, compressor_example() itself on its bearings, whose coefficients
  are cross-coupled and given at speeds, at 1000 rad/s), ROSS's `run_modal(speed).wn / 2 pi`
  and `.wd / 2 pi` (Hz) with its `whirl_direction()`: the first 24 modes of the 48 asked for,
  those of positive frequency.
"""
import json

import numpy as np
import ross as rs
from scipy.interpolate import CubicSpline

COEFFICIENTS = ["kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"]

compressor = rs.compressor_example()
bearings = [
    rs.BearingElement(n=b.n, kxx=1e8, kyy=1e8, cxx=1e5, cyy=1e5, tag=b.tag)
    for b in compressor.bearing_elements
    if not isinstance(b, rs.SealElement)
]
seals = [b for b in compressor.bearing_elements if isinstance(b, rs.SealElement)]
fixed = [
    rs.SealElement(
        n=s.n,
        tag=s.tag,
        **{
            c: float(
                CubicSpline(s.frequency, np.array(getattr(s, c)), bc_type="not-a-knot")(1000.0)
            )
            for c in COEFFICIENTS
        },
    )
    for s in seals
]


def modes(rotor, speed):
    modal = rotor.run_modal(speed=speed, num_modes=48)
    return [
        [round(float(wn) / (2 * np.pi), 9), round(float(wd) / (2 * np.pi), 9), str(w)]
        for wn, wd, w in zip(modal.wn, modal.wd, modal.whirl_direction())
    ]


rotor = rs.Rotor(compressor.shaft_elements, compressor.disk_elements, bearings + seals)
rotor.save("compressor_seals.toml")
rotor_fixed = rs.Rotor(compressor.shaft_elements, compressor.disk_elements, bearings + fixed)
rotor_fixed.save("compressor_seals_fixed.toml")
with open("compressor_seals_modes.json", "w") as f:
    json.dump(
        {
            "seals": {str(w): modes(rotor, w) for w in [500.0, 1000.0]},
            "fixed": {"1000.0": modes(rotor_fixed, 1000.0)},
            "own": {"1000.0": modes(compressor, 1000.0)},
        },
        f,
        indent=1,
    )
