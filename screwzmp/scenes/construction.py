"""The graphical construction of the ZMP, step by step (seed 001, section V and Fig. 6).

From the geometry engineer's :func:`screwzmp.zmp.construct_zmp` result
(:class:`~screwzmp.zmp.ZmpConstruction`), under ``path``:

* ``ground`` — the ground plane (any orientation) around P and the ZMP;
* ``W`` — the ground reaction wrench W^grf on its screw (arrow + discs, seed 001 Fig. 1b);
* step 1, ``P`` — the point where the axis (Δ) meets the ground, labelled "P";
* step 2, ``W_n`` and ``W_perp`` — Theorem 2 at P with the common pitch λ: W'_n normal to the
  ground and W'_⊥ perpendicular to W^grf, both through P, labelled "W′ₙ" and "W′⊥";
* step 3, ``l`` — the arrow from P, perpendicular to the plane of W^grf and W'_n, of length
  ``|λ| |f'_⊥| / |f|``, labelled "l";
* step 4, ``zmp`` — the ZMP = P + l (marker, "ZMP"), with the equivalent wrench there (Remark 5):
  the force f translated to the ZMP (``f_at_zmp``, in the ZMP's colour) and the residual moment
  m̄_n = m'_n normal to the ground (``m_n_at_zmp``, discs on the normal through the ZMP).

``step`` (0-4) says how far the construction is shown; later steps are hidden (not deleted), so
stepping through it sends only visibility changes. Every wrench uses the same reference scale.
"""

from __future__ import annotations

import numpy as np

from screwzmp.errors import InvalidInputError
from screwzmp.geometry.wrench import Wrench
from screwzmp.scenes.ground import ground_plane, point_marker, zmp_marker
from screwzmp.scenes.labels import label
from screwzmp.scenes.primitives import child, show
from screwzmp.scenes.style import COLORS, Scale
from screwzmp.scenes.wrench import arrow_glyph, wrench_glyph

__all__ = ["CONSTRUCTION_PARTS", "zmp_construction"]

#: sub-path -> the step (1-4) from which it is shown (0: always)
CONSTRUCTION_PARTS = {
    "ground": 0, "W": 0, "labels/W": 0,
    "P": 1, "labels/P": 1,
    "W_n": 2, "W_perp": 2, "labels/W_n": 2, "labels/W_perp": 2,
    "l": 3, "labels/l": 3,
    "zmp": 4, "f_at_zmp": 4, "m_n_at_zmp": 4, "labels/zmp": 4, "labels/f_at_zmp": 4,
}


def zmp_construction(path: str, result, scale: Scale = Scale(), step: int = 4,
                     ground_size: float | None = None, labels: bool = True, discs: str = "after"
                     ) -> list:
    """Commands drawing seed 001 Fig. 6 from a :class:`~screwzmp.zmp.ZmpConstruction`, up to
    ``step`` (0: the ground and W^grf only; 4: everything). ``ground_size``: width of the drawn
    ground (default: fits P, the ZMP and the force arrow's foot with a margin). ``discs``: where
    each wrench's discs sit (:func:`~screwzmp.scenes.wrench_layout`; default beyond the tip of
    its arrow, which keeps the neighbourhood of P readable)."""
    for attr in ("wrench", "ground", "P", "W_n", "W_perp", "l", "zmp", "m_bar_n"):
        if not hasattr(result, attr):
            raise InvalidInputError("zmp_construction needs the result of construct_zmp",
                                    missing=attr)
    if not isinstance(step, (int, np.integer)) or not 0 <= int(step) <= 4:
        raise InvalidInputError("the construction has steps 0 to 4", step=step)
    step = int(step)
    P, z, l = (np.asarray(x, float) for x in (result.P, result.zmp, result.l))
    n = np.asarray(result.ground.normal, float)
    f = np.asarray(result.wrench.force, float)
    w = scale.width
    if ground_size is None:
        extent = max(np.linalg.norm(l), scale.newton * np.linalg.norm(f) * 0.5, 0.1)
        ground_size = 2.5 * extent
    center = (P + z) / 2
    # a very translucent ground: W'_perp points below it (f'_perp has the component -|f| sin θ
    # tan θ along n), and the construction must stay visible
    cmds = ground_plane(f"{path}/ground", result.ground, size=ground_size, center=center,
                        grid=_grid_step(ground_size), opacity=0.3)
    cmds += wrench_glyph(f"{path}/W", result.wrench, scale, near=P, discs=discs)
    cmds += point_marker(f"{path}/P", P, radius=0.8 * w, color=COLORS["point"])
    cmds += wrench_glyph(f"{path}/W_n", result.W_n, scale, near=P, color=COLORS["normal"],
                         discs=discs)
    cmds += wrench_glyph(f"{path}/W_perp", result.W_perp, scale, near=P, color=COLORS["perp"],
                         discs=discs)
    cmds += arrow_glyph(f"{path}/l", P, l, width=w, color=COLORS["lever"])
    cmds += zmp_marker(f"{path}/zmp", z, n, radius=0.9 * w)
    cmds += wrench_glyph(f"{path}/f_at_zmp", Wrench(f, np.cross(z, f)), scale, near=z,
                         color=COLORS["zmp"], show_axis=False, discs=discs)
    m_n = np.asarray(result.m_bar_n, float)
    lift = 0.5 * scale.newton_metre * float(np.linalg.norm(m_n)) + 2.0 * w  # discs above the ground
    cmds += wrench_glyph(f"{path}/m_n_at_zmp", Wrench(np.zeros(3), m_n), scale, near=z + lift * n,
                         color=COLORS["moment"], show_axis=False)
    if labels:
        off = 2.5 * w * _side(n)
        tip = P + scale.newton * f
        cmds += label(f"{path}/labels/W", "Wᵍʳᶠ", tip + off, COLORS["wrench"])
        cmds += label(f"{path}/labels/P", "P", P + off, COLORS["point"])
        cmds += label(f"{path}/labels/W_n", "W′ₙ", P + scale.newton * np.asarray(result.W_n.force) + off,
                      COLORS["normal"])
        cmds += label(f"{path}/labels/W_perp", "W′⊥",
                      P + scale.newton * np.asarray(result.W_perp.force) + off, COLORS["perp"])
        cmds += label(f"{path}/labels/l", "l", P + 0.5 * l + off, COLORS["lever"])
        cmds += label(f"{path}/labels/zmp", "ZMP", z - off, COLORS["zmp"])
        cmds += label(f"{path}/labels/f_at_zmp", "f̄ = f at the ZMP", z + 0.6 * scale.newton * f - off,
                      COLORS["zmp"])
    for part, first in CONSTRUCTION_PARTS.items():
        if part.startswith("labels/") and not labels:
            continue
        cmds.append(show(child(path, part), step >= first))
    return cmds


def _side(n: np.ndarray) -> np.ndarray:
    """A unit vector along the ground, for offsetting labels from their points."""
    t = np.cross(n, [0.0, 0.0, 1.0]) if abs(n[2]) < 0.9 else np.cross(n, [1.0, 0.0, 0.0])
    return t / np.linalg.norm(t)


def _grid_step(size: float) -> float:
    from screwzmp.scenes.style import nice_number

    return nice_number(size / 8)
