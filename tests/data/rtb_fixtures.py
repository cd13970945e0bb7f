"""Writes <model>_rtb.json fixtures: dynamics computed by Peter Corke's Robotics
Toolbox for Python, in the schema of puma560.json (README.md here).

Run by hand (not in CI):  pip install roboticstoolbox-python && python3 rtb_fixtures.py
Motor inertia Jm = 0, gear ratio G = 1, friction B = 0, Tc = 0 on every link, so the
values are the rigid-body dynamics only. For the UR5, whose toolbox model has no
inertia tensors, the solid-cylinder tensors of robots/src/ur5.rs are set first.
"""
import json

import numpy as np
import roboticstoolbox as rtb


def cylinder(m, r, l, axis):
    along = m * r * r / 2.0
    across = m * (3.0 * r * r + l * l) / 12.0
    i = [across] * 3
    i[axis] = along
    return np.diag(i)


def fixture(name, robot, seed, qlims=None):
    for link in robot.links:
        link.Jm = 0.0
        link.G = 1.0
        link.B = 0.0
        link.Tc = [0.0, 0.0]
    rng = np.random.default_rng(seed)
    links = []
    for L in robot.links:
        links.append({
            "joint_type": "P" if L.isprismatic else "R",
            "theta": float(L.theta), "d": float(L.d), "a": float(L.a), "alpha": float(L.alpha),
            "offset": float(L.offset),
            "m": float(L.m), "r": [float(x) for x in L.r], "I": [[float(x) for x in row] for row in L.I],
            "Jm": 0.0, "G": 1.0, "B": 0.0, "Tc": [0.0, 0.0],
        })
    states = []
    for _ in range(50):
        if qlims is None:
            q = np.array([rng.uniform(lo, hi) for lo, hi in (L.qlim for L in robot.links)])
        else:
            q = np.array([rng.uniform(lo, hi) for lo, hi in qlims])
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
        "schema": "rtb-dh-oracle/1", "model": name,
        "rtb_version": rtb.__version__,
        "modifications": "every link: Jm=0, G=1, B=0, Tc=[0,0]",
        "convention": "modified_DH" if robot.mdh else "standard_DH", "n": robot.n,
        "gravity": [float(x) for x in robot.gravity],
        "links": links, "states": states,
    }
    with open(f"{name}_rtb.json", "w") as f:
        json.dump(out, f, indent=1)


if __name__ == "__main__":
    fixture("panda", rtb.models.DH.Panda(), 7)
    ur5 = rtb.models.DH.Ur5() if hasattr(rtb.models.DH, "Ur5") else rtb.models.DH.UR5()
    tensors = [(3.7, 0.15, 2), (8.393, 0.425, 0), (2.33, 0.392, 0), (1.219, 0.12, 2), (1.219, 0.12, 2), (0.1897, 0.04, 2)]
    for link, (m, l, axis) in zip(ur5.links, tensors):
        link.I = cylinder(m, 0.06, l, axis)
    fixture("ur5", ur5, 5, qlims=[(-np.pi, np.pi)] * 6)
