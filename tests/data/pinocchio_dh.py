"""Writes <arm>_pinocchio_dh.json fixtures: Pinocchio's analytical derivatives of the
DH arms, independent of dyngen, at the states of their rtb-dh-oracle/1 fixtures.

Run by hand (not in CI), from the repository root, inside a virtual environment:

    python3 -m venv <venv> && <venv>/bin/pip install pin==4.1.0
    <venv>/bin/python tests/data/pinocchio_dh.py

Written with pin 4.1.0 (Pinocchio 4.1.0), numpy 2.4.6 and Python 3.11. Two runs write
the same bytes.

Inputs (schema rtb-dh-oracle/1, README.md here; each input's sha256 is written into
its output): the Robotics Toolbox fixtures stanford_rtb.json, puma560.json,
ur5_rtb.json and panda_rtb.json, and the <arm>_dyngen_dh.json files of the arms that
have sample parameters only, written by `cargo run -p dyngen-tools --bin dh_fixtures`
(their tau, M, g and Cqd are dyngen's, so the checks below also compare dyngen's
dynamics of those arms with Pinocchio's).

The Pinocchio model is built from the input's own DH table and inertial data, nothing
else (no dyngen code, no URDF):

- standard DH (A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i), joint i about z_(i-1)): joint i
  is a JointModelRZ (revolute, θ_i = q_i + offset) or JointModelPZ (prismatic,
  d_i = q_i + offset) placed at DH frame {i-1}; the constant rest of A_i,
  C_i = Rz(θ0) Tz(d0) Tx(a) Rx(α) (θ0 = offset, d0 = d for a revolute joint; θ0 = θ,
  d0 = offset for a prismatic one: Rz and Tz commute with the joint's motion), places
  link i's inertia in joint i's frame and the next joint;
- modified DH (Craig, as the toolbox: link i's row holds α_(i-1), a_(i-1);
  A_i = Rx(α) Tx(a) Rz(θ_i) Tz(d_i), joint i about z_i): joint i is placed at
  P_i = Rx(α) Tx(a) Rz(θ0) Tz(d0) in frame {i-1}, and link i's inertia sits in joint
  i's frame, which is frame {i};
- link i's inertia: pinocchio.Inertia(m, r, I), r the centre of mass and I the inertia
  tensor about it, both in frame {i}; gravity the input's; a base transform, if given,
  must be the identity.
- motor inertia: armature = Jm G² per joint (every input here has Jm = 0, so armature
  is 0); viscous (B) or Coulomb (Tc) friction is not part of Pinocchio's rnea/aba, so
  an input with nonzero B or Tc is refused (none has any).

For a revolute joint the table's θ must be 0 and for a prismatic one its d must be 0
(the joint variable replaces them; the toolbox ignores them too); the script asserts it.

Per state, first the model itself: rnea(q, qd, qdd), crba(q) (lower triangle copied from
the upper one), computeGeneralizedGravity(q) and nonLinearEffects(q, qd) - g must
reproduce the input's tau, M, g and Cqd to 1e-12 relative to the largest entry (or 1).
Then the derivatives (Carpentier & Mansard's analytical algorithms): dtau_dq, dtau_dqd =
computeRNEADerivatives(q, qd, qdd); dqdd_dq, dqdd_dqd, Minv = computeABADerivatives(q,
qd, tau) at the input's tau (Minv symmetrised from its upper triangle), whose ddq must
be the input's qdd to 1e-9 relative; dg_dq = computeGeneralizedGravityDerivatives(q).
Each is checked against a central difference (h = 1e-6) of rnea, aba or the gravity to
1e-5 relative (Minv: of aba along tau), and M Minv = 1 to 1e-9, before it is written.
"""
import hashlib
import importlib.metadata as md
import json
import math
import os
import platform
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))

# output name, input fixture (in this folder)
ARMS = [
    ("stanford", "stanford_rtb.json"),
    ("puma560", "puma560.json"),
    ("ur5", "ur5_rtb.json"),
    ("panda", "panda_rtb.json"),
    ("planar2r", "planar2r_dyngen_dh.json"),
    ("anthropomorphic", "anthropomorphic_dyngen_dh.json"),
    ("cylindrical", "cylindrical_dyngen_dh.json"),
    ("scara", "scara_dyngen_dh.json"),
    ("curved_wrist", "curved_wrist_dyngen_dh.json"),
]

VALUES_TOL = 1e-12  # the model against the input's tau, M, g, Cqd
DDQ_TOL = 1e-9      # aba's ddq at the input's tau against the input's qdd
FD_TOL = 1e-5       # analytical derivatives against central differences
FD_H = 1e-6


