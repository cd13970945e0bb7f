"""Writes stanford_rtb.json: the Stanford arm computed by Peter Corke's Robotics
Toolbox for Python, in the schema of puma560.json (README.md here).

Run by hand (not in CI):  pip install roboticstoolbox-python && python3 rtb_stanford.py
Motor inertia Jm = 0, gear ratio G = 1, friction B = 0, Tc = 0 on every link, so the
values are the rigid-body dynamics only.
"""
import json

import numpy as np
import roboticstoolbox as rtb

robot = rtb.models.DH.Stanford()
for link in robot.links:
    link.Jm = 0.0
    link.G = 1.0
    link.B = 0.0
    link.Tc = [0.0, 0.0]

rng = np.random.default_rng(20261213)
links = []
for L in robot.links:
    links.append({
        "joint_type": "P" if L.isprismatic else "R",
        "theta": float(L.theta), "d": float(L.d), "a": float(L.a), "alpha": float(L.alpha),
        "offset": float(L.offset), "qlim": [float(x) for x in L.qlim],
        "m": float(L.m), "r": [float(x) for x in L.r], "I": [[float(x) for x in row] for row in L.I],
        "Jm": 0.0, "G": 1.0, "B": 0.0, "Tc": [0.0, 0.0],
    })
states = []
for _ in range(50):
    q = np.array([rng.uniform(lo, hi) for lo, hi in (L.qlim for L in robot.links)])
    qd = rng.uniform(-2, 2, robot.n)
    qdd = rng.uniform(-2, 2, robot.n)
    states.append({
        "q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(),
        "tau": robot.rne(q, qd, qdd).tolist(),
        "M": robot.inertia(q).tolist(),
        "g": robot.gravload(q).tolist(),
        "Cqd": (robot.coriolis(q, qd) @ qd).tolist(),
    })
out = {
    "schema": "rtb-dh-oracle/1", "model": "stanford",
    "rtb_constructor": "rtb.models.DH.Stanford()",
    "rtb_version": rtb.__version__,
    "modifications": "every link: Jm=0, G=1, B=0, Tc=[0,0]",
    "convention": "standard_DH", "n": robot.n,
    "gravity": [float(x) for x in robot.gravity],
    "links": links, "states": states,
}
with open("stanford_rtb.json", "w") as f:
    json.dump(out, f, indent=1)
