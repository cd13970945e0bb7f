"""Writes odd5_rtb.json, mod4_rtb.json and seven_rtb.json: three arms with constant
twists, offsets and prismatic angles that are not multiples of 90 degrees, computed by
Peter Corke's Robotics Toolbox for Python, in the schema of puma560.json (README.md
here). tests/tests/constant_angles.rs describes the same arms in `dynamics!`.

Run by hand (not in CI):  pip install roboticstoolbox-python && python3 rtb_angles.py
Motor inertia Jm = 0, gear ratio G = 1, friction B = 0, Tc = 0: rigid-body dynamics only.
"""
from math import pi

import numpy as np
import roboticstoolbox as rtb

import rtb_fixtures  # the fixture writer (its own fixtures only when run as a script)


def tensor(xx, yy, zz, xy=0.0, xz=0.0, yz=0.0):
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])


def deg(x):
    return x * pi / 180.0


def fixture(name, links, qlims, seed):
    rtb_fixtures.fixture(name, rtb.DHRobot(links, name=name), seed, qlims=qlims)


R, P = (-pi, pi), (0.0, 0.5)

# Five joints R P R R P, standard DH: twists 0.3, -1.1 and 0.6 rad, offsets 0.2 and -0.7 rad,
# the first prismatic joint at theta = 0.4 rad.
fixture("odd5", [
    rtb.RevoluteDH(d=0.35, a=0.05, alpha=0.3, m=3.2, r=[0.01, 0.02, -0.1],
                   I=tensor(0.04, 0.05, 0.03, 0.001, -0.002, 0.0015)),
    rtb.PrismaticDH(theta=0.4, a=0.1, alpha=-1.1, m=2.1, r=[-0.02, 0.0, 0.05],
                    I=tensor(0.02, 0.025, 0.015, 0.0, 0.001, 0.0)),
    rtb.RevoluteDH(d=0.05, a=0.25, alpha=0.6, offset=0.2, m=1.7, r=[0.1, 0.01, 0.0],
                   I=tensor(0.01, 0.02, 0.018, 0.0005, 0.0, -0.001)),
    rtb.RevoluteDH(d=0.1, a=0.0, alpha=pi / 2, offset=-0.7, m=0.9, r=[0.0, 0.03, 0.02],
                   I=tensor(0.004, 0.005, 0.003)),
    rtb.PrismaticDH(theta=0.0, a=0.02, alpha=0.0, m=0.5, r=[0.0, 0.0, 0.04],
                    I=tensor(0.001, 0.0012, 0.0008)),
], [R, P, R, R, P], 11)

# Four joints R R P R, modified DH (Craig): one 0.7 rad twist, a 30 degree offset.
fixture("mod4", [
    rtb.RevoluteMDH(d=0.3, a=0.0, alpha=0.0, m=2.5, r=[0.0, 0.05, -0.02],
                    I=tensor(0.03, 0.02, 0.025, 0.001, 0.0, 0.002)),
    rtb.RevoluteMDH(d=0.0, a=0.1, alpha=0.7, offset=deg(30), m=1.8, r=[0.2, 0.0, 0.01],
                    I=tensor(0.005, 0.03, 0.03, 0.0, -0.001, 0.0)),
    rtb.PrismaticMDH(theta=0.0, a=0.4, alpha=-pi / 2, m=1.2, r=[0.0, 0.0, -0.1],
                     I=tensor(0.01, 0.01, 0.002)),
    rtb.RevoluteMDH(d=0.05, a=0.0, alpha=pi / 2, m=0.6, r=[0.0, 0.02, 0.03],
                    I=tensor(0.002, 0.0015, 0.001, 0.0, 0.0, 0.0002)),
], [R, R, P, R], 12)

# Seven revolute joints, standard DH, a wrist with 55 and 60 degree twists.
fixture("seven", [
    rtb.RevoluteDH(d=0.28, a=0.0, alpha=pi / 2, m=4.0, r=[0.0, -0.03, -0.05], I=tensor(0.05, 0.04, 0.03)),
    rtb.RevoluteDH(d=0.0, a=0.0, alpha=-pi / 2, m=3.5, r=[0.0, 0.06, 0.01], I=tensor(0.04, 0.01, 0.04)),
    rtb.RevoluteDH(d=0.4, a=0.02, alpha=pi / 2, m=2.8, r=[0.01, 0.0, -0.12], I=tensor(0.03, 0.03, 0.006)),
    rtb.RevoluteDH(d=0.0, a=-0.02, alpha=-pi / 2, offset=0.15, m=2.0, r=[0.0, 0.04, 0.0], I=tensor(0.01, 0.004, 0.01)),
    rtb.RevoluteDH(d=0.3, a=0.0, alpha=deg(55), m=1.2, r=[0.0, 0.0, -0.08], I=tensor(0.008, 0.008, 0.002, 0.0003)),
    rtb.RevoluteDH(d=0.1, a=0.0, alpha=deg(60), offset=-0.4, m=0.8, r=[0.0, 0.02, 0.01], I=tensor(0.002, 0.002, 0.001)),
    rtb.RevoluteDH(d=0.12, a=0.0, alpha=0.0, m=0.4, r=[0.0, 0.0, 0.03], I=tensor(0.0005, 0.0005, 0.0003)),
], [R] * 7, 13)
