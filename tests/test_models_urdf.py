"""The committed URDFs are the generator's output; they load in yourdfpy and pinocchio."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from screwzmp.models.tables import read_table
from screwzmp.models.urdf import BIPED_NAMES, URDF_DIR, main, urdf_text


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_committed_urdf_is_the_generator_output(name, tmp_path):
    main([str(tmp_path)])
    regenerated = (tmp_path / f"{name}.urdf").read_text()
    committed = (URDF_DIR / f"{name}.urdf").read_text()
    assert regenerated == committed, "run: .venv/bin/python -m screwzmp.models.urdf"
    assert urdf_text(read_table(name)) == committed


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_yourdfpy_validates_and_draws_a_standing_human(name):
    u = yourdfpy.URDF.load(str(URDF_DIR / f"{name}.urdf"))
    assert u.validate()
    n = read_table(name).n
    assert [j for j in u.actuated_joint_names] == [f"q{k}" for k in range(1, n + 1)]
    lo, hi = u.scene.bounds
    assert lo[2] == pytest.approx(0.0, abs=1e-9)          # soles on the floor
    assert 1.75 < hi[2] < 1.95                             # a person's height
    assert hi[0] == pytest.approx(0.18, abs=1e-9)          # the toes are the front-most point
    assert 0.4 < hi[1] - lo[1] < 0.6                       # shoulders wider than the feet


@pytest.mark.parametrize("name", BIPED_NAMES)
def test_pinocchio_reads_the_same_masses_and_joints(name):
    t = read_table(name)
    m = pin.buildModelFromUrdf(str(URDF_DIR / f"{name}.urdf"))
    assert m.nq == m.nv == t.n
    for lk in t.links:
        I = m.inertias[m.getJointId(f"q{lk.id}")]
        assert I.mass == pytest.approx(lk.mass, abs=1e-12)
        if lk.mass > 0:  # a massless body has no mass centre for pinocchio
            assert np.allclose(I.lever, -lk.r_own, atol=1e-15)
        assert np.allclose(I.inertia, np.diag(lk.J), atol=1e-15)