def floats(a):
    return [float(x) for x in np.asarray(a).reshape(-1)]


def matrix(a):
    return [floats(row) for row in np.asarray(a)]


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def rel(x, y):
    """max |x - y| / max(1, max |y|)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    return float(np.max(np.abs(x - y)) / max(1.0, float(np.max(np.abs(y)))))


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0, 0.0], [0.0, c, -s, 0.0], [0.0, s, c, 0.0], [0.0, 0.0, 0.0, 1.0]])


def trans(x, y, z):
    t = np.eye(4)
    t[:3, 3] = [x, y, z]
    return t


def se3(t):
    return pin.SE3(t[:3, :3].copy(), t[:3, 3].copy())


def build_model(fx):
    """A Pinocchio model from the fixture's DH table and inertial data (docstring)."""
    convention = fx["convention"]
    assert convention in ("standard_DH", "modified_DH"), convention
    if "base" in fx:
        assert np.array_equal(np.array(fx["base"]), np.eye(4)), "base must be the identity"
    links = fx["links"]
    assert len(links) == fx["n"]
    model = pin.Model()
    model.gravity = pin.Motion(np.array(fx["gravity"], dtype=float), np.zeros(3))
    parent, placement = 0, np.eye(4)  # standard DH: joint 1 sits at frame {0}
    armature = []
    for i, L in enumerate(links):
        kind = L["joint_type"]
        assert kind in ("R", "P"), kind
        if kind == "R":
            assert L["theta"] == 0.0, f"link {i + 1}: revolute with theta {L['theta']}"
            theta0, d0, joint = L["offset"], L["d"], pin.JointModelRZ()
        else:
            assert L["d"] == 0.0, f"link {i + 1}: prismatic with d {L['d']}"
            theta0, d0, joint = L["theta"], L["offset"], pin.JointModelPZ()
        assert L["B"] == 0.0 and list(L["Tc"]) == [0.0, 0.0], \
            f"link {i + 1}: friction (B, Tc) is not modelled by Pinocchio's rnea/aba"
        armature.append(L["Jm"] * L["G"] ** 2)
        I = np.array(L["I"], dtype=float)
        assert np.array_equal(I, I.T), f"link {i + 1}: inertia not symmetric"
        inertia = pin.Inertia(float(L["m"]), np.array(L["r"], dtype=float), I)
        if convention == "standard_DH":
            const = rot_z(theta0) @ trans(0.0, 0.0, d0) @ trans(L["a"], 0.0, 0.0) @ rot_x(L["alpha"])
            jid = model.addJoint(parent, joint, se3(placement), f"joint{i + 1}")
            model.appendBodyToJoint(jid, inertia, se3(const))
            placement = const
        else:
            const = rot_x(L["alpha"]) @ trans(L["a"], 0.0, 0.0) @ rot_z(theta0) @ trans(0.0, 0.0, d0)
            jid = model.addJoint(parent, joint, se3(const), f"joint{i + 1}")
            model.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
        parent = jid
    model.armature = np.array(armature)
    assert model.nq == model.nv == len(links)
    return model


def derivatives(model, data, q, qd, qdd, tau, worst):
    """Pinocchio's analytical derivatives at the state, each checked against a central
    difference; updates worst[...] with the differences measured."""
    n = model.nv
    dq, dqd, _ = pin.computeRNEADerivatives(model, data, q, qd, qdd)
    dq, dqd = dq.copy(), dqd.copy()
    aq, aqd, minv = pin.computeABADerivatives(model, data, q, qd, tau)
    aq, aqd, minv = aq.copy(), aqd.copy(), minv.copy()
    ddq = data.ddq.copy()
    minv = np.triu(minv) + np.triu(minv, 1).T
    dg = pin.computeGeneralizedGravityDerivatives(model, data, q).copy()

    def fd(f, x, k):
        e = np.zeros(n)
        e[k] = FD_H
        return (f(x + e) - f(x - e)) / (2 * FD_H)

    checks = [
        ("dtau_dq", dq, lambda x: pin.rnea(model, data, x, qd, qdd).copy(), q),
        ("dtau_dqd", dqd, lambda x: pin.rnea(model, data, q, x, qdd).copy(), qd),
        ("dqdd_dq", aq, lambda x: pin.aba(model, data, x, qd, tau).copy(), q),
        ("dqdd_dqd", aqd, lambda x: pin.aba(model, data, q, x, tau).copy(), qd),
        ("Minv", minv, lambda x: pin.aba(model, data, q, qd, x).copy(), tau),
        ("dg_dq", dg, lambda x: pin.computeGeneralizedGravity(model, data, x).copy(), q),
    ]
    for name, analytic, f, x in checks:
        numeric = np.column_stack([fd(f, x, k) for k in range(n)])
        d = rel(numeric, analytic)
        assert d <= FD_TOL, f"{name}: {d:e} from the central difference"
        worst["fd_" + name] = max(worst.get("fd_" + name, 0.0), d)
    M = pin.crba(model, data, q).copy()
    M = np.triu(M) + np.triu(M, 1).T
    d = rel(M @ minv, np.eye(n))
    assert d <= 1e-9, f"M Minv - 1: {d:e}"
    worst["M_Minv"] = max(worst.get("M_Minv", 0.0), d)
    return ddq, {"dtau_dq": dq, "dtau_dqd": dqd, "dqdd_dq": aq, "dqdd_dqd": aqd, "Minv": minv,
                 "dg_dq": dg}


