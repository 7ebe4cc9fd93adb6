"""Where the humanoids of example-robot-data live, and what this library needs to know about each.

`example-robot-data <https://github.com/Gepetto/example-robot-data>`_ (a PyPI dependency) ships
URDFs, SRDFs and meshes of many robots. Its files are found through the installed
distribution's own file list (``importlib.metadata``), so no path is hard-coded and no loader
module is needed. A :class:`HumanoidSpec` names, for one robot: the URDF (loaded with a
free-flyer base), its SRDF reference posture, and its two **sole frames** — either frames of the
URDF (Talos: ``left_sole_link``) or a frame this library adds at a fixed offset from a foot link
(Unitree G1, whose feet touch the ground through four collision spheres 35 mm below the ankle
roll link). The sole's contact geometry — hence the support polygon — is read from the foot
link's *collision* geometry (see :mod:`screwzmp.humanoids.humanoid`).
"""

from __future__ import annotations

import functools
import importlib.metadata
import pathlib
from dataclasses import dataclass, field

from screwzmp.errors import ModelError

__all__ = ["HUMANOIDS", "HumanoidSpec", "humanoid_names", "robots_dir"]


@dataclass(frozen=True)
class HumanoidSpec:
    """What this library needs of one humanoid URDF.

    ``urdf``, ``srdf``: paths relative to example-robot-data's ``robots/`` folder; ``posture``:
    the SRDF reference configuration (``None``: pinocchio's neutral posture); ``soles``:
    ``{"left": (frame, parent_frame, offset_xyz), "right": ...}`` — ``parent_frame`` None means
    ``frame`` is already in the URDF, else the sole frame is added at ``offset_xyz`` (m) in
    ``parent_frame``; ``foot_links``: the links whose collision geometry touches the ground;
    ``pitch_joints``: per leg, its (hip pitch, knee, ankle pitch) joints, all turning about the
    robot's y axis, knee flexion positive (used by :mod:`screwzmp.humanoids.postures`).
    ``urdf`` and ``srdf`` may also be absolute paths (any humanoid URDF: see
    :func:`screwzmp.humanoids.load_urdf_humanoid`); ``foot_links`` may then leave a side out (the
    nearest link above the sole frame that has collision geometry).
    """

    name: str
    title: str
    urdf: str
    srdf: str | None
    posture: str | None
    soles: dict
    foot_links: dict
    source: str
    pitch_joints: dict = field(default_factory=dict)
    notes: dict = field(default_factory=dict)
    #: where ``package://<name>/...`` mesh paths are looked up for a URDF of one's own (see
    #: :func:`screwzmp.humanoids.load_urdf_humanoid`); example-robot-data's own are always found
    package_dirs: tuple = ()


HUMANOIDS: dict[str, HumanoidSpec] = {
    "talos": HumanoidSpec(
        name="talos",
        title="PAL Robotics Talos (example-robot-data, talos_reduced.urdf)",
        urdf="talos_data/robots/talos_reduced.urdf",
        srdf="talos_data/srdf/talos.srdf",
        posture="half_sitting",
        soles={"left": ("left_sole_link", None, None), "right": ("right_sole_link", None, None)},
        foot_links={"left": "leg_left_6_link", "right": "leg_right_6_link"},
        source="example-robot-data: talos_data (PAL Robotics, Apache-2.0)",
        pitch_joints={s: (f"leg_{s}_3_joint", f"leg_{s}_4_joint", f"leg_{s}_5_joint")
                      for s in ("left", "right")},
    ),
    "g1": HumanoidSpec(
        name="g1",
        title="Unitree G1, 29 DOF (example-robot-data, g1_29dof_rev_1_0.urdf)",
        urdf="g1_description/urdf/g1_29dof_rev_1_0.urdf",
        srdf=None,
        posture=None,
        soles={"left": ("left_sole", "left_ankle_roll_link", (0.0, 0.0, -0.035)),
               "right": ("right_sole", "right_ankle_roll_link", (0.0, 0.0, -0.035))},
        foot_links={"left": "left_ankle_roll_link", "right": "right_ankle_roll_link"},
        source="example-robot-data: g1_description (Unitree, BSD-3-Clause)",
        pitch_joints={s: (f"{s}_hip_pitch_joint", f"{s}_knee_joint", f"{s}_ankle_pitch_joint")
                      for s in ("left", "right")},
    ),
}


def humanoid_names() -> tuple[str, ...]:
    """The names :func:`load_humanoid` accepts."""
    return tuple(HUMANOIDS)


@functools.lru_cache(maxsize=1)
def robots_dir() -> pathlib.Path:
    """example-robot-data's ``robots/`` folder (the parent of ``talos_data/`` ...)."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        raise ModelError("the humanoid models need the package example-robot-data "
                         "(pip install example-robot-data)") from None
    for f in dist.files or ():
        if str(f).replace("\\", "/").endswith("talos_data/robots/talos_reduced.urdf"):
            root = pathlib.Path(str(dist.locate_file(f))).resolve().parents[2]
            if (root / "talos_data").is_dir():
                return root
    raise ModelError("example-robot-data is installed but its robots/ folder was not found")
