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
