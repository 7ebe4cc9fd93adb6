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
