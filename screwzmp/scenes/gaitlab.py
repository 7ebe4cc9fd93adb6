"""A gait-lab trial in 3D at one instant: markers, force plates, each plate's ground reaction
wrench as a screw (seed 001 Fig. 1b), the CoP trail of each foot and the whole-body ZMP.

Pure functions returning meshcat commands (nothing is sent). Inputs are the library's own
objects: a :class:`~screwzmp.gaitlab.C3dTrial` and its plates' reactions
(:func:`screwzmp.gaitlab.trial_reactions`), the whole-body ZMP
(:func:`screwzmp.gaitlab.whole_body_zmp`), and the analog sample index ``i`` of the instant.

Layout under ``path`` (fixed, so replaying changes only placements and visibility):

* ``plates/p<k>`` — plate k's working surface (a thin grey box, its top face at z = 0);
* ``markers/m<j>`` — marker j (a small sphere; hidden while the cameras lost it), and
  ``markers/skeleton`` — thin lines between the markers of one body segment (shoulder–elbow–
  wrist, pelvis, hip–knee–ankle, heel–toe ...: :data:`SKELETON`, by label), so that the cloud
  reads as a person; a segment with a marker missing is not drawn;
* ``wrench/p<k>`` — the ground reaction of plate k as a wrench glyph: the force arrow on the
  screw axis (anchored at the axis point nearest to the CoP), the two discs of the moment
  along the axis (the free moment makes the axis tilt, see the lesson); hidden when the plate
  is unloaded;
* ``cop/p<k>`` — the CoP marker and ``trail/p<k>`` the CoP path of that foot so far (the
  loaded samples of the current stance up to ``i``);
* ``zmp`` — the whole-body ZMP (blue), and ``zmp_trail`` its path so far.
"""

from __future__ import annotations

import meshcat.geometry as g
import numpy as np

from screwzmp.geometry import Wrench
from screwzmp.scenes.ground import cop_marker, point_marker, polyline, zmp_marker
from screwzmp.scenes.primitives import child, frame_matrix, material, mesh, place, show
from screwzmp.scenes.style import COLORS, Scale
from screwzmp.scenes.wrench import wrench_glyph

__all__ = [
    "FOOT_COLORS",
    "GAIT_SCALE",
    "MARKER_COLOR",
    "SKELETON",
    "marker_cloud",
    "marker_skeleton",
    "plates_floor",
    "trial_scene",
]

#: 1 mm of arrow per newton (800 N → 0.8 m), 50 mm between the discs per N·m.
GAIT_SCALE = Scale(newton=0.001, newton_metre=0.05, width=0.02)
MARKER_COLOR = 0x444444
FOOT_COLORS = (COLORS["right"], COLORS["left"])  # plate 1, plate 2 (whoever steps on them)


def plates_floor(path: str, trial) -> list:
    """The plates' working surfaces: thin boxes whose top faces lie in the surfaces."""
    cmds = []
    for p in trial.platforms:
        R = p.rotation
        size = np.abs(R.T @ (p.corners.max(axis=0) - p.corners.min(axis=0)))
        size[2] = 0.01
        node = child(path, f"plates/p{p.index}")
        cmds.append(mesh(node, g.Box(size.tolist()), material(0xBBBBBB, 0.9)))
        cmds.append(place(node, frame_matrix(p.centre - 0.005 * p.normal, R)))
    return cmds


#: Pairs of marker labels joined by a line (the common lower-body / upper-body lab marker sets:
#: Helen Hayes, Plug-in Gait). A label used twice in a file (a medial marker labelled as the
#: lateral one) counts by its first occurrence; pairs whose labels a trial lacks are skipped.
SKELETON = (
    ("RSHO", "RELB"), ("RELB", "RWRI"), ("LSHO", "LELB"), ("LELB", "LWRI"),
    ("RSHO", "C7"), ("LSHO", "C7"), ("RSHO", "IJ"), ("LSHO", "IJ"), ("IJ", "PX"),
    ("RSHO", "RASI"), ("LSHO", "LASI"),
    ("RASI", "LASI"), ("RASI", "VSAC"), ("LASI", "VSAC"), ("RASI", "SACR"), ("LASI", "SACR"),
    ("RASI", "RPSI"), ("LASI", "LPSI"), ("RPSI", "LPSI"),
    ("RASI", "RTHI"), ("RTHI", "RKNE"), ("RKNE", "RSHA"), ("RSHA", "RANK"), ("RKNE", "RTIB"),
    ("RTIB", "RANK"), ("RANK", "RHEE"), ("RHEE", "RTOE"), ("RTOE", "RANK"),
    ("LASI", "LTHI"), ("LTHI", "LKNE"), ("LKNE", "LSHA"), ("LSHA", "LANK"), ("LKNE", "LTIB"),
    ("LTIB", "LANK"), ("LANK", "LHEE"), ("LHEE", "LTOE"), ("LTOE", "LANK"),
)


