"""Semi-inverse gait synthesis with prescribed synergy (seed 000, section 27.2.1, eqs. 27.12-27.19).

The legs (q1-q8) walk the prescribed synergy (:mod:`screwzmp.synthesis.synergy`), the arms are
fixed to the chest (q11-q14 constant), the ZMP follows a prescribed law
(:mod:`screwzmp.synthesis.zmp_laws`), and the two trunk joints q9 (sagittal) and q10 (frontal)
are the compensating coordinates ``q^x`` of eq. 27.18.

The equations
-------------
The ZMP condition (27.12/27.14): the moments of the gravity and inertia forces of all links about
the two horizontal axes through the prescribed ZMP ``p`` vanish. Equivalently the ground wrench
``(f; m_O)`` the motion needs has ``(m_O − p × f)_x = (m_O − p × f)_y = 0``. The accelerations
enter linearly (27.16-27.17), so with the legs prescribed the condition reads (27.18)

    A(t, q^x) [q̈9, q̈10]ᵀ + b(t, q^x, q̇^x) = 0,       A ∈ R^{2×2},

a second-order ODE for the trunk. Its coefficients are computed from two parts:

* the lower body (links 1-8 with the pelvis, wholly prescribed): its gravito-inertial wrench
  ``W_L(t)`` from pinocchio's RNEA on the full model, minus what joint q9 transmits to the upper
  body (``data.f``), together with the pelvis placement, velocity and acceleration — computed
  once per time node, whatever the trunk does;
* the upper body (links 9-14: massless link 9, trunk, arms fixed to it) is one rigid body ``U``
  hanging from the pelvis on two revolute joints; its composite mass, mass centre and inertia
  come from the pinocchio model, its kinematics and Newton-Euler wrench are written out here in
  vectorised numpy, with the columns of ``A`` in closed form.

This reduced route is independent of the check: :func:`synthesize` recomputes the ZMP of the
synthesised motion from the full multibody dynamics (``Biped.zmp_many``, RNEA over all 14
links) and refuses (SolverError) a result that misses the prescribed law by more than 1 mm.

Repeatability (27.19) closes the boundary-value problem: after a half-step the legs swap roles
and the world is mirrored (y → −y), so the sagittal angle repeats and the frontal one changes
sign: ``q9(T/2) = q9(0)``, ``q̇9(T/2) = q̇9(0)``, ``q10(T/2) = −q10(0)``, ``q̇10(T/2) = −q̇10(0)``
(the prescribed legs meet their conditions by construction). It is solved by **multiple
shooting**: the half-step is cut at the law's jumps (the ODE's right-hand side jumps there)
and into pieces of at most 0.05 s (all pieces are integrated at once, so short pieces mean few
sequential steps); each piece is integrated by classical RK4 on a grid that
contains every output sample (step ≤ 5 ms), all pieces and their finite-difference
perturbations at once (one vectorised batch); Newton's method on the matching and repeatability
conditions converges in a few iterations. If it does not — or the trunk would have to lean by
more than 80°, or the ZMP equations become singular — SolverError says so: there is no
periodic solution, and none is returned.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from screwzmp.errors import InvalidInputError, SolverError
from screwzmp.geometry.frames import axis_rotation, skew
from screwzmp.progress import ProgressCallback, report
from screwzmp.synthesis.gait_zmp import GaitZmp
from screwzmp.synthesis.pelvis_synergy import pelvis_synergy
from screwzmp.synthesis.synergy import prescribed_synergy
from screwzmp.synthesis.zmp_laws import zmp_law

__all__ = [
    "REPEAT_SIGNS",
    "ZMP_TOLERANCE",
    "ShootingGrid",
    "SynthesisResult",
    "TrunkModel",
    "integrate",
    "make_synergy",
    "multibody_check",
    "newton_step",
    "shooting_grid",
    "solve_periodic",
    "synthesize",
]

#: Repeatability signs of (q9, q10, q̇9, q̇10) after a half-step (eq. 27.19, mirror y → −y).
REPEAT_SIGNS = np.array([1.0, -1.0, 1.0, -1.0])
#: The synthesised motion's multibody ZMP must follow the law within this distance [m].
ZMP_TOLERANCE = 1e-3
#: Largest number of output samples of one half-step (keeps a request's cost bounded).
MAX_SAMPLES = 1500
#: Longest shooting piece [s]: 0.05 s (15 pieces a half-step, ten RK4 steps each, all at once).
_MAX_PIECE = 0.05
#: Largest RK4 step [s] (5 ms: the trunk angles differ from 1.25 ms steps by < 1e-7 rad).
_MAX_STEP = 0.005
_MAX_TRUNK = np.deg2rad(80.0)


def _mv(R, x):
    """R x over the leading axes: (..., 3, 3) × (3,) or (..., 3) → (..., 3)."""
    if x.ndim == 1:
        return R @ x
    return (R @ x[..., None])[..., 0]


_I1 = np.array([1, 2, 0])
_I2 = np.array([2, 0, 1])


def _cross(a, b):
    """a × b over the last axis (3,), broadcasting; np.cross's axis handling costs more than
    the arithmetic for these small batches (same arithmetic: a1 b2 − a2 b1, …)."""
    return a[..., _I1] * b[..., _I2] - a[..., _I2] * b[..., _I1]


@dataclass
class TrunkModel:
    """The upper body U (14-link: links 9-14; 20-link: 15-20; arms fixed) on the pelvis, and the
    prescribed lower body.

    Built from a biped and a fixed arm posture. ``prescribed(q, v, a)`` evaluates, for (N, n)
    states of the whole model (trunk angles ignored), the pelvis kinematics and the lower-body
    wrench; ``condition(...)`` gives the ZMP condition's ``A`` (…, 2, 2) and ``b`` (…, 2).
    """

    biped: Any
    arms: np.ndarray
    mass: float = field(init=False)
    com_local: np.ndarray = field(init=False)  # U's mass centre in joint-10 frame
    inertia_local: np.ndarray = field(init=False)  # about the mass centre, joint-10 frame

    def __post_init__(self) -> None:
        b = self.biped
        m = b.model
        self.i_trunk = b.index("trunk_sagittal")  # 8 (14-link: q9) or 14 (20-link: q15)
        self.i_arms = slice(self.i_trunk + 2, b.n)
        self.j9 = int(b._jid[self.i_trunk])
        self.j10 = int(b._jid[b.index("trunk_frontal")])
        self.j5 = int(m.parents[self.j9])  # the pelvis' joint (14-link q5, 20-link q8)
        self.j1 = int(b._jid[0])
        if m.parents[self.j10] != self.j9 or b.index("trunk_frontal") != self.i_trunk + 1:
            raise InvalidInputError("the trunk must hang on the pelvis by its sagittal then its "
                                    "frontal joint", model=b.name)
        M9, M10 = m.jointPlacements[self.j9], m.jointPlacements[self.j10]
        self.R_p9, self.t_p9 = M9.rotation.copy(), M9.translation.copy()
        self.R_910, self.t_910 = M10.rotation.copy(), M10.translation.copy()
        self.a9 = np.asarray(b.table.link(b.index("trunk_sagittal") + 1).axis, float)
        self.a10 = np.asarray(b.table.link(b.index("trunk_frontal") + 1).axis, float)
        self.K9, self.K10 = skew(self.a9), skew(self.a10)
        self.KK9, self.KK10 = self.K9 @ self.K9, self.K10 @ self.K10
        # composite inertia of the subtree of q9 (U) in joint-10's frame, arms at their posture
        q = np.zeros(b.n)
        q[self.i_arms] = self.arms
        d = m.createData()
        pin.forwardKinematics(m, d, b.to_pin_order(q))
        sub = [j for j in range(1, m.njoints) if self._in_subtree(m, j, self.j9)]
        Y = pin.Inertia.Zero()
        o10 = d.oMi[self.j10]
        for j in sub:
            Y = Y + (o10.actInv(d.oMi[j])).act(m.inertias[j])
        self.mass = float(Y.mass)
        self.com_local = np.array(Y.lever)
        self.inertia_local = np.array(Y.inertia)  # about the mass centre (pinocchio convention)
        self.subtree = sub

    @staticmethod
    def _in_subtree(m, j: int, root: int) -> bool:
        while j > 0:
            if j == root:
                return True
            j = m.parents[j]
        return False

    def prescribed(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> dict:
        """Pelvis kinematics and lower-body wrench at (N, n) states (seed order).

        Returns dict of arrays: ``R`` (N,3,3) pelvis rotation, ``p`` (N,3) origin, ``w``, ``al``
        (N,3) angular velocity/acceleration (world), ``acc`` (N,3) classical acceleration of the
        pelvis origin (world), ``fL``, ``mL`` (N,3) ground wrench the lower body alone needs
        (force, moment about O, world)."""
        b = self.biped
        m = b.model
        d = b.data
        Q, V, A = b.to_pin_order(q), b.to_pin_order(v), b.to_pin_order(a)
        N = Q.shape[0]
        out = {k: np.empty((N, 3)) for k in ("p", "w", "al", "acc", "fL", "mL")}
        out["R"] = np.empty((N, 3, 3))
        j1, j5, j9 = self.j1, self.j5, self.j9
        for k in range(N):
            pin.forwardKinematics(m, d, Q[k], V[k], A[k])  # oMi, v, a (rnea does not set oMi)
            M = d.oMi[j5]
            vl, al = d.v[j5].copy(), d.a[j5].copy()
            pin.rnea(m, d, Q[k], V[k], A[k])
            f1 = d.oMi[j1].act(d.f[j1])
            f9 = d.oMi[j9].act(d.f[j9])
            out["fL"][k] = f1.linear - f9.linear
            out["mL"][k] = f1.angular - f9.angular
            R = M.rotation
            out["R"][k] = R
            out["p"][k] = M.translation
            out["w"][k] = R @ vl.angular
            out["al"][k] = R @ al.angular
            out["acc"][k] = R @ (al.linear + np.cross(vl.angular, vl.linear))
        # the parts of the trunk's kinematics that do not depend on the trunk's own state
        RP, pP, wP, aP = out["R"], out["p"], out["w"], out["al"]
        out["R9base"] = RP @ self.R_p9
        out["e9"] = _mv(out["R9base"], self.a9)
        out["o9"] = pP + _mv(RP, self.t_p9)
        r9 = out["o9"] - pP
        out["acc9"] = out["acc"] + _cross(aP, r9) + _cross(wP, _cross(wP, r9))
        return out

    def condition(self, pre: dict, x: np.ndarray, zmp: np.ndarray):
        """ZMP condition at trunk states ``x`` (..., 4) = (q9, q10, q̇9, q̇10) with the prescribed
        part ``pre`` (arrays broadcastable to ``x``'s leading shape) and ZMP ``zmp`` (..., 3).

        Returns ``A`` (..., 2, 2), ``b`` (..., 2): horizontal ground moment about the ZMP =
        A [q̈9, q̈10] + b (N m), and the U state pieces (for diagnostics)."""
        g = self.biped.gravity
        q9, q10, w9, w10 = x[..., 0], x[..., 1], x[..., 2], x[..., 3]
        wP, aP = pre["w"], pre["al"]
        R9base, e9, o9, acc9 = pre["R9base"], pre["e9"], pre["o9"], pre["acc9"]
        R9 = R9base @ axis_rotation(self.a9, q9, self.K9, self.KK9)
        R10base = R9 @ self.R_910
        e10 = _mv(R10base, self.a10)
        R10 = R10base @ axis_rotation(self.a10, q10, self.K10, self.KK10)
        o10 = o9 + _mv(R9, self.t_910)
        om9 = wP + w9[..., None] * e9
        om10 = om9 + w10[..., None] * e10
        al9_0 = aP + _cross(wP, w9[..., None] * e9)
        al10_0 = al9_0 + _cross(om9, w10[..., None] * e10)
        d910 = o10 - o9
        acc10_0 = acc9 + _cross(al9_0, d910) + _cross(om9, _cross(om9, d910))
        c = o10 + _mv(R10, self.com_local)
        rc = c - o10
        accc_0 = acc10_0 + _cross(al10_0, rc) + _cross(om10, _cross(om10, rc))
        Iw = R10 @ self.inertia_local @ np.swapaxes(R10, -1, -2)
        mU = self.mass
        fU = mU * (accc_0 - g)
        arm = c - zmp
        mLp = pre["mLp"] if "mLp" in pre else pre["mL"] - _cross(zmp, pre["fL"])
        m_p0 = _cross(arm, fU) + _mv(Iw, al10_0) + _cross(om10, _mv(Iw, om10)) + mLp
        col9 = _cross(arm, mU * _cross(e9, c - o9)) + _mv(Iw, e9)
        col10 = _cross(arm, mU * _cross(e10, rc)) + _mv(Iw, e10)
        A = np.stack([col9[..., :2], col10[..., :2]], axis=-1)
        return A, m_p0[..., :2]

    def accelerations(self, pre: dict, x: np.ndarray, zmp: np.ndarray) -> np.ndarray:
        """(q̈9, q̈10) (..., 2) that put the ZMP at ``zmp``: solve A ä = −b (27.18)."""
        A, bb = self.condition(pre, x, zmp)
        det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
        if np.any(~np.isfinite(det)) or np.any(np.abs(det) < 1e-9):
            raise SolverError("the trunk cannot move the ZMP here (the ZMP equations 27.18 are "
                              "singular)", det=float(np.nanmin(np.abs(det))))
        a0 = (-A[..., 1, 1] * bb[..., 0] + A[..., 0, 1] * bb[..., 1]) / det
        a1 = (A[..., 1, 0] * bb[..., 0] - A[..., 0, 0] * bb[..., 1]) / det
        return np.stack([a0, a1], axis=-1)


@dataclass(frozen=True)
class SynthesisResult:
    """A synthesised half-step or half-cycle (seed joint order, SI units, radians).

    ``t`` (N,) [s]; ``q``, ``v``, ``a`` (N, n); ``phase`` (N,) "single" | "double";
    ``zmp_reference`` (N, 3) the prescribed ZMP; ``zmp`` (N, 3) the ZMP recomputed from the full
    multibody dynamics; ``zmp_error`` (N,) their distance [m]; ``torques`` (N, n) P = H q̈ + h
    (27.27; P1, P2 at the unpowered foot edge are the moments the sole's pressure supplies);
    ``powered`` (n,) bool; ``ground_force``, ``ground_moment`` (N, 3) (moment about O);
    ``vertical_reaction`` (N,) [N]; ``friction_demand`` (N,) |horizontal force| / vertical force
    (the least friction coefficient the motion needs); ``vertical_moment`` (N,) M_V [N m], the
    moment about the vertical axis through the ZMP that friction must supply (eqs. 27.13,
    27.15: assumed available, not imposed); ``torsion_demand`` (N,) the least friction
    coefficient that moment needs from a uniformly loaded sole about the ZMP,
    |M_V| / (R_z ρ̄), ρ̄ the sole's mean distance from the ZMP (single support; in double
    support the cheaper of a friction couple between the feet and torsion under both soles,
    see :func:`_double_support_twist`); ``feet`` (dict, double support: each foot's vertical
    and friction force by eqs. 27.20-27.26, the couple that gives M_V and both demands, NaN
    elsewhere); ``repeatability`` (4,) residuals of eq. 27.19 (trunk
    sagittal, frontal and their rates); ``trunk`` (2,) the seed numbers of the compensating
    joints; ``law`` (:class:`~screwzmp.synthesis.gait_zmp.GaitZmp`), ``synergy``;
    ``iterations`` (Newton); ``method`` "semi-inverse"; ``model`` the biped's name.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    zmp_reference: np.ndarray
    zmp: np.ndarray
    zmp_error: np.ndarray
    torques: np.ndarray
    powered: np.ndarray
    ground_force: np.ndarray
    ground_moment: np.ndarray
    vertical_reaction: np.ndarray
    friction_demand: np.ndarray
    repeatability: np.ndarray
    law: Any
    synergy: Any
    iterations: int
    phase: np.ndarray = None
    vertical_moment: np.ndarray = None
    torsion_demand: np.ndarray = None
    feet: dict = None
    trunk: tuple = (9, 10)
    model: str = "vukobratovic14"
    method: str = "semi-inverse"

    def as_dict(self) -> dict:
        """Plain data for the REST answer (lists, seed order, radians)."""
        return {
            "method": self.method, "model": self.model,
            "t": self.t, "q": self.q, "v": self.v, "a": self.a, "phase": self.phase,
            "joint_names": [f"q{k + 1}" for k in range(self.q.shape[1])],
            "trunk_joints": [f"q{k}" for k in self.trunk],
            "zmp_reference": self.zmp_reference, "zmp": self.zmp, "zmp_error": self.zmp_error,
            "zmp_error_max": float(np.max(self.zmp_error)),
            "torques": self.torques, "powered": self.powered,
            "ground_force": self.ground_force, "ground_moment": self.ground_moment,
            "vertical_reaction": self.vertical_reaction, "friction_demand": self.friction_demand,
            "vertical_moment": self.vertical_moment, "torsion_demand": self.torsion_demand,
            "feet": self.feet,
            "repeatability": self.repeatability,
            "repeatability_max": float(np.max(np.abs(self.repeatability))),
            "law": self.law.single.as_dict(), "zmp_law_per_phase": self.law.as_dict(),
            "synergy": self.synergy.describe(),
            "iterations": self.iterations,
        }

    to_dict = as_dict  # the earlier name


@dataclass
class ShootingGrid:
    """Multiple-shooting pieces and their RK4 grids over ``[0, T]``.

    ``cuts`` (K+1,) piece boundaries [s] (the law's jumps, the phase boundary and pieces of at
    most 0.05 s); ``tg`` (K, J+1) RK4 nodes per piece, padded with zero-length steps (identity
    steps of RK4); ``h`` (K, J) step sizes; ``tm`` (K, J) midpoints; ``pieces`` the unpadded node
    arrays. Every output sample and every cut is a node."""

    cuts: np.ndarray
    pieces: list
    tg: np.ndarray
    h: np.ndarray
    tm: np.ndarray

    @property
    def K(self) -> int:
        """The number of shooting pieces K."""
        return self.tg.shape[0]

    @property
    def J(self) -> int:
        """The number of RK4 steps J of the longest piece."""
        return self.tg.shape[1] - 1


def shooting_grid(T: float, samples: np.ndarray, breaks) -> ShootingGrid:
    """Cut ``[0, T]`` at ``breaks`` and into pieces of at most ``_MAX_PIECE``; RK4 nodes at every
    sample, steps of at most ``_MAX_STEP``."""
    cuts = [0.0]
    for b in list(breaks) + [T]:
        lo = cuts[-1]
        if b <= lo + 1e-12:
            continue
        n = int(np.ceil((b - lo) / _MAX_PIECE - 1e-9))
        cuts.extend(lo + (b - lo) * np.arange(1, n + 1) / n)
    cuts = np.array(cuts)
    nodes = np.unique(np.concatenate([samples, cuts]))
    pieces = []
    for k in range(len(cuts) - 1):
        lo, hi = cuts[k], cuts[k + 1]
        pts = nodes[(nodes >= lo - 1e-12) & (nodes <= hi + 1e-12)]
        pts[0], pts[-1] = lo, hi
        fine = [pts[0]]
        for x0, x1 in zip(pts[:-1], pts[1:]):
            m = max(1, int(np.ceil((x1 - x0) / _MAX_STEP - 1e-9)))
            fine.extend(x0 + (x1 - x0) * np.arange(1, m + 1) / m)
        pieces.append(np.array(fine))
    J = max(len(p) for p in pieces) - 1
    tg = np.empty((len(pieces), J + 1))
    for k, p in enumerate(pieces):
        tg[k, : len(p)] = p
        tg[k, len(p):] = p[-1]
    h = np.diff(tg, axis=1)
    return ShootingGrid(cuts=cuts, pieces=pieces, tg=tg, h=h, tm=tg[:, :-1] + 0.5 * h)


def _zmp_on_grid(law, grid: ShootingGrid):
    """The ZMP at every RK4 node and midpoint (K, J+1, 3), (K, J, 3). In single support the law
    is constant on each piece (its value inside the piece: right-continuous at the jumps, and a
    stage at the start of a piece uses the piece's own value); in double support it moves."""
    J = grid.J
    mid = 0.5 * (grid.cuts[:-1] + grid.cuts[1:])
    const = law(mid)  # (K, 3)
    zn = np.repeat(const[:, None, :], J + 1, axis=1)
    zm = np.repeat(const[:, None, :], J, axis=1)
    dbl = mid > law.single_support + 1e-12
    if np.any(dbl):
        zn[dbl] = law(grid.tg[dbl].ravel()).reshape(-1, J + 1, 3)
        zm[dbl] = law(grid.tm[dbl].ravel()).reshape(-1, J, 3)
    return zn, zm


def _prescribed_on_grid(trunk: TrunkModel, syn, grid: ShootingGrid):
    """The prescribed part (pelvis kinematics, lower-body wrench) at every node and midpoint,
    each value a (K, J+1, ...) or (K, J, ...) array (computed once per distinct time)."""
    b = trunk.biped
    all_t = np.concatenate([grid.tg.ravel(), grid.tm.ravel()])
    uniq, inv = np.unique(np.round(all_t, 12), return_inverse=True)
    qp, vp, ap = syn.full(uniq, b.n)
    qp[:, trunk.i_arms] = trunk.arms
    pre_u = trunk.prescribed(qp, vp, ap)
    node_idx = inv[: grid.tg.size].reshape(grid.tg.shape)
    mid_idx = inv[grid.tg.size:].reshape(grid.tm.shape)
    return ({k: v[node_idx] for k, v in pre_u.items()}, {k: v[mid_idx] for k, v in pre_u.items()})


def _steps(grid: ShootingGrid, pre, zmp) -> list:
    """Per RK4 step j: (h, prescribed part at the node, midpoint and next node, ZMP there), each
    (K, 1, ...) to broadcast over the batch; made once per grid (cached on the ``pre`` tuple's
    first dict) — with the lower body's moment about the ZMP, which does not depend on the
    trunk."""
    pre_n, pre_m = pre
    cache = pre_n.get("_steps")
    if cache is not None and cache[0] is zmp:
        return cache[1]
    zn, zm = zmp
    pn, pm = dict(pre_n), dict(pre_m)
    pn.pop("_steps", None)
    pm.pop("_steps", None)
    pn["mLp"] = pn["mL"] - _cross(zn, pn["fL"])
    pm["mLp"] = pm["mL"] - _cross(zm, pm["fL"])

    def take(d, j):
        return {k: v[:, j][:, None] for k, v in d.items()}

    steps = [(grid.h[:, j][:, None, None], take(pn, j), take(pm, j), take(pn, j + 1),
              zn[:, j][:, None], zm[:, j][:, None], zn[:, j + 1][:, None]) for j in range(grid.J)]
    pre_n["_steps"] = (zmp, steps)
    return steps


def integrate(trunk: TrunkModel, grid: ShootingGrid, pre, zmp, X0: np.ndarray, keep: bool = False):
    """Classical RK4 of the trunk ODE (27.18) over every piece at once.

    ``pre`` = (nodes, mids) from :func:`_prescribed_on_grid`, ``zmp`` = (nodes, mids) from
    :func:`_zmp_on_grid`, ``X0`` (K, B, 4) start states (B a batch: the Newton perturbations).
    Returns the end states (K, B, 4), and with ``keep`` also the path (K, J+1, B, 4)."""
    steps = _steps(grid, pre, zmp)

    def rhs(x, p, z):
        return np.concatenate([x[..., 2:], trunk.accelerations(p, x, z)], axis=-1)

    x = X0
    path = [x] if keep else None
    for j in range(grid.J):
        hj, p0, pm, p1, z0, z_m, z1 = steps[j]
        k1 = rhs(x, p0, z0)
        k2 = rhs(x + 0.5 * hj * k1, pm, z_m)
        k3 = rhs(x + 0.5 * hj * k2, pm, z_m)
        k4 = rhs(x + hj * k3, p1, z1)
        x = x + hj / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        if not np.all(np.isfinite(x)) or np.any(np.abs(x[..., :2]) > _MAX_TRUNK):
            raise SolverError("no periodic solution found: holding the ZMP on this law would "
                              "make the trunk lean by more than 80°", time=float(grid.tg[0, j]))
        if keep:
            path.append(x)
    return (x, np.stack(path, axis=1)) if keep else x


def newton_step(trunk, grid, pre, zmp, X: np.ndarray, eps: float = 1e-6):
    """One Newton step on the matching and repeatability conditions (27.19) of the multiple
    shooting: residual ``r`` (K, 4) (piece k's end minus piece k+1's start; the last piece's
    end, mirrored by :data:`REPEAT_SIGNS`, minus the first start) and the update ``dX`` (K, 4),
    from finite-difference sensitivities of every piece (one batch of 5 integrations), and the
    path (K, J+1, 4) of the unperturbed states ``X``."""
    K = grid.K
    batch = np.repeat(X[:, None, :], 5, axis=1)
    for i in range(4):
        batch[:, i + 1, i] += eps
    end, path = integrate(trunk, grid, pre, zmp, batch, keep=True)
    phi = end[:, 0, :]
    Jk = (end[:, 1:, :] - phi[:, None, :]).transpose(0, 2, 1) / eps  # (K, 4, 4) dΦ/dx
    D = np.diag(REPEAT_SIGNS)
    r = np.empty((K, 4))
    r[:-1] = phi[:-1] - X[1:]
    r[-1] = D @ phi[-1] - X[0]
    Jac = np.zeros((4 * K, 4 * K))
    for k in range(K - 1):
        Jac[4 * k:4 * k + 4, 4 * k:4 * k + 4] = Jk[k]
        Jac[4 * k:4 * k + 4, 4 * (k + 1):4 * (k + 1) + 4] = -np.eye(4)
    Jac[-4:, -4:] = D @ Jk[-1]
    Jac[-4:, :4] -= np.eye(4)
    try:
        dX = np.linalg.solve(Jac, -r.ravel()).reshape(K, 4)
    except np.linalg.LinAlgError:
        raise SolverError("no periodic solution: the repeatability conditions (27.19) are "
                          "singular for this law", residual=float(np.max(np.abs(r)))) from None
    return r, dX, path[:, :, 0, :]


def solve_periodic(trunk, grid, pre, zmp, tol: float, max_iterations: int, progress=None):
    """Newton's method from the upright trunk (all pieces start at 0) until the matching and
    repeatability residual is below ``tol``. Returns (piece start states (K, 4), iterations, the
    integrated path of those states (K, J+1, 4))."""
    X = np.zeros((grid.K, 4))
    prev = np.inf
    for it in range(1, max_iterations + 1):
        r, dX, path = newton_step(trunk, grid, pre, zmp, X)
        norm = float(np.max(np.abs(r)))
        report(progress, 0.1 + 0.7 * min(1.0, it / 6.0), f"Newton iteration {it}: residual {norm:.1e}")
        if norm < tol:
            return X, it, path
        if it > 8 and norm > 0.5 * prev:
            raise SolverError("no periodic solution: Newton's method on the repeatability "
                              "conditions (27.19) does not converge", residual=norm, iterations=it)
        prev = norm
        X = X + dX
    raise SolverError("no periodic solution: Newton's method did not reach the repeatability "
                      "conditions (27.19)", residual=norm, iterations=max_iterations)


def _states_at_samples(grid: ShootingGrid, path: np.ndarray, samples: np.ndarray) -> np.ndarray:
    """Trunk states (N, 4) at the samples, read off the integrated path (K, J+1, 4)."""
    xs = np.empty((len(samples), 4))
    taken = np.zeros(len(samples), bool)
    for k, p in enumerate(grid.pieces):
        for j, tj in enumerate(p):
            m = np.abs(samples - tj) < 1e-9
            if np.any(m):
                # a sample on a cut belongs to the later piece (right-continuous law)
                xs[m] = path[k, j]
                taken[m] = True
    if not taken.all():  # pragma: no cover - every sample is a grid node
        raise SolverError("internal: a sample is not on the integration grid")
    return xs


def _mean_distance(sole: dict, p: np.ndarray, n: int = 24) -> np.ndarray:
    """Mean distance [m] of the stance sole's points (uniform grid) from the points p (N, 2)."""
    xs = np.linspace(-sole["heel"], sole["toe"], 2 * n + 1)[1::2]
    ys = np.linspace(-0.5 * sole["width"], 0.5 * sole["width"], n + 1)[1::2]
    G = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    return np.mean(np.linalg.norm(G[None, :, :] - p[:, None, :], axis=-1), axis=1)


def _double_support_twist(sole: dict, law, dist: dict, MV: np.ndarray, Rz: np.ndarray):
    """Where M_V comes from in double support, and the friction it needs.

    The seed's split (27.20-27.26) makes each foot's reaction a pure force through its pressure
    centre, with friction in proportion to the load (27.23): those forces have no moment about
    the vertical through the ZMP. The motion needs M_V (the trunk's two joints are spent on the
    horizontal rows, eq. 27.24), and two feet can give it in two ways:

    * a **friction couple** — ``+c`` under foot a, ``−c`` under foot b, ``c ⊥ (p_a − p_b)``,
      ``|c| = |M_V| / |p_a − p_b|`` (the least such couple): both reactions stay pure forces
      (27.20 holds), but the friction no longer follows the load (27.23 does not). The twist
      alone needs ``|c| / min(R_a, R_b)`` — cheap when both feet carry weight (lever ≈ the
      distance between the feet), impossible as one foot unloads;
    * **torsion** under the soles, shared in proportion to their loads: the twist alone needs
      ``|M_V| / (R_z ρ̄)``, ρ̄ the smaller of the soles' mean distances from their pressure
      centres (the single-support measure of :class:`SynthesisResult`; 27.20 does not hold).

    Returns ``(demand, parts)``: the smaller of the two demands per sample (the
    ``torsion_demand`` of a double-support sample) and the arrays ``couple`` (M, 2) [N],
    ``twist_demand_couple``, ``twist_demand_torsion`` (M,) and ``twist_by`` ("couple" |
    "torsion", the cheaper)."""
    pa, pb = np.asarray(dist["p_a"]), np.asarray(dist["p_b"])
    d = pa - pb
    dd = np.sum(d * d, axis=1)
    c = (MV / dd)[:, None] * np.stack([-d[:, 1], d[:, 0]], axis=1)
    light = np.minimum(dist["R_a"], dist["R_b"])
    by_couple = np.where(light > 0, np.linalg.norm(c, axis=1) / np.where(light > 0, light, 1.0), np.inf)
    front = np.array([law.step_length, law.step_width])
    rho = np.minimum(_mean_distance(sole, pa), _mean_distance(sole, (pb - front) * [1.0, -1.0]))
    by_torsion = np.abs(MV) / (Rz * rho)
    parts = {"couple": c, "twist_demand_couple": by_couple, "twist_demand_torsion": by_torsion,
             "twist_by": np.where(by_couple <= by_torsion, "couple", "torsion")}
    return np.minimum(by_couple, by_torsion), parts


def multibody_check(biped, trunk: TrunkModel, syn, law, samples: np.ndarray, xs: np.ndarray,
                    arms: np.ndarray) -> dict:
    """The synthesised motion at the samples, checked with the full multibody dynamics: the
    ZMP of ``biped.zmp_many`` (RNEA over all links) must follow the law within
    :data:`ZMP_TOLERANCE` and the ground must push; then the torques (27.27), the friction
    demand, M_V about the vertical through the ZMP (27.13/27.15) and, in double support, the
    feet's shares (27.20-27.26). Returns the fields of :class:`SynthesisResult`."""
    Q, V, A = syn.full(samples, biped.n)
    Q[:, trunk.i_arms] = arms
    zref = law(samples)
    pre_s = trunk.prescribed(Q, V, A)
    acc = trunk.accelerations(pre_s, xs, zref)
    it = trunk.i_trunk
    Q[:, it:it + 2], V[:, it:it + 2], A[:, it:it + 2] = xs[:, :2], xs[:, 2:], acc
    zb = biped.zmp_many(Q, V, A)
    if np.any(zb.forces[:, 2] <= 0.0):
        k = int(np.argmax(zb.forces[:, 2] <= 0.0))
        raise SolverError("no walkable solution: the vertical reaction would vanish at "
                          f"t = {samples[k]:.2f} s (the ground would have to pull the stance foot)",
                          time=float(samples[k]), vertical_reaction=float(zb.forces[k, 2]))
    err = np.linalg.norm(zb.zmp[:, :2] - zref[:, :2], axis=1)
    err = np.where(np.isfinite(err), err, np.inf)
    if np.max(err) > ZMP_TOLERANCE:
        k = int(np.argmax(err))
        raise SolverError("the synthesised motion misses the prescribed ZMP (checked with the full "
                          f"multibody dynamics) by {err[k] * 1000:.1f} mm at t = {samples[k]:.2f} s",
                          error=float(err[k]), time=float(samples[k]))
    P = biped.inverse_dynamics(Q, V, A)
    F, M = zb.forces, zb.moments
    fz = F[:, 2]
    p = zb.zmp
    MV = M[:, 2] - (p[:, 0] * F[:, 1] - p[:, 1] * F[:, 0])  # (m_O − p × f)_z, eq. 27.15
    phase = law.phase(samples)
    single = phase == "single"
    torsion = np.full(len(samples), np.nan)
    if np.any(single):
        torsion[single] = np.abs(MV[single]) / (fz[single] * _mean_distance(biped.sole, p[single, :2]))
    feet = None
    if np.any(~single):
        from screwzmp.synthesis.double_support import Foot, distribute_many

        cx = 0.5 * (biped.sole["toe"] - biped.sole["heel"])
        fa = Foot((cx, 0.0), 0.0, biped.sole["length"], biped.sole["width"])
        fb = Foot((law.step_length + cx, law.step_width), 0.0, biped.sole["length"], biped.sole["width"])
        dbl = np.flatnonzero(~single)
        dist = distribute_many(p[dbl, :2], F[dbl], fa, fb, mu=1e6)
        feet = {k: np.full((len(samples),) + np.shape(dist[k])[1:], np.nan) for k in
                ("R_a", "R_b", "T_a", "T_b", "p_a", "p_b")}
        for k in feet:
            feet[k][dbl] = dist[k]
        torsion[dbl], twist = _double_support_twist(biped.sole, law, dist, MV[dbl], fz[dbl])
        feet.update({k: np.full((len(samples),) + np.shape(v)[1:], np.nan) for k, v in twist.items()
                     if k != "twist_by"})
        for k, v in twist.items():
            if k != "twist_by":
                feet[k][dbl] = v
        feet["twist_by"] = np.full(len(samples), "", dtype=object)
        feet["twist_by"][dbl] = twist["twist_by"]
        feet["rear"] = "a (the stance foot of single support)"
        feet["front"] = "b (the foot that has just landed)"
    return {"q": Q, "v": V, "a": A, "zmp_reference": zref, "zmp": zb.zmp, "zmp_error": err,
            "torques": P, "ground_force": F, "ground_moment": M, "vertical_reaction": fz,
            "friction_demand": np.linalg.norm(F[:, :2], axis=1) / fz, "vertical_moment": MV,
            "torsion_demand": torsion, "feet": feet, "phase": phase}


def _sample_times(T: float, rate: float) -> np.ndarray:
    nS = int(np.floor(T * rate + 1e-9))
    samples = np.arange(nS + 1) / rate
    if samples[-1] < T - 1e-12:
        samples = np.append(samples, T)
    return samples


def make_synergy(biped, synergy="pendulum", step_length: float = 0.6, half_step: float = 0.75,
                 double_support_fraction: float = 0.0, swing_foot: str = "human", **options):
    """The prescribed synergy of the legs: ``"pendulum"`` (default; the hip keeps moving
    through the exchange, :func:`~screwzmp.synthesis.pelvis_synergy.pelvis_synergy`, both
    models, double support allowed) or ``"human-angles"`` (the human joint angles on the flat
    foot, :func:`~screwzmp.synthesis.synergy.prescribed_synergy`; 14-link, single support; its
    hip stalls at the exchange). A synergy object is returned as it is."""
    if not isinstance(synergy, str):
        return synergy
    if synergy == "pendulum":
        return pelvis_synergy(biped, step_length, half_step, double_support_fraction, **options)
    if synergy == "human-angles":
        if double_support_fraction:
            raise InvalidInputError("the human-angle synergy has no double-support phase; use "
                                    'synergy="pendulum"', double_support_fraction=double_support_fraction)
        if options:
            raise InvalidInputError("the human-angle synergy takes no options", options=sorted(options))
        return prescribed_synergy(biped, step_length, half_step, swing_foot)
    raise InvalidInputError('synergy must be "pendulum" or "human-angles"', synergy=str(synergy))


def synthesize(biped=None, law: Any = "I", step_length: float = 0.6, half_step: float = 0.75,
               rate: float = 100.0, swing_foot: str = "human", arms=None, nominal=(0.0, 0.0),
               tol: float = 1e-8, max_iterations: int = 30,
               progress: ProgressCallback | None = None, synergy: Any = "pendulum",
               double_support_fraction: float = 0.0, transfer: str = "smooth",
               synergy_options: dict | None = None) -> SynthesisResult:
    """Synthesise one half-step by the semi-inverse method (seed 000, 27.2.1-27.2.2).

    ``biped``: the 14- or 20-link model (default ``load_biped("vukobratovic14")``); ``law``:
    "I" … "V" (Fig. 27.16, breakpoints scaled to the single-support duration), a dict
    ``{"times", "dx", "dy"}`` (single support, in s and m) or a :class:`ZmpLaw`;
    ``step_length`` S [m]; ``half_step`` T/2 [s] (seed: T = 1.5 s, so 0.75 s; single plus double
    support); ``rate`` output samples per second; ``swing_foot`` "human" | "flat" (human-angle
    synergy only); ``arms`` (4,) fixed angles of the four arm joints (default 0, hanging,
    mirror-symmetric); ``nominal`` (x, y) of the nominal ZMP [m]; ``synergy`` "pendulum" |
    "human-angles" | a synergy object (:func:`make_synergy`); ``double_support_fraction``
    T_ds/(T/2), the double-support phase at the end of the half-step during which the ZMP moves
    from the rear to the front foot by ``transfer`` ("linear" | "smooth" | "cosine",
    :mod:`~screwzmp.synthesis.gait_zmp`); ``synergy_options`` passed to
    :func:`~screwzmp.synthesis.pelvis_synergy.pelvis_synergy` (e.g. ``hip_speed_variation``,
    ``sway``). The pendulum synergy is made for the law's nominal ZMP: unless ``synergy_options``
    says otherwise (``nominal_x`` or ``hip_offset``), its hip offset is the one whose motion with
    the trunk upright has, on average, the ZMP at ``nominal[0]`` (the hip over the nominal point,
    as a person's is over the part of the foot that carries the weight); ``nominal_x=0`` keeps
    the synergy made for the ZMP under the ankle (then a nominal ZMP at mid-sole costs a trunk
    bent forward by some 22°, S = 0.6 m).

    Steps: the synergy; the shooting grid (:func:`shooting_grid`); the prescribed part on it
    (one RNEA per node); Newton on the repeatability conditions (:func:`solve_periodic`,
    :func:`newton_step`); the multibody check (:func:`multibody_check`).

    Raises InvalidInputError (bad parameters, a ZMP off the sole), InfeasibleError (swing foot
    hits the ground, a leg too short), SolverError (no periodic solution), Cancelled (through
    ``progress``).
    """
    if biped is None:
        from screwzmp.models import load_biped

        biped = load_biped("vukobratovic14")
    if not np.isfinite(rate) or not 10.0 <= rate <= 1000.0:
        raise InvalidInputError("rate must be between 10 and 1000 samples per second", rate=rate)
    arms = np.zeros(4) if arms is None else np.asarray(arms, dtype=float)
    if arms.shape != (4,) or not np.all(np.isfinite(arms)):
        raise InvalidInputError("arms are the four fixed angles of the arm joints (rad)",
                                arms=np.asarray(arms).tolist())
    if abs(arms[0] - arms[2]) > 1e-12 or abs(arms[1] - arms[3]) > 1e-12:
        raise InvalidInputError("the fixed arm posture must be mirror-symmetric (right shoulder = "
                                "left shoulder, right elbow = left elbow) for the gait to repeat "
                                "after the legs swap", arms=arms.tolist())
    # (a half-step outside its own range is refused by the synergy with that reason)
    if np.isfinite(half_step) and 0.3 <= half_step <= 3.0 and half_step * rate > MAX_SAMPLES:
        raise InvalidInputError(f"at most {MAX_SAMPLES} samples per half-step: lower the rate",
                                rate=rate, half_step=half_step)
    try:
        nom = np.asarray(nominal, dtype=float)
    except (TypeError, ValueError):
        nom = np.full(1, np.nan)
    if nom.shape != (2,) or not np.all(np.isfinite(nom)):
        raise InvalidInputError("the nominal ZMP point is (x, y) on the ground [m]",
                                nominal=str(nominal))
    options = dict(synergy_options or {})
    if synergy == "pendulum" and "nominal_x" not in options and "hip_offset" not in options:
        options["nominal_x"] = float(nom[0])
    report(progress, 0.0, "prescribing the leg synergy")
    syn = make_synergy(biped, synergy, step_length, half_step, double_support_fraction,
                       swing_foot, **options)
    T2 = syn.half_step
    T_ss = getattr(syn, "single_support", T2)
    single = zmp_law(law, T_ss, nominal)
    if abs(single.duration - T_ss) > 1e-12:
        raise InvalidInputError("the ZMP law is for another single-support duration",
                                law_duration=single.duration, single_support=T_ss)
    single.check_inside(biped.sole)
    w = float(biped.joints[biped.index("swing_hip" if biped.n == 14 else "swing_hip_frontal")]
              ["position_reference"][1])
    lw = GaitZmp(single, T2 - T_ss, syn.step_length, w, transfer)
    trunk = TrunkModel(biped, arms)

    samples = _sample_times(T2, rate)
    breaks = list(lw.breakpoints) + ([T_ss] if T2 - T_ss > 1e-12 else [])
    grid = shooting_grid(T2, samples, sorted(breaks))
    report(progress, 0.05, "dynamics of the prescribed legs")
    pre = _prescribed_on_grid(trunk, syn, grid)
    zmp = _zmp_on_grid(lw, grid)
    X, it, path = solve_periodic(trunk, grid, pre, zmp, tol, max_iterations, progress)

    report(progress, 0.85, "driving torques and the multibody ZMP check")
    xs = _states_at_samples(grid, path, samples)
    out = multibody_check(biped, trunk, syn, lw, samples, xs, arms)
    rep = np.concatenate([REPEAT_SIGNS[:2] * xs[-1, :2] - xs[0, :2],
                          REPEAT_SIGNS[2:] * xs[-1, 2:] - xs[0, 2:]])
    report(progress, 1.0, "done")
    return SynthesisResult(
        t=samples, powered=np.asarray(biped.powered).copy(), repeatability=rep, law=lw,
        synergy=syn, iterations=it, trunk=(trunk.i_trunk + 1, trunk.i_trunk + 2),
        model=biped.name, **out)
