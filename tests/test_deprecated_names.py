"""The names issue 16 replaced still work (lessons, REST clients and older code use them)."""

from __future__ import annotations

import numpy as np
import pytest

from app.schemas import SimulateIn, SynthesisIn
from screwzmp.control import nominal_half_step
from screwzmp.models import load_biped
from screwzmp.zmp import explicit_zmp_many, zmp_many


def test_rest_half_step_old_field_names():
    assert SimulateIn.model_validate({"T": 0.5}).half_step == 0.5
    assert SimulateIn.model_validate({"half_step": 0.5}).half_step == 0.5
    body = {"model": "vukobratovic14", "zmp_law": "I"}
    assert SynthesisIn.model_validate(dict(body, half_step_duration=1.0)).half_step == 1.0
    assert SynthesisIn.model_validate(dict(body, half_step=1.0)).half_step == 1.0


def test_python_old_names():
    with pytest.warns(DeprecationWarning):
        old = nominal_half_step(T=0.8)
    assert old is nominal_half_step(0.8) and old.half_step == old.T == 0.8
    assert zmp_many is explicit_zmp_many
    b = load_biped("vukobratovic14")
    q = np.arange(b.n, dtype=float)
    assert np.array_equal(b.to_pin(q), b.to_pin_order(q))
    assert np.array_equal(b.from_pin(b.to_pin_order(q)), q)
    r = b.static_equilibrium(b.neutral())
    assert r.to_dict() == r.as_dict()


def test_control_half_step_is_one_name():
    """The control package says ``half_step`` too (fields, answers); ``T`` stays a read-only alias."""
    from screwzmp.control import HalfStepSettings

    st = HalfStepSettings(half_step=0.6)
    assert st.half_step == st.T == 0.6 and "T" not in st.as_dict() and st.as_dict()["half_step"] == 0.6
    nom = nominal_half_step(0.6)
    assert nom.half_step == nom.T == 0.6 and nom.describe()["half_step"] == 0.6


def test_synthesis_answers_say_half_step():
    """The synthesis' descriptions (synergy, walk) name the half-step's duration ``half_step``."""
    from screwzmp.synthesis import synthesize, walk

    r = synthesize(load_biped("vukobratovic14"), "I", step_length=0.4, half_step=0.75)
    d = walk(r, steps=2).as_dict()
    assert d["half_step"] == pytest.approx(0.75) and "half_step_duration" not in d
    syn = r.synergy.describe()  # the pendulum synergy (the default)
    assert syn["half_step"] == pytest.approx(0.75) and "half_step_duration" not in syn
