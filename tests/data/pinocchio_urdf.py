"""Writes <arm>_pinocchio.json fixtures: dynamics of URDF arms computed by Pinocchio,
independent of dyngen, for tests of a URDF reader and of the dynamics built from it.

Run by hand (not in CI), from the repository root, inside a virtual environment:

    python3 -m venv <venv> && <venv>/bin/pip install pin==4.1.0 example-robot-data==6.0.0
    <venv>/bin/python tests/data/pinocchio_urdf.py

Written with pin 4.1.0 (Pinocchio 4.1.0), example-robot-data 6.0.0, numpy 2.4.6 and
Python 3.11. The URDF files read are the copies in urdf/ beside this script; the script
checks that they are byte-identical to the installed example-robot-data's (sha256) and
writes the same bytes on every run.

Per arm: pinocchio.buildModelFromUrdf(path) (fixed base, mimic=False: a <mimic> tag is
ignored and the mimicking joint is an ordinary joint), then pinocchio.buildReducedModel
locks every joint that is not an ancestor of (or equal to) the arm's last joint, at 0;
the bodies of locked joints and of fixed joints are merged into their parent's body.
Gravity is Pinocchio's default, (0, 0, -9.81) in the base frame.

Continuous joints: Pinocchio represents a continuous (unbounded revolute) joint with
nq = 2 entries (cos θ, sin θ) but nv = 1. The fixtures always write the angle θ (one
entry per moving joint, so len(q) == len(qd)); pin_q() converts to Pinocchio's
configuration before every call. (None of the three arms here has a continuous joint.)

Per state: tau = rnea(q, qd, qdd); M = crba(q) with its lower triangle copied from the
upper one (the C++ crba fills only the upper triangle; the Python binding of 4.1.0
already returns it symmetric, so the copy changes nothing there);
g = computeGeneralizedGravity(q); c = nonLinearEffects(q, qd) - g = C(q, qd) qd.

Derivatives (Carpentier & Mansard's analytical algorithms, independent of dyngen's
symbolic ones): dtau_dq, dtau_dqd = computeRNEADerivatives(q, qd, qdd); dqdd_dq,
dqdd_dqd, Minv = computeABADerivatives(q, qd, tau) (Minv with its lower triangle copied
from the upper one, as for M); dg_dq = computeGeneralizedGravityDerivatives(q). Each is
checked against a central difference of rnea/aba before it is written.
"""
import hashlib
import importlib.metadata as md
import json
import math
import os
import sys

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
N_STATES = 50

# name, URDF in urdf/, its path in example-robot-data's robots/, last moving joint, seed
ARMS = [
    ("ur5", "ur5_robot.urdf", "ur_description/urdf/ur5_robot.urdf", "wrist_3_joint", 11),
    ("panda", "panda.urdf", "panda_description/urdf/panda.urdf", "panda_joint7", 12),
    ("z1", "z1.urdf", "z1_description/urdf/z1.urdf", "joint6", 13),
    ("so100", "so100.urdf", "so_arm_description/urdf/so100.urdf", "gripper", 14),
]


def floats(a):
    return [float(x) for x in np.asarray(a).reshape(-1)]


def matrix(a):
    return [floats(row) for row in np.asarray(a)]


def finite_or_none(x):
    x = float(x)
    return x if math.isfinite(x) else None


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def package_robots():
    dist = md.distribution("example-robot-data")
    return str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots"))


# Pinocchio's joint models, by shortname, as URDF joint types and axes.
ALIGNED = {"X": [1.0, 0.0, 0.0], "Y": [0.0, 1.0, 0.0], "Z": [0.0, 0.0, 1.0]}


def joint_kind(jmodel):
    """(URDF type, unit axis in the joint frame) of a 1-dof Pinocchio joint model."""
    name = jmodel.shortname()
    unaligned = {"JointModelRevoluteUnaligned": "revolute",
                 "JointModelRevoluteUnboundedUnaligned": "continuous",
                 "JointModelPrismaticUnaligned": "prismatic"}
    if name in unaligned:
        return unaligned[name], floats(jmodel.extract().axis)
    for prefix, kind in (("JointModelRUB", "continuous"), ("JointModelR", "revolute"),
                         ("JointModelP", "prismatic")):
        if name.startswith(prefix) and name[len(prefix):] in ALIGNED:
            return kind, ALIGNED[name[len(prefix):]]
    raise ValueError(f"joint model {name} is not revolute, continuous or prismatic")


