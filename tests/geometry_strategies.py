"""Hypothesis strategies shared by the geometry/ZMP tests (not a test module)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import strategies as st

from screwzmp.geometry import Plane, Wrench


def vec3(scale: float = 1.0, min_norm: float = 0.0):
    comp = st.floats(-scale, scale, allow_nan=False, allow_infinity=False)
    return (
        st.tuples(comp, comp, comp)
        .map(lambda t: np.array(t, dtype=float))
        .filter(lambda v: np.linalg.norm(v) >= min_norm)
    )


def unit3():
    return vec3(1.0, 0.2).map(lambda v: v / np.linalg.norm(v))


def rotations():
    return st.tuples(*[st.floats(-1, 1)] * 4).filter(
        lambda q: np.linalg.norm(q) > 0.2
    ).map(lambda q: pin.Quaternion(*(np.array(q) / np.linalg.norm(q))).toRotationMatrix())


def frames(scale: float = 2.0):
    return st.builds(lambda r, t: pin.SE3(r, t), rotations(), vec3(scale))


def planes(scale: float = 1.0):
    return st.builds(Plane, vec3(scale), unit3())


@st.composite
def ground_wrenches(draw, ground: Plane | None = None, min_normal_fraction: float = 0.2):
    """(wrench in world frame, ground plane) with f·n ≥ min_normal_fraction·|f| > 0."""
    g = ground if ground is not None else draw(planes())
    fn = draw(st.floats(1.0, 1000.0))
    t = draw(vec3(1.0))
    t = t - (t @ g.normal) * g.normal
    ratio = draw(st.floats(0.0, np.sqrt(1 / min_normal_fraction**2 - 1)))
    nt = np.linalg.norm(t)
    tang = (t / nt) * ratio * fn if nt > 1e-6 else np.zeros(3)
    f = fn * g.normal + tang
    # a moment about the ground point of lever ≤ 0.3 m times |f| plus a free moment
    arm = draw(vec3(0.3))
    free = draw(vec3(1.0)) * draw(st.floats(0.0, 0.2)) * fn
    m_o = np.cross(arm, f) + free
    m = m_o + np.cross(g.point, f)  # about the world origin
    return Wrench(f, m), g


def rel_close(a, b, rtol=1e-9, scale=1.0):
    a, b = np.asarray(a, float), np.asarray(b, float)
    s = max(scale, float(np.abs(a).max(initial=0.0)), float(np.abs(b).max(initial=0.0)))
    return float(np.abs(a - b).max(initial=0.0)) <= rtol * s
