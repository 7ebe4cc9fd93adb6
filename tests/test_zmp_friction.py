"""Torsional friction under a sole (screwzmp.zmp.friction): seed 000's M_V against μ."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.errors import InfeasibleError
from screwzmp.synthesis.double_support import Foot
from screwzmp.zmp.friction import least_friction, normal_moment_about, sole_grid, torsion_limits

SOLE = Foot((0.06, 0.0))          # the models' sole: 0.24 × 0.10 m, ankle at the origin


def test_pure_torsion_about_the_centre_uses_the_corners():
    """Analytic: with the CoP at the centre and no tangential force, the best field puts the
    pressure on the four corners, M_max = μ f_n √(a² + b²); the inscribed cones give at most
    that and at least cos(π/J) of it."""
    mu, fn, J = 0.6, 700.0, 24
    exact = mu * fn * np.hypot(0.12, 0.05)
    t = torsion_limits(SOLE, SOLE.center, (0, 0, fn), mu, facets=J)
    assert np.cos(np.pi / J) * exact - 1e-6 <= t.high <= exact + 1e-6
    assert t.low == pytest.approx(-t.high, rel=1e-9)
    corners = np.isclose(np.abs(t.points - SOLE.center), [0.12, 0.05]).all(axis=1)
    assert t.pressure_high[corners].sum() == pytest.approx(fn, rel=1e-6)


@settings(deadline=None, max_examples=25)
@given(st.floats(-0.055, 0.175), st.floats(-0.045, 0.045), st.floats(-150, 150), st.floats(-150, 150),
       st.floats(0.3, 1.0))
def test_least_friction_is_where_the_torsion_limit_reaches_the_moment(x, y, tx, ty, mu):
    """Two routes: the least μ for (f, M) from one LP, and the torsion limit at that μ from
    another LP — at μ_min the moment M sits on the limit; a little more μ leaves room."""
    f = np.array([tx, ty, 600.0])
    lim = torsion_limits(SOLE, (x, y), f, mu)
    M = 0.7 * lim.high
    mu_min = least_friction(SOLE, (x, y), f, M)
    assert mu_min <= mu + 1e-9 and mu_min >= np.hypot(tx, ty) / 600.0 - 1e-9
    at = torsion_limits(SOLE, (x, y), f, mu_min * (1 + 1e-6))
    assert at.high == pytest.approx(M, rel=2e-3, abs=1e-3) or mu_min == pytest.approx(np.hypot(tx, ty) / 600, rel=1e-3)


def test_off_the_sole_or_outside_the_cone_is_refused():
    with pytest.raises(InfeasibleError, match="off the sole"):
        torsion_limits(SOLE, (0.3, 0.0), (0, 0, 700), 0.6)
    with pytest.raises(InfeasibleError, match="friction cone"):
        torsion_limits(SOLE, (0.0, 0.0), (500, 0, 700), 0.6)
    with pytest.raises(InfeasibleError, match="push"):
        least_friction(SOLE, (0.0, 0.0), (0, 0, -5), 1.0)


def test_normal_moment_about_the_zmp():
    # a force f at z plus a moment M along z, written about the origin, gives back M
    z, f, M = np.array([0.1, -0.03, 0.0]), np.array([40.0, -20.0, 650.0]), 12.5
    m_o = np.cross(z, f) + [0, 0, M]
    assert normal_moment_about(z, f, m_o) == pytest.approx(M)
    assert len(sole_grid(SOLE)) == 45


def test_a_contact_field_reproduces_the_wrench_inside_its_cones():
    from screwzmp.zmp.friction import contact_field

    z, f, M, mu = np.array([0.02, 0.01]), np.array([80.0, -30.0, 650.0]), 25.0, 0.6
    fld = contact_field(SOLE, z, f, M, mu)
    assert np.all(fld.pressure >= -1e-9)
    assert np.all(np.linalg.norm(fld.friction, axis=1) <= mu * fld.pressure + 1e-6)
    F = np.column_stack([fld.friction, fld.pressure])
    r = np.column_stack([fld.points, np.zeros(len(fld.points))])
    assert np.allclose(F.sum(axis=0), f, atol=1e-6)
    m_o = np.cross(r, F).sum(axis=0)                      # independent: sum the moments about O
    assert normal_moment_about([*z, 0], f, m_o) == pytest.approx(M, abs=1e-6)
    assert np.allclose(m_o[:2], np.cross([*z, 0], f)[:2], atol=1e-6)   # the CoP is the ZMP
    with pytest.raises(InfeasibleError, match="spin"):
        contact_field(SOLE, z, f, 80.0, mu)
