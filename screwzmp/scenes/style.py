"""Drawing conventions: the reference scale (seed 001, Fig. 2), colours, glyph sizes.

A drawing of a wrench only has a meaning once "reference lengths" are given (seed 001, Fig. 2):
how many metres of arrow stand for one newton, and how many metres between the two discs stand
for one newton-metre. :class:`Scale` holds those two numbers (lengths in the world are drawn at
1 m per m). The same scale must be used for every glyph of one figure, and the page shows it
(:func:`screwzmp.scenes.reference_scale`), otherwise the glyphs cannot be read.

Colours are 24-bit RGB integers (``0xRRGGBB``) as meshcat wants them; :func:`css` turns one into
a CSS colour for the legend of a page.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from screwzmp.errors import InvalidInputError

__all__ = ["COLORS", "Scale", "css", "nice_number"]


@dataclass(frozen=True)
class Scale:
    """Reference lengths of a figure (seed 001, Fig. 2).

    * ``newton``: metres of arrow drawn per newton of force (the length of a force arrow is
      ``newton * |f|``).
    * ``newton_metre``: metres between the two discs per newton-metre of moment along the axis
      (their distance is ``newton_metre * |m_axis|``).
    * ``width``: thickness of the glyphs in metres (arrow shaft radius is ``width / 2``; discs,
      ticks and markers are sized from it). It carries no meaning, only legibility.

    Lengths (points, the lever ``l`` of the ZMP construction) are drawn at 1 m per m.
    """

    newton: float = 0.01
    newton_metre: float = 0.1
    width: float = 0.02

    def __post_init__(self):
        for name in ("newton", "newton_metre", "width"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InvalidInputError(
                    f"the scale's {name} must be a positive finite number of metres per unit",
                    **{name: v},
                )

    @classmethod
    def fit(cls, force: float, moment: float = 0.0, length: float = 0.5, width: float | None = None
            ) -> "Scale":
        """A scale on which a force of magnitude ``force`` [N] is drawn ``length`` [m] long, and a
        moment of magnitude ``moment`` [Nm] (if non-zero) spans ``length`` too. Both are
        rounded down to 1, 2 or 5 times a power of ten so the scale reads easily."""
        nice = nice_number
        if not (math.isfinite(force) and math.isfinite(moment) and math.isfinite(length)) or length <= 0:
            raise InvalidInputError("Scale.fit needs finite magnitudes and a positive length",
                                    force=force, moment=moment, length=length)
        n = nice(length / abs(force)) if force else cls.newton
        nm = nice(length / abs(moment)) if moment else cls.newton_metre
        return cls(newton=n, newton_metre=nm, width=width if width is not None else 0.04 * length)


#: Colours of the glyph kinds, shared by the 3D glyphs and the legends of the pages.
COLORS: dict[str, int] = {
    "wrench": 0xD62728,        # a wrench: arrow + discs (red)
    "force": 0xD62728,         # a pure force (same family as a wrench)
    "moment": 0x9467BD,        # a pure moment (discs only, purple)
    "axis": 0x333333,          # a screw axis (Delta)
    "ground": 0x8C9DA8,        # the ground plane
    "ground_grid": 0x5A6B78,
    "support": 0x2CA02C,       # the support polygon (green)
    "zmp": 0x1F77B4,           # the ZMP (blue)
    "cop": 0xFF7F0E,           # the CoP (orange)
    "izmp": 0xE377C2,          # an imaginary ZMP, outside the support polygon (pink)
    "point": 0x111111,         # the point P of the construction
    "normal": 0x17BECF,        # W'_n, the wrench normal to the ground (cyan)
    "perp": 0xC79A00,          # W'_perp, the wrench perpendicular to W^grf (mustard)
    "lever": 0x0B3D91,         # the vector l from P to the ZMP (dark blue)
    "scale": 0x222222,         # the reference scale bars
    "link": 0xB0B8C0,          # biped links without their own colour
    "left": 0x4E79A7,          # left leg
    "right": 0xE15759,         # right leg
    "com": 0x000000,           # centre of mass
}


def css(color: int) -> str:
    """``0xRRGGBB`` as a CSS colour ``"#rrggbb"``."""
    return f"#{int(color) & 0xFFFFFF:06x}"


def nice_number(x: float) -> float:
    """The largest of 1, 2, 5 times a power of ten that is ``<= x`` (``x > 0``)."""
    if not (math.isfinite(x) and x > 0):
        raise InvalidInputError("nice_number needs a positive finite number", x=x)
    e = math.floor(math.log10(x))
    base = x / 10**e
    if base >= 9.999999999:  # rounding of log10 at exact powers of ten
        return 10.0 ** (e + 1)
    step = 5.0 if base >= 5 - 1e-9 else 2.0 if base >= 2 - 1e-9 else 1.0
    return step * 10**e
