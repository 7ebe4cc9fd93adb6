"""The integrator of the control simulation: classical RK4 (order 4) against the exact flow of
a linear system and against scipy's DOP853 on the plant itself."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from screwzmp.control.integrator import rk4_step
from screwzmp.control.nominal import nominal_half_step
from screwzmp.control.simulation import plant_for


def test_rk4_is_fourth_order_on_a_linear_system():
    rng = np.random.default_rng(5)
    A = rng.normal(size=(4, 4))
    x0 = rng.normal(size=4)
    exact = expm(A * 0.5) @ x0
    errs = []
    for n in (20, 40, 80):
        x, h = x0.copy(), 0.5 / n
        for _ in range(n):
            x = rk4_step(lambda y: A @ y, x, h)
        errs.append(np.linalg.norm(x - exact))
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(rates > 3.8) and np.all(rates < 4.3)
    # passing k1 = f(x) changes nothing
    np.testing.assert_array_equal(rk4_step(lambda y: A @ y, x0, 0.01),
                                  rk4_step(lambda y: A @ y, x0, 0.01, A @ x0))


def test_one_millisecond_rk4_steps_of_the_plant_agree_with_dop853():
    """The plant from a disturbed state under a constant voltage deviation, 50 ms: the fixed
    1 ms RK4 against DOP853 (rtol 1e-10)."""
    nom = nominal_half_step()
    pl = plant_for(nom)
    d = pl.new_data()
    q, v, _ = nom(np.array([0.0]))
    si = pl.seed_index
    x0 = np.r_[q[0, si] + 0.05, v[0, si], np.zeros(8)]
    u = np.full(8, 2.0)
    f = lambda y: pl.derivative(d, y, u)  # noqa: E731
    x = x0.copy()
    for _ in range(50):
        x = rk4_step(f, x, 1e-3)
    ref = solve_ivp(lambda _, y: f(y), (0, 0.05), x0, method="DOP853", rtol=1e-10, atol=1e-12).y[:, -1]
    n = pl.n
    assert np.max(np.abs(x[:n] - ref[:n])) < 1e-8            # rad
    assert np.max(np.abs(x[n:2 * n] - ref[n:2 * n])) < 1e-5  # rad/s
    assert np.max(np.abs(x[2 * n:] - ref[2 * n:])) < 1e-3 * max(1.0, np.max(np.abs(ref[2 * n:])))
