"""Seed 002: N measured contacts (A), (B), double support, discrete and continuous CoP."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.errors import GroundPullsError, InvalidInputError, ZmpUndefinedError
from screwzmp.geometry import Plane, Wrench
from screwzmp.zmp import (
    center_of_pressure,
    double_support_zmp,
    explicit_zmp,
    pressure_cop,
    pressure_cop_grid,
    zmp_from_contacts,
    zmp_from_contacts_many,
)
from tests.geometry_strategies import rel_close, vec3

S = settings(deadline=None, max_examples=60)


@st.composite
def contacts(draw, n_max=6):
    n = draw(st.integers(1, n_max))
    pts = np.array([draw(vec3(0.3)) for _ in range(n)])
    f = np.array([draw(vec3(20.0)) for _ in range(n)])
    f[:, 2] = np.abs(f[:, 2]) + draw(st.floats(50, 500))  # pressing
    tau = np.array([draw(vec3(5.0)) for _ in range(n)])
    return pts, f, tau


@S
@given(contacts(), st.floats(-0.2, 0.2))
def test_seed002_formula_equals_summed_wrench_plus_eq15(c, pz):
    pts, f, tau = c
    total = Wrench.total([Wrench(fi, ti + np.cross(pi, fi)) for pi, fi, ti in zip(pts, f, tau)])
    z = explicit_zmp(total, Plane.horizontal(pz))
    assert rel_close(zmp_from_contacts(pts, f, tau, height=pz), z, 1e-9)


@S
@given(contacts())
def test_all_normal_forces_give_the_centre_of_pressure(c):
    pts, f, _ = c
    pts = pts.copy()
    pts[:, 2] = 0.0
    fn = np.zeros_like(f)
    fn[:, 2] = f[:, 2]
    cop = center_of_pressure(pts, fn[:, 2])
    assert rel_close(zmp_from_contacts(pts, fn), cop, 1e-12)
    # (5), (6) of seed 002: with p_iz = 0 the tangential forces drop out as well
    assert rel_close(zmp_from_contacts(pts, f), cop, 1e-12)


@S
@given(vec3(0.3), vec3(0.3), vec3(10.0), vec3(10.0), st.floats(10, 500), st.floats(10, 500))
def test_double_support(pr, pl, tr, tl, fr, fl):
    pr, pl = pr.copy(), pl.copy()
    pr[2] = pl[2] = 0.0
    FR, FL = np.array([tr[0], tr[1], fr]), np.array([tl[0], tl[1], fl])
    z = double_support_zmp(pr, FR, pl, FL)
    assert rel_close(z, zmp_from_contacts(np.stack([pr, pl]), np.stack([FR, FL])), 1e-12)
    assert z[0] == pytest.approx((pr[0] * fr + pl[0] * fl) / (fr + fl))  # typo-corrected formula


@S
@given(st.lists(contacts(n_max=3), min_size=1, max_size=5))
def test_batch_contacts(cs):
    n = min(len(c[0]) for c in cs)
    P = np.stack([c[0][:n] for c in cs])
    F = np.stack([c[1][:n] for c in cs])
    T = np.stack([c[2][:n] for c in cs])
    many = zmp_from_contacts_many(P, F, T, height=0.05)
    one = np.array([zmp_from_contacts(p, f, t, height=0.05) for p, f, t in zip(P, F, T)])
    assert rel_close(many, one, 1e-12)
    assert rel_close(center_of_pressure(P, F[..., 2]), [center_of_pressure(p, f[:, 2]) for p, f in zip(P, F)], 1e-12)


def test_continuous_pressure_cop():
    sole = (-0.08, 0.16, -0.05, 0.05)

    def rho(x, y):  # a heel-heavy smooth pressure, Pa
        return 2e4 * np.exp(-((x + 0.02) ** 2) / 0.004) * (1 + 5 * y)

    r = pressure_cop(rho, sole)
    # independent: a fine discrete CoP (midpoint rule) converges to the same point
    xs = np.linspace(sole[0], sole[1], 1201)
    ys = np.linspace(sole[2], sole[3], 501)
    xm, ym = 0.5 * (xs[1:] + xs[:-1]), 0.5 * (ys[1:] + ys[:-1])
    X, Y = np.meshgrid(xm, ym, indexing="ij")
    pts = np.stack([X.ravel(), Y.ravel(), 0 * X.ravel()], axis=1)
    disc = center_of_pressure(pts, rho(X, Y).ravel())
    assert np.abs(r.cop - disc).max() < 1e-7
    assert r.error < 1e-9
    # the analytic value for a separable linear pressure
    lin = pressure_cop(lambda x, y: 1e4 * (1 + 0 * x) * (1 + 10 * y), sole)
    w = sole[3] - sole[2]
    assert lin.cop[1] == pytest.approx(10 * w**2 / 12, rel=1e-9)
    assert lin.cop[0] == pytest.approx(0.04, rel=1e-9)
    # Simpson on a grid is exact for pressures quadratic in each variable
    xg, yg = np.linspace(*sole[:2], 9), np.linspace(*sole[2:], 7)
    Xg, Yg = np.meshgrid(xg, yg, indexing="ij")
    cub = lambda x, y: 1e4 * (1 + 2 * x + 30 * x**2) * (2 + y + y**2)  # noqa: E731
    assert pressure_cop_grid(xg, yg, cub(Xg, Yg)) == pytest.approx(pressure_cop(cub, sole).cop, abs=1e-12)


def test_refusals():
    with pytest.raises(GroundPullsError):
        zmp_from_contacts([[0, 0, 0]], [[0, 0, -1]])
    with pytest.raises(ZmpUndefinedError):
        center_of_pressure([[0, 0, 0], [1, 0, 0]], [1.0, -1.0])
    with pytest.raises(InvalidInputError):
        zmp_from_contacts([[0, 0, 0]], [[0, 0, np.nan]])
    with pytest.raises(InvalidInputError):
        center_of_pressure([[0, 0, 0]], [1.0, 2.0])
    with pytest.raises(InvalidInputError, match="same height"):
        double_support_zmp([0, 0, 0], [0, 0, 1], [1, 0, 0.1], [0, 0, 1])
    with pytest.raises(InvalidInputError):
        pressure_cop(lambda x, y: 1 + 0 * x, (0.1, 0.0, 0, 1))


def test_a_negative_pressure_is_refused():
    """A pressure that pulls somewhere is no pressure: with 1 + 20 x on x in [-0.08, 0.16] the
    "CoP" would be ∫x(1+20x)/∫(1+20x) = 0.0933 m, while the part that can push (x >= -0.05)
    alone gives 0.0900 m: the function must not silently answer the first."""
    sole = (-0.08, 0.16, -0.05, 0.05)
    with pytest.raises(GroundPullsError, match="negative") as e:
        pressure_cop(lambda x, y: 1e4 * (1 + 20 * x) + 0 * y, sole)
    assert e.value.values["pressure"] < 0 and e.value.values["x"] < -0.05
    xg, yg = np.linspace(*sole[:2], 9), np.linspace(*sole[2:], 5)
    with pytest.raises(GroundPullsError, match="negative"):
        pressure_cop_grid(xg, yg, 1e4 * (1 + 20 * xg)[:, None] * np.ones((1, yg.size)))
    # zero pressure on part of the sole is fine
    r = pressure_cop(lambda x, y: np.maximum(0.0, 1e4 * (1 + 20 * x)) + 0 * y, sole, rtol=1e-8)
    assert r.cop[0] == pytest.approx(0.09, abs=1e-6)


NONSENSE = ["abc", {"a": 1}, [[1, 2], [3]], None]


@pytest.mark.parametrize("bad", NONSENSE)
def test_nonsense_arguments_get_a_sentence_not_a_numpy_error(bad):
    """Text, dicts, ragged lists: InvalidInputError with the argument's name, never a
    ValueError/AxisError from numpy's innards."""
    P, F = [[0, 0, 0], [0.1, 0, 0]], [[0, 0, 5], [0, 0, 5]]
    for call in (
        lambda: zmp_from_contacts(bad, F),
        lambda: zmp_from_contacts(P, bad),
        lambda: zmp_from_contacts_many(P, F, height=bad),
        lambda: center_of_pressure(P, bad),
        lambda: pressure_cop(lambda x, y: 1 + 0 * x, bad),
        lambda: pressure_cop_grid(bad, [0, 1], np.ones((2, 2))),
    ):
        with pytest.raises(InvalidInputError):
            call()


def test_batch_contacts_shapes_are_checked():
    with pytest.raises(InvalidInputError, match=r"\(N, 3\)"):
        zmp_from_contacts_many([0, 0, 0], [0, 0, 1])  # one contact must still be a (1, 3) row
    with pytest.raises(InvalidInputError, match="one per instant"):
        zmp_from_contacts_many(np.zeros((2, 1, 3)), [[[0, 0, 1]], [[0, 0, 1]]], height=[0, 0, 0])
    z = zmp_from_contacts_many(np.zeros((2, 1, 3)), [[[0, 0, 1]], [[0, 0, 1]]], height=[0.1, 0.2])
    assert np.allclose(z[:, 2], [0.1, 0.2])
