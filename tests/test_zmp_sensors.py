"""6-axis sensors / force plates (plate-depth term) and the three sensors of eq. 27.39."""

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from screwzmp.errors import ZmpUndefinedError
from screwzmp.geometry import Plane, Wrench
from screwzmp.zmp import (
    HUMAN_LAYOUT,
    SOLE,
    center_of_pressure,
    explicit_zmp,
    sensor_cop,
    three_sensor_deviation,
    three_sensor_zmp,
)
from tests.geometry_strategies import rel_close, vec3

S = settings(deadline=None, max_examples=60)


@S
@given(vec3(20.0), vec3(0.1), st.floats(-0.1, 0.1), st.floats(100, 800), st.booleans(), vec3(2.0))
def test_offset_sensor_equals_eq15_in_world(t, cop, dz, fz, z_down, mfree):
    """A sensor whose origin is dz above the surface along its own z axis (z up or down): its
    CoP formula equals eq. 15 applied to the world wrench, the ground being the sole plane."""
    R = np.diag([1.0, -1.0, -1.0]) if z_down else np.eye(3)  # a plate's z points down
    sensor = pin.SE3(R, np.array([0.3, -0.1, 0.0]) + R @ np.array([0, 0, dz]))
    ground = Plane([0, 0, 0], [0, 0, 1])
    # the ground reaction in world axes: force at the CoP plus a free moment about the normal
    cop_w = np.array([cop[0], cop[1], 0.0])
    f = np.array([t[0], t[1], fz])
    w = Wrench(f, np.cross(cop_w, f) + mfree[2] * np.array([0, 0, 1.0]))
    zw = explicit_zmp(w, ground)
    ws = w.expressed_in(sensor)
    zs = sensor_cop(ws.force, ws.moment, dz=dz)
    assert rel_close(sensor.act(zs), zw, 1e-9)
    # action or reaction: the same point
    assert rel_close(sensor_cop(-ws.force, -ws.moment, dz=dz), zs, 1e-12)


def test_force_plate_formula_of_the_data_readme():
    F, M, dz = np.array([12.0, -7.0, 600.0]), np.array([9.0, -30.0, 1.0]), 0.0594
    c = sensor_cop(F, M, dz=dz)
    assert c[0] == pytest.approx((-M[1] - F[0] * dz) / F[2])
    assert c[1] == pytest.approx((M[0] - F[1] * dz) / F[2])
    with pytest.raises(ZmpUndefinedError, match="nobody stands"):
        sensor_cop([[0, 0, 0.5]], [[0, 0, 0]], min_fz=1.0)
    assert np.isnan(sensor_cop([[0, 0, 0.5]], [[0, 0, 0]], min_fz=1.0, invalid="nan")).all()


@S
@given(st.floats(0, 400), st.floats(0, 400), st.floats(0, 400))
def test_three_sensors_are_the_cop_of_their_forces(ra, rb, rc):
    if ra + rb + rc < 1:
        return
    z = three_sensor_zmp(ra, rb, rc)
    assert rel_close(z, center_of_pressure(HUMAN_LAYOUT.positions(), [ra, rb, rc]), 1e-12)
    eps = 1e-12  # the heel sensor sits on the heel edge: allow rounding
    assert SOLE["x_min"] - eps <= z[0] <= SOLE["x_max"] + eps and SOLE["y_min"] - eps <= z[1] <= SOLE["y_max"] + eps


@S
@given(st.floats(1, 400), st.floats(-100, 100), st.floats(-100, 100), st.floats(-100, 100))
def test_eq_27_39_deviation_form(rb0, da, db, dc):
    """Nominal forces with the ZMP at point 0; eq. 27.39 gives the measured displacement."""
    L = HUMAN_LAYOUT
    ra0 = 2 * L.d1 * rb0 / L.d2  # d1 (R_B + R_C) = d2 R_A with R_B = R_C: nominal ZMP at 0
    nominal = three_sensor_zmp(ra0, rb0, rb0)
    assert np.abs(nominal).max() < 1e-12
    ra, rb, rc = ra0 + da, rb0 + db, rb0 + dc
    if min(ra, rb, rc) < 0:
        return
    measured = three_sensor_zmp(ra, rb, rc)
    assert rel_close(three_sensor_deviation(da, db, dc, ra + rb + rc), measured, 1e-12)


def test_batch_shapes():
    ra = np.array([100.0, 200.0, 300.0])
    assert three_sensor_zmp(ra, ra, ra).shape == (3, 3)
    assert sensor_cop(np.tile([0, 0, 100.0], (5, 1)), np.zeros((5, 3))).shape == (5, 3)


def test_sensor_arguments_are_checked():
    from screwzmp.errors import InvalidInputError

    with pytest.raises(InvalidInputError, match='"raise" or "nan"'):
        sensor_cop([0, 0, 0], [0, 0, 0], invalid="skip")  # a typo must not silently raise later
    with pytest.raises(InvalidInputError, match="min_fz"):
        sensor_cop([0, 0, 1], [0, 0, 0], min_fz="a lot")
    with pytest.raises(InvalidInputError, match="R_A"):
        three_sensor_zmp("heavy", 1.0, 1.0)
