"""The seed_figure widget: every figure renders from the library; the decompositions add up."""

from __future__ import annotations

import numpy as np
import pytest

from app.widgets import get_widget
from app.widgets.seed_figure import FIGURES
from screwzmp.errors import InvalidInputError

W = get_widget("seed_figure")


def _path(c):
    p = getattr(c, "path", None)
    if p is None and hasattr(c, "lower"):  # a Frozen command (scenes.primitives): already lowered
        p = c.lower().get("path")
    return p.lower() if hasattr(p, "lower") else ""


@pytest.mark.parametrize("name", FIGURES)
def test_every_figure_draws_a_scene_and_a_camera(name):
    out = W.update(W.validate({}, {"figure": name}), {"figure": name})
    assert out.scene and all(_path(c).startswith("/meshcat") for c in out.scene)
    assert out.camera and not any(_path(c).startswith("/meshcat") for c in out.camera)
    bare = W.update(W.validate({"labels": False}, {"figure": name}), {"figure": name})
    assert len(bare.scene) < len(out.scene) and not any("/labels/" in _path(c) for c in bare.scene)


@pytest.mark.parametrize("name", ["001-fig4a", "001-fig4b", "001-fig5"])
def test_the_decompositions_add_up(name):
    nums = {n.id: n.value for n in W.update(W.validate({}, {"figure": name}), {"figure": name}).numbers}
    assert nums["residual"] < 1e-12 and all(np.isfinite(nums["intensities"]))


def test_joint_map_numbers_every_joint_at_its_pinocchio_position():
    from screwzmp.models import load_biped

    b = load_biped("vukobratovic20")
    out = W.update(W.validate({}, {"figure": "000-fig27.22"}), {"figure": "000-fig27.22"})
    labels = {_path(c) for c in out.scene if "/labels/" in _path(c)}
    assert {f"/meshcat/labels/{k}" for k in range(1, b.n + 1)} <= labels


def test_a_menu_of_figures_and_a_bad_name():
    p = {"figures": ["001-fig4a", "001-fig5"]}
    assert [c.id for c in W.controls(p)] == ["figure", "labels"]
    out = W.update(W.validate({"figure": "001-fig5"}, p), p)
    assert "DEC3" in out.message
    with pytest.raises(InvalidInputError):
        W.controls({"figure": "fig99"})


def test_fig27_3_the_three_cases_from_the_library():
    out = W.update(W.validate({}, {"figure": "000-fig27.3"}), {"figure": "000-fig27.3"})
    n = {x.id: x.value for x in out.numbers}
    # (a) 60 N at 1.40 m: x = F h / (m g); (b) beyond the toes at 0.18 m, CoP on the edge
    assert n["zmp_a"][0] == pytest.approx(60 * 1.40 / (70.53 * 9.81), abs=1e-3)
    assert n["izmp_b"][0] > 0.18 and n["cop_b"][0] == pytest.approx(0.18)
    assert n["moment_b"] == pytest.approx(70.53 * 9.81 * (n["izmp_b"][0] - 0.18), rel=1e-3)
    paths = {_path(c) for c in out.scene}
    assert "/meshcat/panel1/izmp/sphere" in paths and "/meshcat/panel0/zmp/sphere" in paths


@pytest.mark.parametrize("name,joint", [("000-fig27.20a", "q6"), ("000-fig27.20b", "q4")])
def test_fig27_20_the_two_body_model_of_the_compensating_joint(name, joint):
    """The numbers are the controller's two-body model (eq. 27.40) on the upright 20-link biped:
    the mass the joint carries, ℓ and L from the model's own positions, the gain."""
    from screwzmp.control.zmp_feedback import two_body_model
    from screwzmp.models import load_biped

    b = load_biped("vukobratovic20")
    out = W.update(W.validate({}, {"figure": name}), {"figure": name})
    nums = {n.id: n.value for n in out.numbers}
    k = b.index(joint)
    pos, ax = b.joint_positions(np.zeros(b.n))[k], b.joint_axes(np.zeros(b.n))[k]
    # everything above joint k (the stance foot is the root): the links it carries
    import pinocchio as pin

    pin.crba(b.model, b.data, b.to_pin_order(np.zeros(b.n)), pin.Convention.WORLD)
    Y = b.data.oYcrb[b.joint_id(joint)]
    tb = two_body_model(ax, pos, Y.mass, Y.lever, Y.inertia, [0, 0, 0])
    assert nums["m"] == pytest.approx(tb.m) and nums["gain"] == pytest.approx(tb.gain)
    assert nums["L"] == pytest.approx(abs(pos[2]))            # upright: the joint straight above O
    assert 0 < nums["gain"] < 1 and nums["m"] < b.total_mass
    want = {"q6": (57.38, 0.49), "q4": (69.0, 0.92)}[joint]   # the lesson's figures
    assert nums["m"] == pytest.approx(want[0], abs=0.01) and nums["gain"] == pytest.approx(want[1], abs=0.005)
    paths = {_path(c) for c in out.scene}
    assert {"/meshcat/ell/shaft", "/meshcat/L/shaft", "/meshcat/C/sphere", "/meshcat/axis/shaft"} <= paths


def test_fig27_25_the_nine_sagittal_joints_renumbered():
    from screwzmp.control.actuators import SEED_9DOF_TO_20LINK

    out = W.update(W.validate({}, {"figure": "000-fig27.25"}), {"figure": "000-fig27.25"})
    paths = {_path(c) for c in out.scene}
    for new in SEED_9DOF_TO_20LINK:
        assert any(p.startswith(f"/meshcat/joints/{new}") for p in paths), new
    assert not any(p.startswith("/meshcat/joints/10") for p in paths)
    nums = {n.id: n.value for n in out.numbers}
    assert nums["n"] == 9 and nums["m"] == 8
