"""Generator of the URDF files ``urdf/vukobratovic14.urdf`` and ``urdf/vukobratovic20.urdf``.

The committed URDFs are this module's output (``tests/test_models_urdf.py`` regenerates them and
compares byte for byte). Regenerate after editing a table file with::

    .venv/bin/python -m screwzmp.models.urdf

What the generator writes, from a :class:`~screwzmp.models.tables.BipedTable`
------------------------------------------------------------------------------
* ``ground``: the root link (pinocchio makes it the fixed base, "universe").
* ``link<i>`` for every seed link ``i``. Its frame sits at its own joint ``i`` and, in the
  reference posture, is the world turned by π about x (``tables.R0``): the frame the table's
  ``r~`` and ``e~`` are written in, moved from ``C_i`` to joint ``i``.
* ``q<i>``: revolute joint from the parent link of joint ``i`` to ``link<i>``; ``<origin xyz>`` is
  ``r~_{p,i} − r~_{p,p}`` in the parent's frame (joint 1: the world origin, ``rpy = (π, 0, 0)``),
  ``<axis>`` is ``e~_i``. Limits ±π, effort 1000 N m, velocity 20 rad/s: placeholders, the seed
  gives none (``revolute``, not ``continuous``, so that pinocchio keeps one coordinate per joint).
* ``<inertial>``: ``origin = −r~_{i,i}`` (the mass centre in the link frame), mass and
  ``diag(J_x, J_y, J_z)`` as printed. The seed's massless links keep mass 0 and inertia 0.
  Note: the feet's printed moments (0.00006, 0.00055, 0.00045) break the triangle inequality
  (J_y > J_x + J_z); no physical body has them, but the dynamics is well defined and they are
  kept as printed.
* ``stance_sole`` / ``swing_sole``: massless frames fixed to the two feet at the centre of each
  sole (from ``data/models/sole.toml``), x forward, z up out of the ground in the reference
  posture, where both soles lie on the ground ``z = 0``.
* Visuals (not from the seed): capsules (cylinder + 2 spheres) along the segments, boxes for
  the feet, pelvis and chest, a sphere for the head, sized in the data files.
"""

from __future__ import annotations

import sys
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from screwzmp.models.tables import R0, BipedTable, read_table

__all__ = ["BIPED_NAMES", "URDF_DIR", "main", "sole_placements", "urdf_text", "write_urdf"]

#: The committed URDFs: the repository's ``urdf/`` folder, installed inside the package as
#: ``screwzmp/data/urdf`` (see setup.py).
_PACKAGED_URDF = Path(__file__).resolve().parents[1] / "data" / "urdf"
URDF_DIR = _PACKAGED_URDF if _PACKAGED_URDF.is_dir() else Path(__file__).resolve().parents[2] / "urdf"
BIPED_NAMES = ("vukobratovic14", "vukobratovic20")

_MATERIALS = {
    "shoe": "0.20 0.20 0.22 1",
    "trousers": "0.23 0.33 0.55 1",
    "shirt": "0.80 0.42 0.20 1",
    "skin": "0.93 0.76 0.62 1",
}


def _material(role: str, shape: str) -> str:
    if "ankle" in role or "edge" in role:
        return "shoe"
    if role.startswith(("stance_", "swing_")):
        return "trousers"
    if "shoulder" in role or role == "trunk_frontal" and shape == "box":
        return "shirt"
    if "elbow" in role or shape in ("sphere", "cylinder"):
        return "skin"
    return "shirt"


def _f(x: float) -> str:
    """A float as URDF text: repr precision, no '-0'."""
    x = float(x)
    if x == 0.0:
        return "0"
    return repr(x)


def _v(a) -> str:
    return " ".join(_f(x) for x in a)


def _rpy_z_to(d: np.ndarray) -> np.ndarray:
    """rpy of a rotation taking +z to the direction of ``d`` (cylinders are along their z)."""
    import pinocchio as pin

    d = d / np.linalg.norm(d)
    z = np.array([0.0, 0.0, 1.0])
    if abs(d @ z) > 1.0 - 1e-12:  # along ±z: a cylinder is symmetric, no turn needed
        return np.zeros(3)
    axis = np.cross(z, d)
    ang = np.arctan2(np.linalg.norm(axis), d @ z)
    R = pin.AngleAxis(ang, axis / np.linalg.norm(axis)).matrix()
    return pin.rpy.matrixToRpy(R)


def sole_placements(table: BipedTable) -> dict[str, tuple[int, np.ndarray]]:
    """Where the two sole frames sit: ``{"stance_sole": (link, xyz), "swing_sole": (link, xyz)}``.

    ``xyz`` (3,) is the sole centre in the foot link's frame; in the reference posture each sole
    lies on the ground ``z = 0`` under its own ankle, centred ``length/2 − heel`` ahead of it.
    """
    joints, _ = table.reference_geometry()
    centre = table.sole.center
    out = {}
    for name, foot in (("stance_sole", table.stance_foot), ("swing_sole", table.swing_foot)):
        p = joints[foot - 1]
        world = np.array([p[0] + centre[0], p[1], 0.0])
        out[name] = (foot, R0.T @ (world - p))
    return out


