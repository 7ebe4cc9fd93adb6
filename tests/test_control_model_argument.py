"""The simulation takes its model as the rest of the library does: a Biped, or its name."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.control import HalfStepSettings, actuator_for_joint, simulate_half_step
from screwzmp.control.nominal import nominal_half_step
from screwzmp.control.simulation import plant_for
from screwzmp.errors import InvalidInputError, ModelError
from screwzmp.models import Biped, load_biped, read_table
from screwzmp.models.urdf import URDF_DIR


def test_a_biped_and_its_name_give_the_same_run():
    kw = dict(omega_max=5.0, half_step=0.75, disturbance={"q15": 0.1})
    by_name = simulate_half_step(model="vukobratovic20", **kw)
    by_biped = simulate_half_step(model=load_biped("vukobratovic20"), **kw)
    for key in ("t", "q", "zmp", "margin", "currents"):
        assert np.array_equal(getattr(by_name, key), getattr(by_biped, key)), key
    assert by_biped.parameters["model"] == by_name.parameters["model"] == "vukobratovic20"


def test_settings_resolve_the_model():
    b = load_biped("vukobratovic20")
    assert HalfStepSettings().biped is b
    st = HalfStepSettings(model=b)
    assert st.biped is b and st.model_name == "vukobratovic20"
    assert st.as_dict()["model"] == "vukobratovic20"
    assert st.with_(omega_max=3.0).biped is b


def test_the_biped_given_is_the_one_simulated():
    own = Biped(read_table("vukobratovic20"), URDF_DIR / "vukobratovic20.urdf")
    assert own is not load_biped("vukobratovic20")
    assert plant_for(nominal_half_step(), own).biped is own
    assert plant_for(nominal_half_step()).biped is load_biped("vukobratovic20")


def test_other_models_and_non_models_are_refused():
    with pytest.raises(ModelError):
        HalfStepSettings(model=load_biped("vukobratovic14"))
    with pytest.raises(InvalidInputError):
        HalfStepSettings(model=20)
    with pytest.raises(ModelError):
        actuator_for_joint("q4", load_biped("vukobratovic14"))
    assert actuator_for_joint("q4", load_biped("vukobratovic20")) == actuator_for_joint("q4")
