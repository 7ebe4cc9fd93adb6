"""The seed's biped tables as data: read, check and put in the reference posture.

Seed 000 gives its two bipeds as tables of link parameters — Table 27.1 (14 links, the synthesis
example of section 27.2.4) and Table 27.2 (20 links, the control and stability examples of
sections 27.3.3 and 27.4.3). They live as TOML files in ``screwzmp/data/models/`` (one per model,
each line with its provenance); this module reads them into :class:`BipedTable`.

How a row is read (DESIGN.md, "Reading the seed tables"; checked by ``tests/test_models_tables.py``)
----------------------------------------------------------------------------------------------
* Link ``i`` has its *own* joint ``i``. ``r~_{i,i}`` (``r[i]``) goes from link ``i``'s mass centre
  ``C_i`` to joint ``i``; ``r~_{i,j}`` (``r[j]``) from ``C_i`` to joint ``j``; both in link ``i``'s
  frame. ``e~_i`` (``axis``) is joint ``i``'s unit axis in that frame. ``J = (J_x, J_y, J_z)`` are
  the principal moments of inertia about ``C_i`` along the link frame's axes.
* Link frames in the upright reference posture (every ``q_i = 0``): the world frame turned by π
  about x, ``R0 = diag(1, -1, -1)`` — x forward kept, y to the right, z DOWN towards the support.
  z must point down: only then do ankles, knees and hips sit where a human's are (0.1002 m,
  0.5202 m, 0.9602 m above the ground for Table 27.1; a z-up reading puts the figure head down
  through the floor). Of the two half-turns with z down we take the one about x, which keeps x
  forward (π about y would keep y and turn x backwards). The choice fixes the sign of every
  joint angle, see :mod:`screwzmp.models.biped`.
* Joint ``j``'s parent link is the link ``i != j`` whose row lists ``r~_{i,j}``; joint 1's parent
  is the ground. Joint 1 lies at the world origin O, the contact point under the stance foot.
* World position of joint ``j`` on link ``i`` in the reference posture:
  ``p_j = p_i + R0 (r~_{i,j} − r~_{i,i})``; the mass centre: ``c_i = p_i − R0 r~_{i,i}``.

The world frame: origin O on the ground under the stance ankle, x forward (walking direction),
z up, y to the left; the stance leg is the right leg.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from screwzmp.errors import ModelError

__all__ = [
    "DATA_DIR",
    "R0",
    "BipedTable",
    "LinkSpec",
    "Sole",
    "read_table",
]

DATA_DIR = Path(__file__).resolve().parent.parent / "data" / "models"

#: Rotation of every link frame relative to the world in the reference posture (π about x).
R0 = np.diag([1.0, -1.0, -1.0])
R0.setflags(write=False)


@dataclass(frozen=True)
class Sole:
    """The sole of a foot (both feet, both models), read from ``data/models/sole.toml``.

    ``length`` heel-to-toe [m], ``width`` [m], ``heel`` the distance from the point under the
    ankle (the contact origin O for the stance foot) back to the heel edge [m], ``thickness`` the
    drawn foot height [m] (visual only). In sole coordinates (origin under the ankle, x forward,
    y left, z up out of the ground) the sole is ``x ∈ [−heel, length − heel]``,
    ``y ∈ [−width/2, width/2]``.
    """

    length: float
    width: float
    heel: float
    thickness: float

    @property
    def toe(self) -> float:
        """Distance from the point under the ankle forward to the toe edge [m]."""
        return self.length - self.heel

    @property
    def center(self) -> np.ndarray:
        """Centre of the sole in sole coordinates, (3,) [m]."""
        return np.array([0.5 * self.length - self.heel, 0.0, 0.0])

    def corners(self) -> np.ndarray:
        """The four sole corners, counter-clockwise seen from above, in sole coordinates, (4, 3)."""
        x0, x1 = -self.heel, self.toe
        y = 0.5 * self.width
        return np.array([[x0, -y, 0.0], [x1, -y, 0.0], [x1, y, 0.0], [x0, y, 0.0]])

    def as_dict(self) -> dict:
        """The sole as JSON: length, width, heel, toe, thickness (m) and a note on the axes."""
        return {
            "length": self.length,
            "width": self.width,
            "heel": self.heel,
            "toe": self.toe,
            "thickness": self.thickness,
            "note": "x from -heel to +toe about the point under the ankle; y from -width/2 to +width/2",
        }


@dataclass(frozen=True)
class LinkSpec:
    """One row of Table 27.1/27.2 (plus the roles and visual sizes added in the data file).

    ``id`` is the seed's link number ``i`` (= its own joint's number), ``mass`` [kg], ``J`` (3,)
    principal moments [kg m²], ``r`` maps joint number → ``r~_{i,j}`` (3,) [m], ``axis`` (3,) unit
    ``e~_i`` in the link frame, ``axis_as_printed`` the table's printed axis where the data file
    corrects it (else ``None``), ``role`` a short key (``"stance_knee"``), ``joint_text`` and
    ``link_text`` words, ``powered`` False for the foot-edge rotations, ``visual`` the drawing
    recipe (tuple of dicts, see :mod:`screwzmp.models.urdf`).
    """

    id: int
    mass: float
    J: np.ndarray
    r: dict[int, np.ndarray]
    axis: np.ndarray
    role: str
    joint_text: str
    link_text: str
    powered: bool
    visual: tuple = ()
    axis_as_printed: np.ndarray | None = None

    @property
    def r_own(self) -> np.ndarray:
        """``r~_{i,i}``: from the mass centre to the link's own joint, link frame, (3,) [m]."""
        return self.r[self.id]

    @property
    def children(self) -> tuple[int, ...]:
        """Numbers of the joints carried by this link (its ``r~_{i,j}``, ``j != i``)."""
        return tuple(sorted(j for j in self.r if j != self.id))

    @property
    def fictitious(self) -> bool:
        """True for the seed's massless links (zero mass and inertia)."""
        return self.mass == 0.0 and not np.any(self.J)


