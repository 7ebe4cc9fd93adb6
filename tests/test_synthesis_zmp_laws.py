"""ZMP laws of Fig. 27.16 and custom laws (screwzmp.synthesis.zmp_laws)."""

import numpy as np
import pytest

from screwzmp.errors import InvalidInputError
from screwzmp.synthesis.zmp_laws import seed_law, zmp_law


def test_seed_laws_values():
    t = np.array([0.0, 0.1, 0.25, 0.35, 0.55, 0.7])
    assert np.allclose(seed_law("I")(t)[:, 0], 0)
    assert np.allclose(seed_law("II")(t)[:, 0], [0, 0, 0, 0.035, 0.035, 0.035])
    assert np.allclose(seed_law("III")(t)[:, 0], [0, 0, 0, 0, 0.035, 0.035])
    assert np.allclose(seed_law("IV")(t)[:, 0], [-0.02, -0.02, 0, 0, 0, 0])
    assert np.allclose(seed_law("V")(t)[:, 0], [-0.02, -0.02, 0, 0, 0, 0.035])
    assert np.allclose(seed_law("V")(t)[:, 1:], 0)


def test_law_IV_breakpoint_beyond_half_step_is_dropped_and_harmless():
    law = seed_law("IV")
    assert list(law.times) == [0.0, 0.2]
    assert list(law.breakpoints) == [0.2]


def test_right_continuous_and_scaled():
    assert seed_law("II")([0.3])[0, 0] == 0.035
    law = seed_law("II", half_step=1.5)
    assert np.isclose(law.times[1], 0.6)


def test_custom_law_validated():
    law = zmp_law({"times": [0, 0.2], "dx": [0.0, 0.03], "dy": [0.0, 0.01]}, 0.75)
    assert np.allclose(law([0.3])[0], [0.03, 0.01, 0])
    for bad, msg in (({"times": [0.1], "dx": [0]}, "starts at t = 0"),
                     ({"times": [0, 0.2, 0.1], "dx": [0, 0, 0]}, "increase"),
                     ({"times": [0, 0.8], "dx": [0, 0]}, "before the end"),
                     ({"times": [0, 0.2], "dx": [0]}, "same length"),
                     ({"times": [0], "dx": [float("nan")]}, "finite"),
                     ({"t": [0]}, "custom ZMP law")):
        with pytest.raises(InvalidInputError, match=msg):
            zmp_law(bad, 0.75)
    with pytest.raises(InvalidInputError, match="I, II, III, IV, V"):
        zmp_law("VI")


def test_off_the_sole_refused():
    with pytest.raises(InvalidInputError, match="stance sole"):
        zmp_law({"times": [0], "dx": [0.3]}, 0.75).check_inside({"heel": 0.06, "toe": 0.18, "width": 0.1})


def test_a_law_with_too_many_pieces_is_refused():
    from screwzmp.synthesis.zmp_laws import MAX_PIECES

    t = np.linspace(0.0, 0.7, MAX_PIECES + 1)
    with pytest.raises(InvalidInputError, match="at most"):
        zmp_law({"times": t, "dx": np.zeros_like(t)}, 0.75)
    assert len(zmp_law({"times": t[:-1], "dx": np.zeros(MAX_PIECES)}, 0.75).times) == MAX_PIECES
