"""screwzmp.scenes — the 3D views of the course as meshcat commands (pure functions, no I/O).

Every function returns a ``list`` of meshcat command objects (``meshcat.commands.SetObject``,
``SetTransform``, ``SetProperty``, ``SetAnimation``, ``Delete``) built with meshcat's own
geometry classes. Nothing is sent: the app pushes them to a page with
``app.scene_hub.hub.send(page_id, commands)`` (see ``app/scene_hub.py``); a widget's ``update``
returns them as its ``scene``. Concatenate lists to build a scene::

    from screwzmp import scenes
    from screwzmp.geometry import Wrench, Plane
    from screwzmp.zmp import construct_zmp

    s = scenes.Scale(newton=0.02, newton_metre=0.25)          # seed 001 Fig. 2: reference lengths
    w = Wrench([0, 0, 35], [0, 0, -2.4])
    cmds = (scenes.viewer_style()                              # light background, no axes triad
            + scenes.wrench_glyph("wrench", w, s)              # Fig. 1b
            + scenes.reference_scale("reference", s, origin=[-0.5, 0, 0])   # Fig. 2
            + scenes.camera_frame([[0, 0, -0.3], [0, 0, 0.7]]))
    hub.send(page_id, cmds)

Paths and updates
    Each glyph lives under the path you give (``"wrench"`` means ``/meshcat/wrench``; a leading
    ``/`` is absolute). Drawing a glyph again at the same path replaces it; unchanged parts are
    byte-identical (deterministic UUIDs), and the hub forwards only what changed, so redrawing
    on every slider move is cheap (typically a few ``set_transform``). Parts a case does not use
    are hidden, not deleted. A widget returns the *whole* scene for its values
    (``app.scene_hub.SceneHub.render`` sends the page the difference): what a state does not
    show is simply left out of its list. ``delete(path)`` and ``show(path, False)`` remain for
    incremental drawing (``hub.send``).

Shared parts (``screwzmp.scenes.primitives``)
    ``cylinder(height, radius, top=, bottom=)``, ``arrow_parts(path, tail, tip, width, color)``,
    ``disc_parts(path, names, centers, radii, normal, thickness, color)``, ``mesh``, ``place``,
    ``segment_matrix``, ``frame_matrix``, ``material``: build new glyphs from these.

Units and frames
    World coordinates, metres, newtons, radians. Wrenches are ``screwzmp.geometry.Wrench`` (any
    frame: drawn in the world) or ``(force, moment about the world origin)`` pairs. Lengths of
    forces and moments are drawn with a :class:`Scale` (metres per N, metres per Nm), shown by
    :func:`reference_scale`.

Glyphs (seed 001's figures)
    ``wrench_glyph(path, wrench, scale, near=, color=, discs=)``  Fig. 1b: arrow = force on the
        screw axis, starting at the axis point nearest to ``near``; two discs on the axis whose
        distance is |m_axis| = |λ f|, from the large to the small disc in the direction of the
        moment along the axis; ``discs="after"`` (beyond the arrow's tip, default), ``"middle"``
        or ``"anchor"``. ``wrench_layout`` gives the same numbers (anchor, tip, disc centres).
    ``pure_force_glyph(path, force, point, scale)``  Fig. 3a (λ = 0): no discs.
    ``pure_moment_glyph(path, moment, point, scale)``  Fig. 3b (λ = ∞): discs only.
    ``screw_glyph(path, screw, scale)``  Fig. 1a: the axis with two ticks |λ| apart (1 m per m).
    ``arrow_glyph(path, tail, vector, width=, color=)``  a plain arrow (a lever, a velocity).
    ``reference_scale(path, scale, origin=, along=, up=)``  Fig. 2: bars for m, N and Nm, labelled.

Ground, support, ZMP
    ``ground_plane(path, plane, size, center=, grid=, normal_arrow=)``  a piece of any
        ``Plane`` (top face = the plane, local z = its normal).
    ``support_polygon(path, polygon, plane=)``  a ``SupportPolygon`` or (m, 2)/(m, 3) vertices.
    ``zmp_marker``, ``cop_marker``, ``izmp_marker``, ``point_marker(path, point, ...)``.
    ``polyline(path, points (N, 3))``  e.g. a CoP trajectory.
    ``ring_marker(path, point, normal, radius)``  a flat ring around a point (a second answer).
    ``friction_cone(path, apex, mu)``  a Coulomb cone of half-angle atan μ on the ground.
    ``zmp_construction(path, result, scale, step=0..4)``  seed 001 Fig. 6 from
        ``construct_zmp(w, ground)``: P, W'_n, W'_⊥, l and the ZMP, shown step by step.

Biped (seed 000's models, ``screwzmp.models.load_biped``)
    ``biped(path, model, q=None, opacity=)``  the figure from its URDF (meshcat primitives; meshes
        via trimesh), in posture q (seed numbering q1..qn, radians).
    ``biped_posture(path, model, q)``  only the link placements (one ``set_transform`` per link).
    ``biped_animation(path, model, times, qs, loop=, points=)``  a meshcat animation along a
        trajectory; ``points={"zmp": (N, 3)}`` moves other nodes (a marker drawn at the origin)
        in step with it. The viewer's "Open Controls" panel plays, pauses and scrubs it;
        ``stop_animation()`` ends it (one animation per page).
    ``biped_points(model, q)``  link origins, for ``camera_frame``; ``com_marker(path, com)``.

Camera, viewer, labels, legend
    ``camera_look_at(eye, target)``  (meshcat 0.3.2 has no set_cam_pos: ``set_property`` on
        ``/Cameras/default/rotated/<object>`` ``position`` and ``target``; scene.js applies the
        target). ``camera_frame(points, direction=)`` frames a set of points.
    ``viewer_style(grid=, axes=, background=)``  meshcat's grid, axes triad, background.
    ``label(path, text, position, color=)``  an HTML text label that follows a 3D point (shown
        by ``/static/js/scene.js``; hidden with its node, removed with it).
    ``legend(*kinds)``  ``[{"color": "#rrggbb", "label": ...}]`` for the page's legend, with the
        colours of :data:`COLORS` (``css(color)`` converts one).
    ``seed_figure(name)``  a whole scene of seed 001 Fig. 1a, 1b/2, 3a, 3b or 6.

In the browser
    ``/static/js/scene.js``: ``ScrewzmpScene.attach(element, pageId, {controls})`` makes the view
    and keeps it connected to ``/ws/scene/{pageId}``; ``view.applied`` counts the commands
    applied and ``view.whenApplied(n)`` resolves after the render that shows the first n.
    ``GET /scene-test?page=<id>`` is a bare page with one view (for trying scenes out); the
    routes ``POST /api/scene/{page}/wrench``, ``/figure/{name}`` and ``/biped`` draw into a page.
"""