def _visual_xml(table: BipedTable, i: int, item: dict, lines: list[str]) -> None:
    lk = table.link(i)
    shape = item["shape"]
    mat = _material(lk.role, shape)

    def emit(xyz, rpy, geom):
        lines.append("    <visual>")
        lines.append(f'      <origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>')
        lines.append(f"      <geometry>{geom}</geometry>")
        lines.append(f'      <material name="{mat}"/>')
        lines.append("    </visual>")

    com = -lk.r_own  # mass centre in the link frame (frame origin = own joint)
    if shape == "capsule":
        end = lk.r[item["to"]] - lk.r_own if item["to"] != "end" else 2.0 * com
        rad = float(item["radius"])
        length = float(np.linalg.norm(end))
        emit(0.5 * end, _rpy_z_to(end), f'<cylinder radius="{_f(rad)}" length="{_f(length)}"/>')
        emit(np.zeros(3), np.zeros(3), f'<sphere radius="{_f(rad)}"/>')
        emit(end, np.zeros(3), f'<sphere radius="{_f(rad)}"/>')
    elif shape == "box":
        emit(com + np.asarray(item["at"], float), np.zeros(3), f'<box size="{_v(item["size"])}"/>')
    elif shape == "sphere":
        emit(com + np.asarray(item["at"], float), np.zeros(3), f'<sphere radius="{_f(item["radius"])}"/>')
    elif shape == "cylinder":
        emit(com + np.asarray(item["at"], float), np.zeros(3),
             f'<cylinder radius="{_f(item["radius"])}" length="{_f(item["length"])}"/>')
    elif shape == "foot":
        sole = table.sole
        _, xyz = sole_placements(table)["stance_sole" if i == table.stance_foot else "swing_sole"]
        # the box stands on the sole: its centre is thickness/2 above the sole (−z in the link frame)
        centre = xyz + np.array([0.0, 0.0, -0.5 * sole.thickness])
        emit(centre, np.zeros(3), f'<box size="{_v([sole.length, sole.width, sole.thickness])}"/>')
    else:
        raise ValueError(f"{table.name}: unknown visual shape {shape!r} on link {i}")


def urdf_text(table: BipedTable) -> str:
    """The URDF (XML text) of a seed table; deterministic, so that it can be compared."""
    lines = [
        '<?xml version="1.0"?>',
        f"<!-- GENERATED by screwzmp.models.urdf from screwzmp/data/models/{table.name}.toml: do not edit. -->",
        f"<!-- {escape(table.title)} -->",
        f"<!-- Source: {escape(table.source)}. -->",
        "<!-- Link frames: at the link's own joint, world turned by pi about x in the upright posture"
        " (z down), as the seed's tables are written. Joint qi = seed joint i. -->",
        f'<robot name="{table.name}">',
    ]
    for name, rgba in _MATERIALS.items():
        lines.append(f'  <material name="{name}"><color rgba="{rgba}"/></material>')
    lines.append('  <link name="ground"/>')
    for lk in table.links:
        i = lk.id
        lines.append(f'  <link name="link{i}">')
        lines.append(f"    <!-- seed link {i}: {escape(lk.link_text)}"
                     + (" (massless, as in the seed)" if lk.fictitious else "") + " -->")
        lines.append("    <inertial>")
        lines.append(f'      <origin xyz="{_v(-lk.r_own)}" rpy="0 0 0"/>')
        lines.append(f'      <mass value="{_f(lk.mass)}"/>')
        Jx, Jy, Jz = lk.J
        lines.append(f'      <inertia ixx="{_f(Jx)}" ixy="0" ixz="0" iyy="{_f(Jy)}" iyz="0" izz="{_f(Jz)}"/>')
        lines.append("    </inertial>")
        for item in lk.visual:
            _visual_xml(table, i, item, lines)
        lines.append("  </link>")
        p = int(table.parent[i - 1])
        if p == 0:
            parent, xyz, rpy = "ground", np.zeros(3), np.array([np.pi, 0.0, 0.0])
        else:
            pl = table.link(p)
            parent, xyz, rpy = f"link{p}", pl.r[i] - pl.r_own, np.zeros(3)
        lines.append(f'  <joint name="q{i}" type="revolute">')
        lines.append(f"    <!-- seed joint {i}: {escape(lk.joint_text)}"
                     + ("" if lk.powered else " [unpowered]") + " -->")
        lines.append(f'    <parent link="{parent}"/>')
        lines.append(f'    <child link="link{i}"/>')
        lines.append(f'    <origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>')
        lines.append(f'    <axis xyz="{_v(lk.axis)}"/>')
        lines.append(f'    <limit lower="{_f(-np.pi)}" upper="{_f(np.pi)}" effort="1000" velocity="20"/>')
        lines.append("  </joint>")
    for name, (foot, xyz) in sole_placements(table).items():
        lines.append(f'  <link name="{name}"/>')
        lines.append(f'  <joint name="{name}_fixed" type="fixed">')
        lines.append(f'    <parent link="link{foot}"/>')
        lines.append(f'    <child link="{name}"/>')
        lines.append(f'    <origin xyz="{_v(xyz)}" rpy="{_v([np.pi, 0.0, 0.0])}"/>')
        lines.append("  </joint>")
    lines.append("</robot>")
    return "\n".join(lines) + "\n"


def write_urdf(name: str, directory: Path | None = None) -> Path:
    """Write ``<directory>/<name>.urdf`` (default: the repository's ``urdf/``); return the path."""
    directory = URDF_DIR if directory is None else Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{name}.urdf"
    path.write_text(urdf_text(read_table(name)))
    return path


def main(argv: list[str] | None = None) -> int:
    """Regenerate every biped URDF (``python -m screwzmp.models.urdf [directory]``)."""
    argv = sys.argv[1:] if argv is None else argv
    directory = Path(argv[0]) if argv else None
    for name in BIPED_NAMES:
        print(write_urdf(name, directory))
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
