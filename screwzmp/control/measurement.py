"""What the stance foot measures in the control example (seed 000, 27.3.2-27.3.3): the ground
wrench, the ZMP and its margin to the sole's edges, and the three sole sensors of Fig. 27.19.

* **Ground wrench**: the model's own (:meth:`screwzmp.models.biped.Biped.ground_wrench_pin`,
  pinocchio's RNEA, the force transmitted through joint q1), at the present state and
  acceleration of the full 20-link model.
* **ZMP** on the ground z = 0 (seed eq. 27.7 with the moment about O on the ground):
  ``x = -m_y/f_z``, ``y = m_x/f_z``.
* **Margin**: the distance from the ZMP to the nearest edge of the stance sole's support polygon
  (:func:`screwzmp.models.support.support_polygon`, single support), through its half-planes
  (:meth:`~screwzmp.models.support.SupportPolygon.half_planes`): ``min_k (c_k - n_k · p)``,
  positive inside, ≤ 0 once the ZMP has reached an edge — the instant the flat foot starts to
  rotate about that edge (seed Figs. 27.3b, 27.4). A non-positive normal force (the ground
  would have to pull) counts as lift-off.
* **Sensors** A, B, C (layout :data:`screwzmp.zmp.sensors.HUMAN_LAYOUT` by default): the
  statically determinate vertical forces carrying (f_z, m_x, m_y) (:func:`sensor_forces`), and
  the ZMP displacement they measure against their nominal readings (eq. 27.39, G's formula
  :func:`screwzmp.zmp.sensors.three_sensor_deviation` as a linear map).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from screwzmp.zmp.sensors import HUMAN_LAYOUT, SensorLayout, three_sensor_deviation

__all__ = ["EDGE_NAMES", "StanceFootSensing", "sensor_forces"]

#: names of the sole's edges by their outward normal (world: x forward, y left)
EDGE_NAMES = {(-1, 0): "heel", (1, 0): "toe", (0, -1): "outer (right) edge", (0, 1): "inner (left) edge"}
LIFT_OFF = "lift-off (the ground would have to pull)"


def sensor_forces(force, moment, layout: SensorLayout = HUMAN_LAYOUT) -> np.ndarray:
    """The vertical forces (R_A, R_B, R_C) (N) that three sole sensors of ``layout`` (sole frame =
    world with origin under the ankle, foot flat) read under the ground wrench (``force`` (…, 3),
    ``moment`` about the origin (…, 3), world): the statically determinate solution of
    ``R_A + R_B + R_C = f_z``, ``Σ y_i R_i = m_x``, ``-Σ x_i R_i = m_y``. Returns (…, 3)."""
    f = np.asarray(force, dtype=float)
    m = np.asarray(moment, dtype=float)
    P = layout.positions()
    A = np.array([np.ones(3), P[:, 1], -P[:, 0]])
    rhs = np.stack([f[..., 2], m[..., 0], m[..., 1]], axis=-1)
    return np.linalg.solve(A, rhs[..., None])[..., 0] if rhs.ndim > 1 else np.linalg.solve(A, rhs)


@dataclass(frozen=True, slots=True)
class Reading:
    """One sample's measurement: ``force``, ``moment`` (3,) world, about O; ``fz`` (N);
    ``zmp`` (2,) (x, y) m (NaN at lift-off); ``margin`` (m, -inf at lift-off); ``sensors`` (3,)
    R_A, R_B, R_C (N); ``measured_deviation`` (2,) (Δx, Δy) of eq. 27.39 (m)."""

    force: np.ndarray
    moment: np.ndarray
    fz: float
    zmp: np.ndarray
    margin: float
    sensors: np.ndarray
    measured_deviation: np.ndarray


class StanceFootSensing:
    """The measurements of the flat stance foot of ``biped`` (see the module text)."""

    def __init__(self, biped, layout: SensorLayout = HUMAN_LAYOUT):
        from screwzmp.models.support import support_polygon

        self.biped = biped
        self.layout = layout
        self.polygon = support_polygon(biped, mode="single")
        self.normals, self.offsets = self.polygon.half_planes()
        P3 = layout.positions()
        self._S_inv = np.linalg.inv(np.array([np.ones(3), P3[:, 1], -P3[:, 0]]))
        E = np.eye(3)
        # eq. 27.39 as a linear map (ΔR_A, ΔR_B, ΔR_C) -> R_z (Δx, Δy), coefficients read off
        # G's formula once so that the inner loop stays cheap
        self._D39 = three_sensor_deviation(E[0], E[1], E[2], np.ones(3), layout)[:, :2].T
        self._data = biped.model.createData()

    def read(self, qp: np.ndarray, vp: np.ndarray, ap: np.ndarray, sensors_nominal: np.ndarray) -> Reading:
        """Measure at the full pinocchio state (``qp``, ``vp``, ``ap``); ``sensors_nominal`` (3,)
        the nominal readings R°_A, R°_B, R°_C (N) for eq. 27.39."""
        force, moment = self.biped.ground_wrench_pin(qp, vp, ap, self._data)
        return self.reading(force, moment, sensors_nominal)

    def reading(self, force: np.ndarray, moment: np.ndarray, sensors_nominal: np.ndarray) -> Reading:
        """The measurement from a ground wrench (``force``, ``moment`` about O, world)."""
        fz, mx, my = float(force[2]), float(moment[0]), float(moment[1])
        Rs = self._S_inv @ np.array((fz, mx, my))
        if fz > 0:
            zmp = np.array((-my / fz, mx / fz))
            margin = float((self.offsets - self.normals @ zmp).min())
            meas = (self._D39 @ (Rs - sensors_nominal)) / fz                  # eq. 27.39
        else:
            zmp = np.full(2, np.nan)
            margin = -np.inf
            meas = np.full(2, np.nan)
        return Reading(force, moment, fz, zmp, margin, Rs, meas)

    def edge(self, zmp, fz: float) -> str:
        """The edge the ZMP ``zmp`` (x, y) has reached (the nearest one), or lift-off."""
        if not fz > 0:
            return LIFT_OFF
        k = int(np.argmin(self.offsets - self.normals @ np.asarray(zmp, float)[:2]))
        key = tuple(int(round(c)) for c in self.normals[k])
        return EDGE_NAMES.get(key, f"edge {k}")

    def margins(self, zmp: np.ndarray) -> np.ndarray:
        """Signed distance of ZMPs (N, 2|3) to the sole's polygon (m; -inf where not finite):
        :meth:`~screwzmp.models.support.SupportPolygon.signed_distance`."""
        z = np.asarray(zmp, float)
        ok = np.all(np.isfinite(z[:, :2]), axis=1)
        out = np.full(len(z), -np.inf)
        if ok.any():
            out[ok] = self.polygon.signed_distance(z[ok, :2])
        return out