from screwzmp.scenes.biped import (
    biped,
    biped_animation,
    biped_points,
    biped_posture,
    com_marker,
    stop_animation,
    urdf_visuals,
)
from screwzmp.scenes.camera import (
    CAMERA_PATH,
    camera_eye_from_commands,
    camera_frame,
    camera_look_at,
    viewer_style,
)
from screwzmp.scenes.construction import CONSTRUCTION_PARTS, zmp_construction
from screwzmp.scenes.figures import FIGURES, seed_figure
from screwzmp.scenes.ground import (
    cop_marker,
    friction_cone,
    ground_plane,
    izmp_marker,
    plane_rotation,
    point_marker,
    polyline,
    ring_marker,
    support_polygon,
    zmp_marker,
)
from screwzmp.scenes.labels import LEGEND_TEXT, label, legend
from screwzmp.scenes.primitives import arrow_parts, cylinder, delete, disc_parts, node, show
from screwzmp.scenes.reference import reference_scale, reference_values
from screwzmp.scenes.style import COLORS, Scale, css, nice_number
from screwzmp.scenes.wrench import (
    WrenchLayout,
    arrow_glyph,
    pure_force_glyph,
    pure_moment_glyph,
    screw_glyph,
    wrench_glyph,
    wrench_layout,
)

__all__ = [
    "CAMERA_PATH",
    "COLORS",
    "CONSTRUCTION_PARTS",
    "FIGURES",
    "LEGEND_TEXT",
    "Scale",
    "WrenchLayout",
    "arrow_glyph",
    "arrow_parts",
    "biped",
    "biped_animation",
    "biped_points",
    "biped_posture",
    "camera_eye_from_commands",
    "camera_frame",
    "camera_look_at",
    "com_marker",
    "cop_marker",
    "css",
    "cylinder",
    "delete",
    "disc_parts",
    "friction_cone",
    "ground_plane",
    "izmp_marker",
    "label",
    "legend",
    "nice_number",
    "node",
    "plane_rotation",
    "point_marker",
    "polyline",
    "pure_force_glyph",
    "pure_moment_glyph",
    "reference_scale",
    "reference_values",
    "ring_marker",
    "screw_glyph",
    "seed_figure",
    "show",
    "stop_animation",
    "support_polygon",
    "urdf_visuals",
    "viewer_style",
    "wrench_glyph",
    "wrench_layout",
    "zmp_construction",
    "zmp_marker",
]
