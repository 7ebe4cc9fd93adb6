"""Glyphs of screws and wrenches, drawn as in seed 001, Figs. 1-3.

* **Wrench** (Fig. 1b): the screw axis (Δ) as a thin line; the force ``F`` as an arrow *on* the
  axis whose length is ``|F|`` at the reference scale; the moment along the axis
  ``M = λ F`` as two discs on the axis, a large one and a small one, whose distance is ``|M|`` at
  the reference scale; the direction *from the large to the small disc* is the direction of
  ``M`` (so for λ > 0 it is the direction of the force, for λ < 0 the opposite one).
* **Pure force** (Fig. 3a, λ = 0): the axis and the arrow; no discs.
* **Pure moment** (Fig. 3b, λ = ∞): the two discs on an axis along the moment; no arrow. A
  moment is a free vector, so the axis of its drawing may be put anywhere (``near``).
* **Screw** (Fig. 1a): the axis with two small ticks, a large and a small one, whose distance
  is the pitch ``|λ|`` in metres (at 1 m per m), from the large to the small tick in the
  direction ``sign(λ) ω``. For the screw of a wrench (``ω = f/|f|``) this is again the direction
  of the moment along the axis, as for the discs of Fig. 1b.

The arrow and the discs "can (independently) be freely translated along the axis without losing
meaning" (seed 001, Fig. 2b). Here both are put at one *anchor*: the foot on the axis of the
perpendicular from the point ``near`` (default: the world origin, so the anchor is the point
``r = f × m / |f|²`` of seed 001 eq. 2). The arrow starts at the anchor; the pair of discs
follows beyond its tip (``discs="after"``, a gap of two glyph widths), or is centred on the
arrow's middle or on the anchor; a pure moment's discs are centred on the anchor.

All lengths are in metres in world coordinates. Every glyph is a fixed set of children under
its path (``axis``, ``shaft``, ``head``, ``disc_large``, ``disc_small``, ``tick_large``,
``tick_small``); the parts a case does not need are hidden, not deleted, so that drawing the glyph
again (a slider moved) sends only placements.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from screwzmp.errors import InvalidInputError
from screwzmp.geometry.screw import Screw
from screwzmp.geometry.wrench import Wrench
from screwzmp.scenes.primitives import (
    arrow_parts,
    child,
    cylinder,
    disc_parts,
    material,
    mesh,
    place,
    segment_matrix,
    show,
    vec3,
)
from screwzmp.scenes.style import COLORS, Scale

__all__ = [
    "WrenchLayout",
    "arrow_glyph",
    "as_world_wrench",
    "pure_force_glyph",
    "pure_moment_glyph",
    "screw_glyph",
    "wrench_glyph",
    "wrench_layout",
]



def as_world_wrench(wrench) -> Wrench:
    """A :class:`~screwzmp.geometry.Wrench` in world coordinates from a Wrench (any frame) or a
    pair ``(force, moment)`` (moment about the world origin)."""
    if isinstance(wrench, Wrench):
        return wrench.in_world()
    if isinstance(wrench, (tuple, list)) and len(wrench) == 2:
        return Wrench(wrench[0], wrench[1])
    raise InvalidInputError("a wrench must be a screwzmp Wrench or a pair (force, moment)",
                            wrench=repr(wrench))


@dataclass(frozen=True)
class WrenchLayout:
    """Where the parts of a wrench glyph go (world coordinates, metres).

    ``kind``: ``"zero"``, ``"pure force"``, ``"pure moment"`` or ``"general"``.
    ``direction``: unit vector of the drawn axis (ω = f/|f|; for a pure moment m/|m|).
    ``anchor``: the point of the axis where the arrow starts.
    ``tip``: the arrow's tip, ``anchor + scale.newton * f`` (equal to the anchor if f = 0).
    ``disc_large``, ``disc_small``: the centres of the two discs (placed as ``discs`` says);
    their distance is
    ``scale.newton_metre * |m_axis|`` and ``disc_small - disc_large`` points along ``m_axis``.
    ``m_axis``: the moment along the axis, ``λ f`` (the whole ``m`` for a pure moment).
    ``axis_ends``: the two ends of the drawn piece of the axis.
    ``pitch``: λ in metres (``math.inf`` for a pure moment, ``nan`` for zero).
    """

    kind: str
    direction: np.ndarray
    anchor: np.ndarray
    tip: np.ndarray
    disc_large: np.ndarray
    disc_small: np.ndarray
    m_axis: np.ndarray
    axis_ends: tuple[np.ndarray, np.ndarray]
    pitch: float
    force: np.ndarray = field(repr=False, default=None)


def wrench_layout(wrench, scale: Scale = Scale(), near=(0.0, 0.0, 0.0), discs: str = "after"
                  ) -> WrenchLayout:
    """The geometry of the glyph of ``wrench`` (see the module docstring). ``discs``: where the
    pair of discs sits on the axis: ``"after"`` the arrow's tip (default), around its
    ``"middle"``, or around the ``"anchor"``."""
    w = as_world_wrench(wrench)
    near = vec3(near, "near point")
    f, m = np.asarray(w.force, float), np.asarray(w.moment, float)
    kind = w.kind
    if kind == "zero":
        z = near.copy()
        return WrenchLayout("zero", np.array([0.0, 0.0, 1.0]), z, z, z, z, np.zeros(3), (z, z),
                            math.nan, f)
    s = w.screw()
    omega = np.asarray(s.omega, float)
    if kind == "pure moment":
        r = near
        m_axis = m.copy()
        pitch = math.inf
    else:
        r = np.asarray(s.r, float)
        pitch = float(w.pitch)
        m_axis = pitch * f
    anchor = r + float((near - r) @ omega) * omega
    tip = anchor + scale.newton * f
    d = scale.newton_metre * float(np.linalg.norm(m_axis))
    e = m_axis / np.linalg.norm(m_axis) if d > 0 else omega
    if discs not in ("after", "middle", "anchor"):
        raise InvalidInputError("discs is 'after', 'middle' or 'anchor'", discs=discs)
    if kind == "pure moment" or discs == "anchor":
        mid = anchor
    elif discs == "middle":
        mid = (anchor + tip) / 2
    else:  # beyond the arrow's tip, with a gap of two glyph widths
        mid = tip + (0.5 * d + 2.0 * scale.width) * np.sign(float((tip - anchor) @ omega)) * omega
    disc_large = mid - 0.5 * d * e
    disc_small = mid + 0.5 * d * e
    # the axis covers the arrow and the discs, with a margin
    tm = float((mid - anchor) @ omega)
    ts = np.array([0.0, float((tip - anchor) @ omega), tm - 0.5 * d, tm + 0.5 * d])
    lo, hi = ts.min(), ts.max()
    margin = max(0.25 * (hi - lo), 4.0 * scale.width)
    ends = (anchor + (lo - margin) * omega, anchor + (hi + margin) * omega)
    return WrenchLayout(kind, omega, anchor, tip, disc_large, disc_small, m_axis, ends, pitch, f)


# -- parts ----------------------------------------------------------------------------------

def _axis_part(path, a, b, width, color, visible=True):
    p = child(path, "axis")
    return [
        mesh(p, cylinder(1.0, 0.12 * width), material(color, 0.8)),
        place(p, segment_matrix(a, b)),
        show(p, visible),
    ]


# the shared parts are public in screwzmp.scenes.primitives (old private names kept for callers)
_cyl, _arrow_parts, _disc_parts = cylinder, arrow_parts, disc_parts


# -- glyphs ---------------------------------------------------------------------------------

def wrench_glyph(path: str, wrench, scale: Scale = Scale(), near=(0.0, 0.0, 0.0),
                 color: int | None = None, show_axis: bool = True, discs: str = "after") -> list:
    """Commands drawing ``wrench`` at ``path`` as in seed 001 Fig. 1b (pure force and pure
    moment as in Fig. 3).

    ``wrench``: a :class:`~screwzmp.geometry.Wrench` (any frame; drawn in the world) or a pair
    ``(force (3,), moment about the world origin (3,))``. ``scale``: the reference lengths
    (:class:`~screwzmp.scenes.Scale`); ``near``: the anchor is the axis point nearest to it;
    ``color``: ``0xRRGGBB`` (default: ``COLORS['wrench']``, ``COLORS['moment']`` for a pure
    moment); ``discs``: see :func:`wrench_layout`. The zero wrench hides everything.
    """
    lay = wrench_layout(wrench, scale, near, discs)
    width = scale.width
    if color is None:
        color = COLORS["moment"] if lay.kind == "pure moment" else COLORS["wrench"]
    has_force = lay.kind in ("general", "pure force")
    has_moment = lay.kind in ("general", "pure moment") and np.linalg.norm(lay.m_axis) > 0
    cmds = _axis_part(path, *lay.axis_ends, width, COLORS["axis"], show_axis and lay.kind != "zero")
    cmds += arrow_parts(path, lay.anchor, lay.tip, width, color, has_force)
    cmds += disc_parts(path, ("disc_large", "disc_small"), (lay.disc_large, lay.disc_small),
                        (4.0 * width, 2.2 * width), lay.direction, 0.3 * width, color, has_moment)
    cmds += [show(child(path, "tick_large"), False), show(child(path, "tick_small"), False)]
    return cmds


def pure_force_glyph(path: str, force, point, scale: Scale = Scale(), color: int | None = None) -> list:
    """A pure force ``force`` (N) whose line of action passes through ``point`` (m): seed 001
    Fig. 3a (λ = 0): the axis and the arrow, starting at ``point``."""
    f = vec3(force, "force")
    p = vec3(point, "point")
    return wrench_glyph(path, Wrench(f, np.cross(p, f)), scale, near=p,
                        color=COLORS["force"] if color is None else color)


def pure_moment_glyph(path: str, moment, point=(0.0, 0.0, 0.0), scale: Scale = Scale(),
                      color: int | None = None) -> list:
    """A pure moment ``moment`` (Nm) drawn on an axis through ``point``: seed 001 Fig. 3b
    (λ = ∞): two discs at distance ``|m|`` on the axis, large to small along ``m``."""
    return wrench_glyph(path, Wrench(np.zeros(3), vec3(moment, "moment")), scale,
                        near=vec3(point, "point"), color=color)


def screw_glyph(path: str, screw: Screw, scale: Scale = Scale(), near=(0.0, 0.0, 0.0),
                length: float | None = None, color: int | None = None) -> list:
    """The screw ``S = (ω, r, λ)`` as in seed 001 Fig. 1a: its axis with two ticks at distance
    ``|λ|`` (metres, drawn 1:1), large to small along ``sign(λ) ω``; no ticks for λ = 0 or ∞.

    ``near``: the large tick sits at the axis point nearest to it. ``length``: drawn length of
    the axis (default: covers the ticks with a margin, at least ``20 * scale.width``).
    """
    if not isinstance(screw, Screw):
        raise InvalidInputError("screw_glyph needs a screwzmp Screw", screw=repr(screw))
    s = screw.in_world()
    near = vec3(near, "near point")
    omega, r = np.asarray(s.omega, float), np.asarray(s.r, float)
    anchor = r + float((near - r) @ omega) * omega
    lam = s.pitch
    finite = math.isfinite(lam) and lam != 0.0
    small = anchor + (lam * omega if finite else 0.0)
    span = abs(lam) if finite else 0.0
    if length is None:
        length = max(span * 2.0, 20.0 * scale.width)
    mid = (anchor + small) / 2
    ends = (mid - 0.5 * length * omega, mid + 0.5 * length * omega)
    width = scale.width
    c = COLORS["axis"] if color is None else color
    cmds = _axis_part(path, *ends, width, c, True)
    cmds += disc_parts(path, ("tick_large", "tick_small"), (anchor, small),
                        (1.6 * width, 0.9 * width), omega, 0.25 * width, c, finite, opacity=1.0)
    for name in ("shaft", "head", "disc_large", "disc_small"):
        cmds.append(show(child(path, name), False))
    return cmds


def arrow_glyph(path: str, tail, vector, width: float = 0.02, color: int = COLORS["lever"]) -> list:
    """A plain arrow from ``tail`` to ``tail + vector`` (both metres, world): e.g. the lever
    ``l`` of the ZMP construction, or a velocity. A zero vector hides it."""
    t = vec3(tail, "tail")
    v = vec3(vector, "vector")
    return arrow_parts(path, t, t + v, width, color, bool(np.any(v)))
