"""Seed 001 section V's construction = eq. 15, on any ground, in any frame; every step's
identity; Remarks 1 and 2."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.errors import GroundPullsError, ZmpUndefinedError
from screwzmp.geometry import Plane, Wrench
from screwzmp.zmp import construct_zmp, construct_zmp_many, explicit_zmp, explicit_zmp_many
from tests.geometry_strategies import frames, ground_wrenches, rel_close

S = settings(deadline=None, max_examples=80)


@S
@given(ground_wrenches(), frames(), frames())
def test_construction_equals_explicit_formula_in_any_frame(wg, A, B):
    w, g = wg
    z = explicit_zmp(w, g)
    scale = max(1.0, float(np.linalg.norm(g.point)))
    for frame in (A, B):
        wf = w.expressed_in(frame)
        c = construct_zmp(wf, g)
        assert rel_close(c.zmp, z, 1e-9, scale)  # geometric = explicit (eq. 15)
        assert rel_close(explicit_zmp(wf, g), z, 1e-9, scale)  # frame invariance
    # the explicit formula with the ground given in another frame
    assert rel_close(explicit_zmp(w, g.expressed_in(A)), z, 1e-9, scale)


@S
@given(ground_wrenches())
def test_zmp_on_ground_and_moment_normal(wg):
    w, g = wg
    c = construct_zmp(w, g)
    fscale = float(np.linalg.norm(w.force))
    assert abs(g.signed_distance(c.zmp)) <= 1e-9 * max(1, np.linalg.norm(c.zmp))
    m_z = w.moment_about(c.zmp)
    # moment about the ZMP is normal to the ground, and it is m̄_n = m'_n
    assert np.linalg.norm(np.cross(m_z, g.normal)) <= 1e-9 * fscale * max(1, np.linalg.norm(c.zmp))
    assert rel_close(m_z, c.m_bar_n, 1e-9, fscale)


@S
@given(ground_wrenches())
def test_every_step(wg):
    w, g = wg
    c = construct_zmp(w, g)
    f, n, lam = w.force, g.normal, c.pitch
    nf = np.linalg.norm(f)
    assert c.screw.axis.contains(c.P, 1e-9) and g.contains(c.P, 1e-9)  # step 1
    assert rel_close(c.f_n + c.f_perp, f, 1e-12, nf)  # step 2
    assert np.linalg.norm(np.cross(c.f_n, n)) <= 1e-12 * nf  # W'_n normal to the ground
    assert abs(c.f_perp @ f) <= 1e-9 * nf**2  # W'_⊥ perpendicular to W
    assert abs(np.cross(f, n) @ c.f_perp) <= 1e-9 * nf**2  # in the plane of f and n
    assert (c.W_n + c.W_perp).isclose(w)
    assert rel_close(c.m_n, lam * c.f_n, 1e-12, nf) and rel_close(c.m_perp, lam * c.f_perp, 1e-12, nf)
    assert abs(c.l @ n) <= 1e-9 * max(1, np.linalg.norm(c.l))  # step 3: l ∥ ground
    assert rel_close(np.cross(c.l, f), c.m_perp, 1e-9, nf)  # l × f = m'_⊥
    assert abs(c.l @ f) <= 1e-9 * nf and abs(c.l @ c.f_n) <= 1e-9 * nf  # ⊥ plane W W_n
    assert np.linalg.norm(c.l) == pytest.approx(abs(lam) * np.linalg.norm(c.f_perp) / nf, rel=1e-9, abs=1e-12)
    assert math.tan(c.theta) == pytest.approx(np.linalg.norm(c.f_perp) / nf, rel=1e-9, abs=1e-12)


def test_remark_2_small_angle_estimate():
    theta = 0.02
    f = 600.0 * np.array([math.sin(theta), 0.0, math.cos(theta)])
    w = Wrench(f, 0.05 * f)  # λ = 0.05 m through the origin
    c = construct_zmp(w, Plane.horizontal())
    assert c.theta == pytest.approx(theta)
    assert np.linalg.norm(c.l) == pytest.approx(c.l_small_angle, rel=theta**2)
    assert c.l_small_angle == pytest.approx(0.05 * theta)


@S
@given(st.lists(ground_wrenches(ground=Plane([0.1, -0.2, 0.3], [0.2, 0.1, 1.0])), min_size=1, max_size=20),
       frames())
def test_batch_forms_match_the_scalar_api(items, A):
    g = items[0][1]
    F = np.array([w.force for w, _ in items])
    M = np.array([w.moment for w, _ in items])
    zs = np.array([explicit_zmp(w, g) for w, _ in items])
    assert rel_close(explicit_zmp_many(F, M, g), zs, 1e-9)
    b = construct_zmp_many(F, M, g)
    assert rel_close(b.zmp, zs, 1e-9)
    c0 = construct_zmp(items[0][0], g)
    for k in ("P", "f_n", "f_perp", "m_n", "m_perp", "l"):
        assert rel_close(getattr(b, k)[0], getattr(c0, k), 1e-9, float(np.linalg.norm(F[0])))
    # moments about another point
    p = A.translation
    Mp = M - np.cross(p, F)
    assert rel_close(explicit_zmp_many(F, Mp, g, about=p), zs, 1e-9)
    assert rel_close(construct_zmp_many(F, Mp, g, about=p).zmp, zs, 1e-9)


def test_remark_1_and_pulling_ground():
    g = Plane.horizontal()
    with pytest.raises(ZmpUndefinedError, match="Remark 1"):
        construct_zmp(Wrench([1, 0, 0], [0, 0, 1]), g)  # axis parallel to the ground
    with pytest.raises(ZmpUndefinedError, match="pure moment"):
        construct_zmp(Wrench([0, 0, 0], [0, 1, 0]), g)
    with pytest.raises(GroundPullsError, match="pull"):
        construct_zmp(Wrench([0, 0, -10], [0, 0, 0]), g)
    with pytest.raises(GroundPullsError):
        explicit_zmp(Wrench([0, 0, -10], [0, 0, 0]), g)
    F = np.array([[0, 0, 10.0], [1, 0, 0], [0, 0, -5]])
    with pytest.raises(ZmpUndefinedError, match="sample 1"):
        explicit_zmp_many(F, np.zeros((3, 3)))
    out = explicit_zmp_many(F, np.zeros((3, 3)), invalid="nan")
    assert np.isfinite(out[0]).all() and np.isnan(out[1:]).all()
    assert np.isnan(construct_zmp_many(F, np.zeros((3, 3)), invalid="nan").zmp[1:]).all()


@S
@given(ground_wrenches(), st.floats(0, 290))
def test_scaled_wrench_has_the_same_zmp_without_overflow(wg, k):
    """The ZMP does not change when the ground wrench is scaled — also by 1e290, where |f|²
    overflows (it used to be refused as "parallel to the ground")."""
    w, g = wg
    s = 10.0**k
    big = Wrench(s * w.force, s * w.moment)
    z = explicit_zmp(w, g)
    scale = max(1.0, float(np.linalg.norm(z)))
    assert rel_close(explicit_zmp(big, g), z, 1e-9, scale)
    assert rel_close(construct_zmp(big, g).zmp, z, 1e-9, scale)
    assert rel_close(explicit_zmp_many(big.force[None], big.moment[None], ground=g)[0], z, 1e-9, scale)


def test_a_negligible_force_has_no_zmp():
    with pytest.raises(ZmpUndefinedError, match="no force"):
        construct_zmp(Wrench([0, 0, 1e-13]))
