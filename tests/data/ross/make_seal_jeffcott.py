"""A disc midway on a shaft, on two isotropic undamped bearings, with a cross-coupled seal at
the disc, saved by ROSS.

Run with ross-rotordynamics 2.3.0 (and plotly<6) installed:
    python make_seal_jeffcott.py
It writes, each with ROSS's `save`, two rotors of two elements of 0.3 m, 50 mm across; a disc
of 20 kg at node 1; the bearings at nodes 0 and 2, kxx = kyy = 1e6 N/m, undamped; the seal at
node 1, kxx = kyy = 1e7 N/m, kxy = -kyx = 2e6 N/m, cxx = cyy = 1e4 N s/m:
- seal_jeffcott.toml: the shaft of steel's moduli at a billionth of its density (massless);
- seal_drop.toml: the shaft of steel's density at a thousand times its moduli (rigid).
"""
import ross as rs


def rotor(material, path):
    shaft = [rs.ShaftElement(L=0.3, idl=0.0, odl=0.05, material=material, n=n) for n in range(2)]
    disc = rs.DiskElement(n=1, m=20.0, Id=0.1, Ip=0.2)
    bearings = [rs.BearingElement(n=n, kxx=1e6, kyy=1e6, cxx=0.0, cyy=0.0) for n in (0, 2)]
    seal = rs.SealElement(n=1, kxx=1e7, kyy=1e7, kxy=2e6, kyx=-2e6, cxx=1e4, cyy=1e4)
    rs.Rotor(shaft, [disc], bearings + [seal]).save(path)


rotor(rs.Material(name="light_steel", rho=7.81e-6, E=2.11e11, G_s=8.12e10), "seal_jeffcott.toml")
rotor(rs.Material(name="stiff_steel", rho=7810.0, E=2.11e14, G_s=8.12e13), "seal_drop.toml")
