"""ROSS's rotor_example() on isotropic, damped bearings, saved with ROSS's own modes.

Run with ross-rotordynamics 2.3.0 (and plotly<6) installed:
    python make_isotropic.py
It writes rotor_isotropic.toml (ROSS's `save`) and isotropic_modes.json: at each speed
(rad/s), ROSS's `run_modal(speed).wn / 2 pi` and `.wd / 2 pi` (Hz) with its
`whirl_direction()`, the first twelve modes.
"""
import json

import numpy as np
import ross as rs

rotor = rs.rotor_example()
bearings = [
    rs.BearingElement(n=b.n, kxx=1e6, kyy=1e6, cxx=200.0, cyy=200.0, tag=b.tag)
    for b in rotor.bearing_elements
]
rotor = rs.Rotor(rotor.shaft_elements, rotor.disk_elements, bearings)
rotor.save("rotor_isotropic.toml")
modes = {}
for speed in [0.0, 500.0, 1000.0, 2000.0]:
    modal = rotor.run_modal(speed=speed, num_modes=24)
    modes[str(speed)] = [
        [round(float(wn) / (2 * np.pi), 6), round(float(wd) / (2 * np.pi), 6), str(w)]
        for wn, wd, w in zip(modal.wn, modal.wd, modal.whirl_direction())
    ]
with open("isotropic_modes.json", "w") as f:
    json.dump(modes, f, indent=1)