def _skeleton_pairs(labels) -> list[tuple[int, int]]:
    first: dict[str, int] = {}
    for j, name in enumerate(labels):
        first.setdefault(str(name).strip().upper(), j)
    return [(first[a], first[b]) for a, b in SKELETON if a in first and b in first]


def marker_skeleton(path: str, trial, frame: int, color: int = MARKER_COLOR) -> list:
    """Lines between the markers of each body segment at video frame ``frame`` (:data:`SKELETON`);
    one line-segments object with a fixed number of segments (a segment with a missing marker
    collapses to a point), so a replay only resends its points. Empty without such labels."""
    pairs = _skeleton_pairs(trial.marker_labels)
    if not pairs:
        return []
    X = trial.markers[frame]
    pts = np.zeros((2 * len(pairs), 3))
    for k, (a, b) in enumerate(pairs):
        if np.all(np.isfinite(X[a])) and np.all(np.isfinite(X[b])):
            pts[2 * k], pts[2 * k + 1] = X[a], X[b]
        elif np.all(np.isfinite(X[a])):
            pts[2 * k] = pts[2 * k + 1] = X[a]
        elif np.all(np.isfinite(X[b])):
            pts[2 * k] = pts[2 * k + 1] = X[b]
    node = child(path, "markers/skeleton")
    return [mesh(node, g.PointsGeometry(pts.astype(np.float32).T), material(color, 0.8, kind="line"),
                 object_type=g.LineSegments), place(node, np.eye(4)), show(node, True)]


def marker_cloud(path: str, trial, frame: int, radius: float = 0.018, skeleton: bool = True) -> list:
    """Every marker at video frame ``frame`` (hidden where it is missing), with the lines of
    :func:`marker_skeleton` (``skeleton=True``)."""
    cmds = []
    X = trial.markers[frame]
    for j in range(X.shape[0]):
        ok = bool(np.all(np.isfinite(X[j])))
        cmds += point_marker(child(path, f"markers/m{j}"), X[j] if ok else np.zeros(3), radius,
                             MARKER_COLOR, visible=ok)
    if skeleton:
        cmds += marker_skeleton(path, trial, frame)
    return cmds


def _stance(loaded: np.ndarray, i: int) -> slice:
    """The samples of the stance that contains (or last ended before) sample ``i``."""
    idx = np.flatnonzero(loaded[: i + 1])
    if idx.size == 0:
        return slice(0, 0)
    end = idx[-1]
    gaps = np.flatnonzero(~loaded[: end + 1])
    start = gaps[-1] + 1 if gaps.size else 0
    return slice(start, end + 1)


def trial_scene(path: str, trial, reactions, body, i: int, scale: Scale = GAIT_SCALE,
                show_markers: bool = True, show_trails: bool = True) -> list:
    """The whole trial at analog sample ``i`` (module doc)."""
    n = len(trial)
    i = int(np.clip(i, 0, n - 1))
    cmds = plates_floor(path, trial)
    if show_markers and trial.markers.shape[0]:
        frame = int(np.clip(round(trial.time[i] * trial.marker_rate), 0, trial.markers.shape[0] - 1))
        cmds += marker_cloud(path, trial, frame)
    for k, r in enumerate(reactions):
        loaded = bool(r.loaded[i])
        color = FOOT_COLORS[k % 2]
        wpath = child(path, f"wrench/p{k}")
        if loaded:
            w = Wrench(r.force[i], r.moment[i])
            cmds += wrench_glyph(wpath, w, scale, near=r.cop[i], color=color)
            cmds += [show(wpath, True)]
        else:
            cmds += [show(wpath, False)]
        cmds += cop_marker(child(path, f"cop/p{k}"), r.cop[i] if loaded else np.zeros(3),
                           r.plate.normal, 0.035, COLORS["cop"], visible=loaded)
        tpath = child(path, f"trail/p{k}")
        st = _stance(r.loaded, i)
        pts = r.cop[st]
        if show_trails and len(pts) >= 2:
            cmds += polyline(tpath, pts + 0.002 * r.plate.normal, color) + [show(tpath, True)]
        else:
            cmds += [show(tpath, False)]
    z = body.zmp[i]
    has = bool(np.all(np.isfinite(z)))
    cmds += zmp_marker(child(path, "zmp"), z if has else np.zeros(3), radius=0.02, visible=has)
    ztrail = child(path, "zmp_trail")
    ok = np.isfinite(body.zmp[: i + 1, 0])
    pts = body.zmp[: i + 1][ok]
    if show_trails and len(pts) >= 2:
        cmds += polyline(ztrail, pts + [0, 0, 0.004], COLORS["zmp"]) + [show(ztrail, True)]
    else:
        cmds += [show(ztrail, False)]
    return cmds