def chain_and_locked(model, last_joint):
    """Moving joints from the root to last_joint, and every other joint (to lock)."""
    jid = model.getJointId(last_joint)
    assert jid < model.njoints, f"no joint {last_joint}"
    chain = []
    while jid != 0:
        chain.append(jid)
        jid = model.parents[jid]
    chain.reverse()
    locked = [j for j in range(1, model.njoints) if j not in chain]
    return chain, locked


def pin_q(model, angles):
    """Pinocchio's configuration from one coordinate per joint (θ for continuous)."""
    q = np.zeros(model.nq)
    for i in range(1, model.njoints):
        j = model.joints[i]
        x = angles[j.idx_v]
        if j.nq == 2:
            q[j.idx_q], q[j.idx_q + 1] = math.cos(x), math.sin(x)
        else:
            assert j.nq == 1
            q[j.idx_q] = x
    return q


def describe_joints(model):
    joints = []
    for i in range(1, model.njoints):
        j = model.joints[i]
        kind, axis = joint_kind(j)
        Y = model.inertias[i]
        X = model.jointPlacements[i]
        entry = {
            "name": model.names[i],
            "type": kind,
            "axis": axis,
            # continuous: Pinocchio's limits are on (cos, sin), ±1.01: written as null
            "lower": None if kind == "continuous" else finite_or_none(model.lowerPositionLimit[j.idx_q]),
            "upper": None if kind == "continuous" else finite_or_none(model.upperPositionLimit[j.idx_q]),
            "velocity": finite_or_none(model.velocityLimit[j.idx_v]),
            "effort": finite_or_none(model.effortLimit[j.idx_v]),
            "placement": {"translation": floats(X.translation), "rotation": matrix(X.rotation)},
            "body": {"mass": float(Y.mass), "lever": floats(Y.lever), "inertia": matrix(Y.inertia)},
        }
        joints.append(entry)
    return joints


def check_state(model, data, q, qd, qdd, tau, M, g, c):
    n = model.nv
    assert np.array_equal(M, M.T)
    assert np.all(np.linalg.eigvalsh(M) > 0), "M not positive definite"
    np.linalg.cholesky(M)
    scale = max(1.0, float(np.max(np.abs(tau))))
    assert np.max(np.abs(M @ qdd + c + g - tau)) <= 1e-10 * scale, "tau != M qdd + c + g"
    # columns of M from inverse dynamics, and C(q, qd) qd from rnea without acceleration
    for k in range(n):
        e = np.zeros(n)
        e[k] = 1.0
        col = pin.rnea(model, data, q, np.zeros(n), e).copy() - g
        assert np.max(np.abs(col - M[:, k])) <= 1e-10, "M column != rnea(q, 0, e_k) - g"
    c2 = pin.rnea(model, data, q, qd, np.zeros(n)).copy() - g
    assert np.max(np.abs(c2 - c)) <= 1e-10 * scale, "c != rnea(q, qd, 0) - g"


def derivatives(model, data, q, qd, qdd, tau):
    """Pinocchio's analytical derivatives at the state, each checked against a central
    difference of rnea or aba (revolute and prismatic joints only: q + h e_k is a
    configuration)."""
    n = model.nv
    dq, dqd, _ = pin.computeRNEADerivatives(model, data, q, qd, qdd)
    dq, dqd = dq.copy(), dqd.copy()
    aq, aqd, minv = pin.computeABADerivatives(model, data, q, qd, tau)
    aq, aqd, minv = aq.copy(), aqd.copy(), minv.copy()
    minv = np.triu(minv) + np.triu(minv, 1).T
    dg = pin.computeGeneralizedGravityDerivatives(model, data, q).copy()
    h = 1e-6
    for k in range(n):
        e = np.zeros(n)
        e[k] = h
        fd = (pin.rnea(model, data, q + e, qd, qdd) - pin.rnea(model, data, q - e, qd, qdd)) / (2 * h)
        assert np.max(np.abs(fd - dq[:, k])) <= 1e-5 * max(1.0, np.max(np.abs(dq))), "dtau/dq"
        fd = (pin.rnea(model, data, q, qd + e, qdd) - pin.rnea(model, data, q, qd - e, qdd)) / (2 * h)
        assert np.max(np.abs(fd - dqd[:, k])) <= 1e-5 * max(1.0, np.max(np.abs(dqd))), "dtau/dqd"
        fd = (pin.aba(model, data, q + e, qd, tau) - pin.aba(model, data, q - e, qd, tau)) / (2 * h)
        assert np.max(np.abs(fd - aq[:, k])) <= 1e-5 * max(1.0, np.max(np.abs(aq))), "dqdd/dq"
        fd = (pin.computeGeneralizedGravity(model, data, q + e)
              - pin.computeGeneralizedGravity(model, data, q - e)) / (2 * h)
        assert np.max(np.abs(fd - dg[:, k])) <= 1e-5 * max(1.0, np.max(np.abs(dg))), "dg/dq"
    return {"dtau_dq": dq, "dtau_dqd": dqd, "dqdd_dq": aq, "dqdd_dqd": aqd, "Minv": minv,
            "dg_dq": dg}