@dataclass(frozen=True)
class BipedTable:
    """A whole seed table: links in seed order, MS, sole; with reference-posture geometry.

    Attributes: ``name``, ``title``, ``source`` (provenance), ``links`` (tuple of
    :class:`LinkSpec`, ``links[k].id == k + 1``), ``ms`` (rows of the matrix MS, padding dropped),
    ``sole`` (:class:`Sole`), ``parent`` (n,) int: parent link of joint ``j`` at ``parent[j-1]``
    (0 = ground).
    """

    name: str
    title: str
    source: str
    links: tuple[LinkSpec, ...]
    ms: tuple[tuple[int, ...], ...]
    sole: Sole
    parent: np.ndarray = field(repr=False)

    @property
    def n(self) -> int:
        """Number of joints (= links)."""
        return len(self.links)

    @property
    def total_mass(self) -> float:
        """Σ m_i [kg] (70.53 kg for both tables)."""
        return float(sum(lk.mass for lk in self.links))

    def link(self, i: int) -> LinkSpec:
        """Link ``i`` (seed numbering, 1-based)."""
        return self.links[i - 1]

    def path_to_root(self, j: int) -> list[int]:
        """Joints from the support to joint ``j`` inclusive, e.g. ``[1, 2, 3, 4, 5, 9]``."""
        path = [j]
        while self.parent[path[-1] - 1] != 0:
            path.append(int(self.parent[path[-1] - 1]))
        return path[::-1]

    def series_from_tree(self) -> tuple[tuple[int, ...], ...]:
        """The series of "+" joints (MS rows) implied by the parent relation: one root-to-leaf
        joint path per leaf link, leaves in increasing order. Must equal :attr:`ms`."""
        leaves = [lk.id for lk in self.links if not lk.children]
        return tuple(tuple(self.path_to_root(j)) for j in sorted(leaves))

    @property
    def swing_foot(self) -> int:
        """The link number of the swing foot: the leaf at the end of MS's first series."""
        return self.ms[0][-1]

    @property
    def stance_foot(self) -> int:
        """The link number of the stance foot (link 2 in both tables)."""
        return 2

    def reference_geometry(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions and mass centres in the upright reference posture, world frame.

        Returns ``(joints (n, 3), coms (n, 3))``, row ``k`` for seed number ``k + 1``, computed with
        numpy from the table alone: ``p_j = p_i + R0 (r~_{i,j} − r~_{i,i})``, ``c_i = p_i − R0 r~_{i,i}``.
        """
        n = self.n
        joints = np.full((n, 3), np.nan)
        coms = np.full((n, 3), np.nan)
        joints[0] = 0.0
        for j in range(1, n + 1):  # parents come before children in seed numbering
            lk = self.link(j)
            if np.isnan(joints[j - 1, 0]):
                raise ModelError(f"joint {j} is reached before its parent link", joint=j)
            coms[j - 1] = joints[j - 1] - R0 @ lk.r_own
            for c in lk.children:
                joints[c - 1] = joints[j - 1] + R0 @ (lk.r[c] - lk.r_own)
        return joints, coms


def _vec(x, what: str, n: int = 3) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.shape != (n,) or not np.all(np.isfinite(a)):
        raise ModelError(f"{what} must be {n} finite numbers", value=x)
    a.setflags(write=False)
    return a


def _read_sole(path: Path) -> Sole:
    d = tomllib.loads(path.read_text())
    return Sole(float(d["length"]), float(d["width"]), float(d["heel"]), float(d["thickness"]))


@lru_cache(maxsize=None)
def read_table(name: str) -> BipedTable:
    """Read ``screwzmp/data/models/<name>.toml`` into a checked :class:`BipedTable`.

    Checks: links numbered 1..n in order, unit axes, non-negative masses and moments, every joint
    but 1 carried by exactly one other link, parents numbered below their children, MS equal to
    the series of "+" joints of the parent relation. Raises :class:`ModelError` otherwise or for
    an unknown name.
    """
    path = DATA_DIR / f"{name}.toml"
    if not path.is_file() or "/" in name or name.startswith("."):
        known = sorted(p.stem for p in DATA_DIR.glob("*.toml") if p.stem != "sole")
        raise ModelError(f"there is no biped model called {name!r}; known models: {', '.join(known)}",
                         name=name, known=known)
    d = tomllib.loads(path.read_text())
    links = []
    for k, row in enumerate(d["link"], start=1):
        if int(row["id"]) != k:
            raise ModelError(f"{name}: link rows must be numbered 1, 2, ... in order", row=row["id"])
        r = {int(j): _vec(v, f"{name}: r~_{{{k},{j}}}") for j, v in row["r"].items()}
        if k not in r:
            raise ModelError(f"{name}: link {k} has no r~_{{{k},{k}}} to its own joint", link=k)
        axis = _vec(row["axis"], f"{name}: e~_{k}")
        if abs(np.linalg.norm(axis) - 1.0) > 1e-12:
            raise ModelError(f"{name}: e~_{k} is not a unit vector", axis=axis.tolist())
        J = _vec(row["J"], f"{name}: J of link {k}")
        if row["mass"] < 0 or np.any(J < 0):
            raise ModelError(f"{name}: link {k} has a negative mass or moment", link=k)
        printed = row.get("axis_as_printed")
        links.append(LinkSpec(
            id=k, mass=float(row["mass"]), J=J, r=r, axis=axis, role=str(row["role"]),
            joint_text=str(row["joint"]), link_text=str(row["link"]), powered=bool(row["powered"]),
            visual=tuple(row.get("visual", ())),
            axis_as_printed=None if printed is None else _vec(printed, f"{name}: printed e~_{k}"),
        ))
    n = len(links)
    parent = np.zeros(n, dtype=int)
    seen = {1}
    for lk in links:
        for c in lk.children:
            if c in seen or not 1 < c <= n:
                raise ModelError(f"{name}: joint {c} is carried by two links or does not exist", joint=c)
            if c <= lk.id:
                raise ModelError(f"{name}: joint {c} is numbered before its parent link {lk.id}", joint=c)
            seen.add(c)
            parent[c - 1] = lk.id
    if len(seen) != n:
        raise ModelError(f"{name}: joints {sorted(set(range(1, n + 1)) - seen)} hang on no link")
    parent.setflags(write=False)
    ms = tuple(tuple(int(j) for j in row if j != 0) for row in d["ms"])
    table = BipedTable(
        name=str(d["name"]), title=str(d["title"]), source=str(d["source"]), links=tuple(links),
        ms=ms, sole=_read_sole(DATA_DIR / d["sole"]), parent=parent,
    )
    if table.series_from_tree() != ms:
        raise ModelError(f"{name}: the matrix MS does not match the links' r~ vectors",
                         ms=ms, tree=table.series_from_tree())
    return table
