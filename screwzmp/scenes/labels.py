"""Text labels in the 3D view, and legend entries for the page.

meshcat 0.3.2 draws no text. A label is therefore a convention between these commands and
``/static/js/scene.js``: ``set_property "label"`` (the text) and ``"label_color"`` (a CSS
colour) on a node; the page shows the text as an HTML label that follows the node's origin on
screen, hides it with the node and removes it with it. In any other meshcat viewer the property
is simply ignored.

Legends belong to the page (HTML next to the view); :func:`legend` gives the entries of the
standard glyph kinds as ``{"color": "#rrggbb", "label": text}`` so every lesson names and
colours them alike.
"""

from __future__ import annotations

from meshcat.commands import SetProperty

from screwzmp.errors import InvalidInputError
from screwzmp.scenes.primitives import frame_matrix, node, place, vec3
from screwzmp.scenes.style import COLORS, css

__all__ = ["LEGEND_TEXT", "label", "legend"]


def label(path: str, text: str, position, color: int | str | None = None) -> list:
    """A text label at world ``position`` (metres) under the node ``path`` (its own node: put it
    at e.g. ``"construction/labels/P"``). ``color``: ``0xRRGGBB`` or a CSS colour."""
    if not isinstance(text, str) or len(text) > 200:
        raise InvalidInputError("a label is a string of at most 200 characters", text=repr(text)[:80])
    p = node(path)
    cmds = [place(p, frame_matrix(vec3(position, "label position"))), SetProperty("label", text, p)]
    if color is not None:
        cmds.append(SetProperty("label_color", css(color) if isinstance(color, int) else str(color), p))
    return cmds


#: What each glyph kind shows, for legends (plain text; pages may render math themselves).
LEGEND_TEXT: dict[str, str] = {
    "wrench": "wrench: arrow = force, discs = moment along the axis (large → small)",
    "force": "pure force (pitch 0): arrow on its line of action",
    "moment": "pure moment (pitch ∞): discs only, large → small along the moment",
    "axis": "screw axis (Δ)",
    "ground": "ground plane",
    "support": "support polygon",
    "zmp": "ZMP",
    "cop": "CoP (centre of pressure)",
    "izmp": "imaginary ZMP (outside the support polygon)",
    "point": "P: the axis meets the ground",
    "normal": "W′ₙ: wrench normal to the ground through P",
    "perp": "W′⊥: wrench perpendicular to W through P",
    "lever": "l: from P to the ZMP",
    "scale": "reference scale: m, N, Nm",
    "com": "centre of mass",
}


def legend(*kinds: str) -> list[dict]:
    """Legend entries ``[{"color": "#rrggbb", "label": text}, ...]`` for glyph kinds (keys of
    :data:`LEGEND_TEXT`, e.g. ``legend("wrench", "axis", "zmp")``)."""
    out = []
    for k in kinds:
        if k not in LEGEND_TEXT:
            raise InvalidInputError(f"no legend entry for {k!r}", known=sorted(LEGEND_TEXT))
        out.append({"color": css(COLORS[k]), "label": LEGEND_TEXT[k]})
    return out