def fixture(name, urdf, package_path, last_joint, seed, robots):
    path = os.path.join(HERE, "urdf", urdf)
    digest = sha256(path)
    assert digest == sha256(os.path.join(robots, package_path)), \
        f"urdf/{urdf} differs from example-robot-data's {package_path}"

    full = pin.buildModelFromUrdf(path)
    chain, locked = chain_and_locked(full, last_joint)
    q_ref = pin.neutral(full)  # 0 for revolute and prismatic, (1, 0) (θ = 0) for continuous
    locked_values = {}
    for j in locked:
        jm = full.joints[j]
        kind, _ = joint_kind(jm)
        if kind != "continuous":
            q_ref[jm.idx_q] = 0.0
            lo, hi = full.lowerPositionLimit[jm.idx_q], full.upperPositionLimit[jm.idx_q]
            assert lo <= 0.0 <= hi, f"locking {full.names[j]} at 0 is outside its limits"
        locked_values[full.names[j]] = 0.0
    model = pin.buildReducedModel(full, locked, q_ref) if locked else full
    data = model.createData()
    assert model.nv == len(chain)
    assert [model.names[i] for i in range(1, model.njoints)] == [full.names[j] for j in chain]
    assert model.names[model.njoints - 1] == last_joint

    joints = describe_joints(model)
    n = model.nv
    root_link = full.frames[1].name  # the first frame after "universe": the URDF's root link
    assert full.frames[1].type == pin.FrameType.BODY and full.frames[1].parentJoint == 0

    rng = np.random.default_rng(seed)
    states = []
    for _ in range(N_STATES):
        q = np.array([rng.uniform(j["lower"], j["upper"])
                      if j["lower"] is not None and j["upper"] is not None
                      else rng.uniform(-math.pi, math.pi) for j in joints])
        qd = rng.uniform(-2.0, 2.0, n)
        qdd = rng.uniform(-2.0, 2.0, n)
        qp = pin_q(model, q)
        tau = pin.rnea(model, data, qp, qd, qdd).copy()
        M = pin.crba(model, data, qp).copy()
        M = np.triu(M) + np.triu(M, 1).T
        g = pin.computeGeneralizedGravity(model, data, qp).copy()
        c = pin.nonLinearEffects(model, data, qp, qd).copy() - g
        check_state(model, data, qp, qd, qdd, tau, M, g, c)
        d = derivatives(model, data, qp, qd, qdd, tau)
        states.append({"q": floats(q), "qd": floats(qd), "qdd": floats(qdd), "tau": floats(tau),
                       "M": matrix(M), "g": floats(g), "c": floats(c),
                       **{k: matrix(v) for k, v in d.items()}})

    Y0 = model.inertias[0]
    out = {
        "schema": "pinocchio-urdf-oracle/1",
        "source": (f"Pinocchio {pin.__version__} (pip pin {md.version('pin')}), "
                   f"example-robot-data {md.version('example-robot-data')} "
                   f"robots/{package_path}, numpy {np.__version__}, "
                   f"written by tests/data/pinocchio_urdf.py"),
        "urdf": f"urdf/{urdf}",
        "urdf_sha256": digest,
        "root_link": root_link,
        "last_joint": last_joint,
        "locked": locked_values,
        "joint_names": [j["name"] for j in joints],
        "gravity": floats(model.gravity.linear),
        "seed": seed,
        "total_mass": float(pin.computeTotalMass(model)),
        "root_body": {"mass": float(Y0.mass), "lever": floats(Y0.lever), "inertia": matrix(Y0.inertia)},
        "joints": joints,
        "states": states,
    }
    text = json.dumps(out, indent=1, allow_nan=False) + "\n"
    with open(os.path.join(HERE, f"{name}_pinocchio.json"), "w") as f:
        f.write(text)
    print(f"{name}: {n} moving joints, locked {sorted(locked_values)}, "
          f"total mass {out['total_mass']}, {len(text)} bytes")


if __name__ == "__main__":
    robots = package_robots()
    for arm in ARMS:
        fixture(*arm, robots)
    sys.exit(0)