def fixture(name, source):
    path = os.path.join(HERE, source)
    with open(path) as f:
        fx = json.load(f)
    assert fx["schema"] == "rtb-dh-oracle/1", f"{source}: schema {fx.get('schema')}"
    model = build_model(fx)
    data = model.createData()
    n = model.nv
    worst = {}

    def track(key, d, tol):
        assert d <= tol, f"{name}: {key} differs by {d:e}"
        worst[key] = max(worst.get(key, 0.0), d)

    states = []
    for s in fx["states"]:
        q, qd, qdd, tau = (np.array(s[k], dtype=float) for k in ("q", "qd", "qdd", "tau"))
        assert len(q) == len(qd) == len(qdd) == len(tau) == n
        # The model first: the input's own dynamics.
        track("tau", rel(pin.rnea(model, data, q, qd, qdd), tau), VALUES_TOL)
        M = pin.crba(model, data, q).copy()
        M = np.triu(M) + np.triu(M, 1).T
        track("M", rel(M, np.array(s["M"])), VALUES_TOL)
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        track("g", rel(g, np.array(s["g"])), VALUES_TOL)
        c = pin.nonLinearEffects(model, data, q, qd).copy() - g
        track("Cqd", rel(c, np.array(s["Cqd"])), VALUES_TOL)
        ddq, d = derivatives(model, data, q, qd, qdd, tau, worst)
        track("ddq", rel(ddq, qdd), DDQ_TOL)
        states.append({"q": floats(q), "qd": floats(qd), "qdd": floats(qdd), "tau": floats(tau),
                       "ddq": floats(ddq), **{k: matrix(v) for k, v in d.items()}})
    assert len(states) >= 50

    out = {
        "schema": "pinocchio-dh-oracle/1",
        "model": fx.get("model", name),
        "source": (f"Pinocchio {pin.__version__} (pip pin {md.version('pin')}), "
                   f"numpy {np.__version__}, Python {platform.python_version()}, "
                   f"written by tests/data/pinocchio_dh.py from {source}"),
        "versions": {"pin": md.version("pin"), "pinocchio": pin.__version__,
                     "numpy": np.__version__, "python": platform.python_version()},
        "input": source,
        "input_sha256": sha256(path),
        "convention": fx["convention"],
        "n": n,
        "gravity": floats(model.gravity.linear),
        "armature": floats(model.armature),
        "checks": {"tolerances": {"values": VALUES_TOL, "ddq": DDQ_TOL, "fd": FD_TOL,
                                  "fd_h": FD_H},
                   "worst": {k: worst[k] for k in sorted(worst)}},
        "states": states,
    }
    text = json.dumps(out, indent=1, allow_nan=False) + "\n"
    with open(os.path.join(HERE, f"{name}_pinocchio_dh.json"), "w") as f:
        f.write(text)
    summary = ", ".join(f"{k} {worst[k]:.1e}" for k in sorted(worst))
    print(f"{name} ({source}, {fx['convention']}, n = {n}): {summary}; {len(text)} bytes")


if __name__ == "__main__":
    only = sys.argv[1:]
    for arm in ARMS:
        if only and arm[0] not in only:
            continue
        if not os.path.exists(os.path.join(HERE, arm[1])):
            sys.exit(f"{arm[1]} is missing (the sample-parameter inputs are written by "
                     "`cargo run -p dyngen-tools --bin dh_fixtures`)")
        fixture(*arm)
    sys.exit(0)
