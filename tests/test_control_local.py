"""Local controller with limited acceleration (seed 000, eqs. 27.35-27.38), closed around the
actuator model of eq. 27.34 sampled with a zero-order hold (exact discretisation by expm)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl

from screwzmp.control.actuators import M1, M2
from screwzmp.control.local import local_control, local_gains
from screwzmp.control.time_optimal import minimal_time
from screwzmp.errors import InvalidInputError

DT = 1e-3


def closed_loop(act, x0, load, omega, n=900, **kw):
    """Simulate ẋ = A x + f ΔP + b Δu exactly between samples, Δu from eq. 27.37."""
    g = local_gains(act, DT)
    M = np.zeros((5, 5))
    M[:3, :3], M[:3, 3], M[:3, 4] = act.A, act.f, act.b
    E = sl.expm(M * DT)
    x = np.array(x0, float)
    xs, us = [x.copy()], []
    for _ in range(n):
        u = float(local_control(g, x[0], x[1], x[2], load, omega, **kw))
        x = (E @ np.r_[x, load, u])[:3]
        xs.append(x.copy())
        us.append(u)
    return np.array(xs), np.array(us)


def test_gains_follow_from_eqs_27_35_and_27_36():
    for act in (M1, M2):
        g = local_gains(act, DT)
        d = act.a23 * act.b3 * DT
        assert g.d == pytest.approx(d)
        assert g.k1 == 0.0
        assert g.k2 == pytest.approx(-(act.a22 + act.a23 * act.a32 * DT) / d)
        assert g.k3 == pytest.approx(-act.a23 * (1 + act.a33 * DT) / d)
        assert g.k4 == pytest.approx(-act.f2 / d)
        assert g.k2_as_printed == pytest.approx((-act.a22 - act.a33 * DT) / d)
        # the one-sample current target: u = (dΔi/dt - a32 Δq̇ - a33 Δi)/b3 with
        # dΔi/dt = (Δi* - Δi)/Δt, Δi* from eq. 27.35 -- identical to the gain form
        dqd, di, dP, ustar = -0.2, 0.3, 12.0, 5.0
        i_star = act.current_for(ustar, dqd, dP)
        direct = act.input_for((i_star - di) / DT, dqd, di)
        gain_form = g.k2 * dqd + g.k3 * di + g.k4 * dP + g.k5(ustar)
        assert gain_form == pytest.approx(direct, rel=1e-12)


@pytest.mark.parametrize("act", [M1, M2])
def test_returns_in_about_the_minimal_time_with_bounded_acceleration(act):
    omega, load = 5.0, 20.0
    xs, _ = closed_loop(act, [0.2, 0.0, 0.0], load, omega, law="proximate")
    t = np.arange(len(xs)) * DT
    settled = np.flatnonzero(np.abs(xs[:, 0]) > 1e-3)[-1] * DT
    T_star = float(minimal_time(0.2, 0.0, omega))
    first = np.flatnonzero(np.abs(xs[:, 0]) < 1e-3)[0] * DT
    assert first == pytest.approx(T_star, abs=0.02)        # arrives in about the minimal time
    assert settled < 1.2 * T_star                          # and stays (no chattering tail)
    qdd = np.diff(xs[:, 1]) / DT
    assert np.max(np.abs(qdd[5:])) <= omega * 1.02
    assert abs(xs[-1, 0]) < 1e-5 and abs(xs[-1, 1]) < 1e-4
    # the current ends at the one that holds the load: a23 i + f2 P = 0
    assert xs[-1, 2] == pytest.approx(-act.f2 * load / act.a23, rel=1e-2)
    assert t[-1] > settled


def test_the_printed_k2_does_not_regulate_m2():
    xs, _ = closed_loop(M2, [0.2, 0.0, 0.0], 20.0, 5.0, law="proximate", printed_k2=True)
    assert np.max(np.abs(xs[-300:, 0])) > 1e-2  # it never settles: the back-EMF is not compensated


def test_without_force_feedback_a_constant_load_leaves_an_offset():
    load, bw = 20.0, 25.0
    xs, _ = closed_loop(M2, [0.0, 0.0, 0.0], load, 5.0, law="proximate", bandwidth=bw,
                        force_feedback=False, n=1500)
    # Δq̈ = u* + f2 ΔP with u* ≈ -bw² Δq near rest: offset f2 ΔP / bw²
    assert xs[-1, 0] == pytest.approx(M2.f2 * load / bw**2, rel=0.05)
    xs_ff, _ = closed_loop(M2, [0.0, 0.0, 0.0], load, 5.0, law="proximate", n=300)
    assert abs(xs_ff[-1, 0]) < 1e-6


def test_the_literal_bang_bang_law_chatters_at_the_sampling_rate():
    _, us = closed_loop(M1, [0.2, 0.0, 0.0], 0.0, 5.0, law="bang-bang")
    tail = np.sign(np.diff(us[-200:]))
    assert np.count_nonzero(np.diff(tail) != 0) > 50


def test_bad_parameters():
    with pytest.raises(InvalidInputError):
        local_gains(M1, 0.0)
    with pytest.raises(InvalidInputError):
        local_control(local_gains(M1, DT), 0, 0, 0, 0, 5.0, law="fuzzy")
