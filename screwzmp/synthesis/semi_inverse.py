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
and into pieces of at most 0.15 s; each piece is integrated by classical RK4 on a grid that
contains every output sample (step ≤ 2.5 ms), all pieces and their finite-difference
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
from screwzmp.progress import ProgressCallback, report
from screwzmp.synthesis.synergy import Synergy, prescribed_synergy
from screwzmp.synthesis.zmp_laws import ZmpLaw, zmp_law

__all__ = ["SynthesisResult", "TrunkModel", "synthesize", "REPEAT_SIGNS", "ZMP_TOLERANCE"]

#: Repeatability signs of (q9, q10, q̇9, q̇10) after a half-step (eq. 27.19, mirror y → −y).
REPEAT_SIGNS = np.array([1.0, -1.0, 1.0, -1.0])
#: The synthesised motion's multibody ZMP must follow the law within this distance [m].
ZMP_TOLERANCE = 1e-3
#: Largest number of output samples of one half-step (keeps a request's cost bounded).
MAX_SAMPLES = 1500
_MAX_PIECE = 0.15
_MAX_STEP = 0.0025
_MAX_TRUNK = np.deg2rad(80.0)


def _rot(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotation matrices about a fixed unit ``axis`` (3,) by ``angle`` (...,) → (..., 3, 3)."""
    k = axis
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    s = np.sin(angle)[..., None, None]
    c = np.cos(angle)[..., None, None]
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def _mv(R, x):
    return np.einsum("...ij,...j->...i", R, x)


def _cross(a, b):
    """a × b over the last axis (3,), broadcasting; np.cross's axis handling costs more than
    the arithmetic for these small batches."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


@dataclass
class TrunkModel:
    """The upper body U (links 9-14, arms fixed) on the pelvis, and the prescribed lower body.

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
        self.j5 = int(b._jid[b.index("stance_hip")])
        self.j9 = int(b._jid[b.index("trunk_sagittal")])
        self.j10 = int(b._jid[b.index("trunk_frontal")])
        self.j1 = int(b._jid[0])
        if m.parents[self.j9] != self.j5 or m.parents[self.j10] != self.j9:
            raise InvalidInputError("the trunk must hang on the pelvis by q9 then q10", model=b.name)
        M9, M10 = m.jointPlacements[self.j9], m.jointPlacements[self.j10]
        self.R_p9, self.t_p9 = M9.rotation.copy(), M9.translation.copy()
        self.R_910, self.t_910 = M10.rotation.copy(), M10.translation.copy()
        self.a9 = np.asarray(b.table.link(b.index("trunk_sagittal") + 1).axis, float)
        self.a10 = np.asarray(b.table.link(b.index("trunk_frontal") + 1).axis, float)
        # composite inertia of the subtree of q9 (U) in joint-10's frame, arms at their posture
        q = np.zeros(b.n)
        q[10:] = self.arms
        d = m.createData()
        pin.forwardKinematics(m, d, b.to_pin(q))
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
        Q, V, A = b.to_pin(q), b.to_pin(v), b.to_pin(a)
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
        return out

    def condition(self, pre: dict, x: np.ndarray, zmp: np.ndarray):
        """ZMP condition at trunk states ``x`` (..., 4) = (q9, q10, q̇9, q̇10) with the prescribed
        part ``pre`` (arrays broadcastable to ``x``'s leading shape) and ZMP ``zmp`` (..., 3).

        Returns ``A`` (..., 2, 2), ``b`` (..., 2): horizontal ground moment about the ZMP =
        A [q̈9, q̈10] + b (N m), and the U state pieces (for diagnostics)."""
        g = self.biped.gravity
        q9, q10, w9, w10 = x[..., 0], x[..., 1], x[..., 2], x[..., 3]
        RP, pP, wP, aP, accP = pre["R"], pre["p"], pre["w"], pre["al"], pre["acc"]
        R9base = RP @ self.R_p9
        e9 = _mv(R9base, self.a9)
        R9 = R9base @ _rot(self.a9, q9)
        o9 = pP + _mv(RP, self.t_p9)
        R10base = R9 @ self.R_910
        e10 = _mv(R10base, self.a10)
        R10 = R10base @ _rot(self.a10, q10)
        o10 = o9 + _mv(R9, self.t_910)
        om9 = wP + w9[..., None] * e9
        om10 = om9 + w10[..., None] * e10
        al9_0 = aP + _cross(wP, w9[..., None] * e9)
        al10_0 = al9_0 + _cross(om9, w10[..., None] * e10)
        r9 = o9 - pP
        acc9 = accP + _cross(aP, r9) + _cross(wP, _cross(wP, r9))
        d910 = o10 - o9
        acc10_0 = acc9 + _cross(al9_0, d910) + _cross(om9, _cross(om9, d910))
        c = o10 + _mv(R10, self.com_local)
        rc = c - o10
        accc_0 = acc10_0 + _cross(al10_0, rc) + _cross(om10, _cross(om10, rc))
        Iw = R10 @ self.inertia_local @ np.swapaxes(R10, -1, -2)
        mU = self.mass
        fU = mU * (accc_0 - g)
        arm = c - zmp
        m_p0 = (_cross(arm, fU) + _mv(Iw, al10_0) + _cross(om10, _mv(Iw, om10))
                + pre["mL"] - _cross(zmp, pre["fL"]))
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
    """A synthesised half-step (seed joint order, SI units, radians).

    ``t`` (N,) [s]; ``q``, ``v``, ``a`` (N, n); ``zmp_reference`` (N, 3) the prescribed ZMP;
    ``zmp`` (N, 3) the ZMP recomputed from the full multibody dynamics; ``zmp_error`` (N,) their
    distance [m]; ``torques`` (N, n) P = H q̈ + h (27.27; P1, P2 at the unpowered foot edge are
    the moments the sole's pressure supplies); ``powered`` (n,) bool; ``ground_force``,
    ``ground_moment`` (N, 3) (moment about O); ``vertical_reaction`` (N,) [N];
    ``friction_demand`` (N,) |horizontal force| / vertical force (the least friction
    coefficient the motion needs); ``repeatability`` (4,) residuals of eq. 27.19 (q9, q10, q̇9,
    q̇10); ``law`` (:class:`ZmpLaw`), ``synergy`` (:class:`Synergy`); ``iterations`` (Newton);
    ``method`` "semi-inverse".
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
    law: ZmpLaw
    synergy: Synergy
    iterations: int
    method: str = "semi-inverse"

    def to_dict(self) -> dict:
        """Plain data for the REST answer (lists, seed order, radians)."""
        return {
            "method": self.method,
            "t": self.t, "q": self.q, "v": self.v, "a": self.a,
            "joint_names": [f"q{k + 1}" for k in range(self.q.shape[1])],
            "zmp_reference": self.zmp_reference, "zmp": self.zmp, "zmp_error": self.zmp_error,
            "zmp_error_max": float(np.max(self.zmp_error)),
            "torques": self.torques, "powered": self.powered,
            "ground_force": self.ground_force, "ground_moment": self.ground_moment,
            "vertical_reaction": self.vertical_reaction, "friction_demand": self.friction_demand,
            "repeatability": self.repeatability,
            "repeatability_max": float(np.max(np.abs(self.repeatability))),
            "law": self.law.as_dict(),
            "synergy": {"step_length": self.synergy.step_length,
                        "half_step_duration": self.synergy.half_step,
                        "swing_foot": self.synergy.swing_foot,
                        "thigh_scale": self.synergy.thigh_scale,
                        "corrections": self.synergy.corrections,
                        "clearance": self.synergy.clearance},
            "iterations": self.iterations,
        }


def _grid(T2: float, samples: np.ndarray, breaks: np.ndarray):
    """Shooting pieces and their RK4 grids: every sample, every law jump is a grid node."""
    cuts = [0.0]
    for b in list(breaks) + [T2]:
        lo = cuts[-1]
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
    return cuts, pieces


def synthesize(biped=None, law: Any = "I", step_length: float = 0.6, half_step: float = 0.75,
               rate: float = 100.0, swing_foot: str = "human", arms=None, nominal=(0.0, 0.0),
               tol: float = 1e-10, max_iterations: int = 30,
               progress: ProgressCallback | None = None) -> SynthesisResult:
    """Synthesise one single-support half-step by the semi-inverse method (seed 000, 27.2.1).

    ``biped``: the 14-link model (default ``load_biped("vukobratovic14")``); ``law``: "I" … "V"
    (Fig. 27.16), a dict ``{"times", "dx", "dy"}`` or a :class:`ZmpLaw`; ``step_length`` S [m];
    ``half_step`` T/2 [s] (seed: T = 1.5 s, so 0.75 s); ``rate`` output samples per second;
    ``swing_foot`` "human" | "flat"; ``arms`` (4,) fixed angles of q11-q14 (default 0, hanging,
    mirror-symmetric: q11 = q13, q12 = q14 required); ``nominal`` (x, y) of the nominal ZMP [m].

    Raises InvalidInputError (bad parameters, a ZMP off the sole), InfeasibleError (swing foot
    hits the ground), SolverError (no periodic solution), Cancelled (through ``progress``).
    """
    if biped is None:
        from screwzmp.models import load_biped

        biped = load_biped("vukobratovic14")
    if not np.isfinite(rate) or not 10.0 <= rate <= 1000.0:
        raise InvalidInputError("rate must be between 10 and 1000 samples per second", rate=rate)
    arms = np.zeros(4) if arms is None else np.asarray(arms, dtype=float)
    if arms.shape != (4,) or not np.all(np.isfinite(arms)):
        raise InvalidInputError("arms are the four fixed angles q11-q14 (rad)", arms=np.asarray(arms).tolist())
    if abs(arms[0] - arms[2]) > 1e-12 or abs(arms[1] - arms[3]) > 1e-12:
        raise InvalidInputError("the fixed arm posture must be mirror-symmetric (q11 = q13, q12 = q14) "
                                "for the gait to repeat after the legs swap", arms=arms.tolist())
    # (a half-step outside its own range is refused by prescribed_synergy with that reason)
    if np.isfinite(half_step) and 0.3 <= half_step <= 3.0 and half_step * rate > MAX_SAMPLES:
        raise InvalidInputError(f"at most {MAX_SAMPLES} samples per half-step: lower the rate",
                                rate=rate, half_step=half_step)
    report(progress, 0.0, "prescribing the leg synergy")
    syn = prescribed_synergy(biped, step_length, half_step, swing_foot)
    T2 = syn.half_step
    lw = zmp_law(law, T2, nominal)
    if abs(lw.duration - T2) > 1e-12:
        raise InvalidInputError("the ZMP law is for another half-step duration",
                                law_duration=lw.duration, half_step=T2)
    lw.check_inside(biped.sole)
    trunk = TrunkModel(biped, arms)

    nS = int(np.floor(T2 * rate + 1e-9))
    samples = np.arange(nS + 1) / rate
    if samples[-1] < T2 - 1e-12:
        samples = np.append(samples, T2)
    cuts, pieces = _grid(T2, samples, lw.breakpoints)
    K = len(pieces)
    J = max(len(p) for p in pieces) - 1
    # padded grids (zero-length steps at the end are identity steps of RK4)
    tg = np.empty((K, J + 1))
    for k, p in enumerate(pieces):
        tg[k, : len(p)] = p
        tg[k, len(p):] = p[-1]
    h = np.diff(tg, axis=1)  # (K, J)
    tm = tg[:, :-1] + 0.5 * h

    report(progress, 0.05, "dynamics of the prescribed legs")
    # prescribed quantities at every node and midpoint (ZMP right-continuous: a stage at the
    # start of a piece uses the piece's own law value; midpoints lie inside a piece)
    all_t = np.concatenate([tg.ravel(), tm.ravel()])
    uniq, inv = np.unique(np.round(all_t, 12), return_inverse=True)
    qp, vp, ap = syn.full(uniq, biped.n)
    qp[:, 10:] = arms
    pre_u = trunk.prescribed(qp, vp, ap)
    node_idx = inv[: tg.size].reshape(tg.shape)
    mid_idx = inv[tg.size:].reshape(tm.shape)
    zmp_u = lw(uniq)
    # the law value of piece k applies on [cut_k, cut_{k+1}]: evaluate it inside the piece
    piece_mid = 0.5 * (cuts[:-1] + cuts[1:])
    zmp_piece = lw(piece_mid)  # (K, 3)

    def pre_at(idx):
        return {k: v[idx] for k, v in pre_u.items()}

    pre_nodes = pre_at(node_idx)  # each (K, J+1, ...)
    pre_mids = pre_at(mid_idx)

    def rhs(x, pre, zmp):
        acc = trunk.accelerations(pre, x, zmp)
        return np.concatenate([x[..., 2:], acc], axis=-1)

    def take(pre, j):
        return {k: v[:, j][:, None] for k, v in pre.items()}  # (K, 1, ...) broadcast over batch

    def integrate(X0, keep=False):
        """RK4 over every piece at once. X0 (K, B, 4) → end states (K, B, 4) (and the path)."""
        x = X0
        zp = zmp_piece[:, None, :]
        path = [x] if keep else None
        for j in range(J):
            hj = h[:, j][:, None, None]
            p0, pm, p1 = take(pre_nodes, j), take(pre_mids, j), take(pre_nodes, j + 1)
            k1 = rhs(x, p0, zp)
            k2 = rhs(x + 0.5 * hj * k1, pm, zp)
            k3 = rhs(x + 0.5 * hj * k2, pm, zp)
            k4 = rhs(x + hj * k3, p1, zp)
            x = x + hj / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            if not np.all(np.isfinite(x)) or np.any(np.abs(x[..., :2]) > _MAX_TRUNK):
                raise SolverError("no periodic solution found: holding the ZMP on this law would "
                                  "make the trunk lean by more than 80°", time=float(tg[0, j]))
            if keep:
                path.append(x)
        return (x, np.stack(path, axis=1)) if keep else x

    eps = 1e-6
    X = np.zeros((K, 4))
    D = np.diag(REPEAT_SIGNS)
    it = 0
    prev = np.inf
    for it in range(1, max_iterations + 1):
        batch = np.repeat(X[:, None, :], 5, axis=1)
        for i in range(4):
            batch[:, i + 1, i] += eps
        try:
            end = integrate(batch)
        except SolverError:
            raise
        phi = end[:, 0, :]  # (K, 4)
        Jk = (end[:, 1:, :] - phi[:, None, :]).transpose(0, 2, 1) / eps  # (K, 4, 4) dΦ/dx
        r = np.empty((K, 4))
        r[:-1] = phi[:-1] - X[1:]
        r[-1] = D @ phi[-1] - X[0]
        norm = float(np.max(np.abs(r)))
        report(progress, 0.1 + 0.7 * min(1.0, it / 6.0), f"Newton iteration {it}: residual {norm:.1e}")
        if norm < tol:
            break
        if it > 8 and norm > 0.5 * prev:
            raise SolverError("no periodic solution: Newton's method on the repeatability "
                              "conditions (27.19) does not converge", residual=norm, iterations=it)
        prev = norm
        Jac = np.zeros((4 * K, 4 * K))
        for k in range(K - 1):
            Jac[4 * k:4 * k + 4, 4 * k:4 * k + 4] = Jk[k]
            Jac[4 * k:4 * k + 4, 4 * (k + 1):4 * (k + 1) + 4] = -np.eye(4)
        Jac[-4:, -4:] = D @ Jk[-1]
        Jac[-4:, :4] -= np.eye(4)
        try:
            dX = np.linalg.solve(Jac, -r.ravel())
        except np.linalg.LinAlgError:
            raise SolverError("no periodic solution: the repeatability conditions (27.19) are "
                              "singular for this law", residual=norm) from None
        X = X + dX.reshape(K, 4)
    else:
        raise SolverError("no periodic solution: Newton's method did not reach the repeatability "
                          "conditions (27.19)", residual=norm, iterations=max_iterations)

    report(progress, 0.85, "driving torques and the multibody ZMP check")
    _, path = integrate(X[:, None, :], keep=True)  # (K, J+1, 1, 4)
    path = path[:, :, 0, :]
    # states at the samples
    xs = np.empty((len(samples), 4))
    taken = np.zeros(len(samples), bool)
    for k, p in enumerate(pieces):
        for j, tj in enumerate(p):
            m = np.abs(samples - tj) < 1e-9
            if np.any(m):
                idx = np.flatnonzero(m)
                # a sample on a cut belongs to the later piece (right-continuous law)
                xs[idx] = path[k, j]
                taken[idx] = True
    if not taken.all():  # pragma: no cover - every sample is a grid node
        raise SolverError("internal: a sample is not on the integration grid")
    Q, V, A = syn.full(samples, biped.n)
    Q[:, 10:] = arms
    zref = lw(samples)
    pre_s = trunk.prescribed(Q, V, A)
    acc = trunk.accelerations(pre_s, xs, zref)
    Q[:, 8:10], V[:, 8:10], A[:, 8:10] = xs[:, :2], xs[:, 2:], acc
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
    rep = np.concatenate([REPEAT_SIGNS[:2] * xs[-1, :2] - xs[0, :2], REPEAT_SIGNS[2:] * xs[-1, 2:] - xs[0, 2:]])
    report(progress, 1.0, "done")
    return SynthesisResult(
        t=samples, q=Q, v=V, a=A, zmp_reference=zref, zmp=zb.zmp, zmp_error=err, torques=P,
        powered=np.asarray(biped.powered).copy(), ground_force=F, ground_moment=M,
        vertical_reaction=fz, friction_demand=np.linalg.norm(F[:, :2], axis=1) / fz,
        repeatability=rep, law=lw, synergy=syn, iterations=it)
