"""normal_gait.csv as periodic curves (screwzmp.synthesis.gait_data)."""

import numpy as np

from screwzmp.synthesis.gait_data import GAIT_CSV, normal_gait


def test_package_copy_is_the_reference_data():
    import pathlib

    shared = pathlib.Path("/work/shared/data/normal_gait.csv")
    if shared.exists():
        assert GAIT_CSV.read_bytes() == shared.read_bytes()
    assert "gaitutils" in (GAIT_CSV.parent / "normal_gait.README.md").read_text()


def test_radians_once_and_fit_close_to_table():
    g = normal_gait()
    c = g.samples["c"]
    # degrees → radians: 0 % hip flexion is 33.546°
    assert np.isclose(g.samples["hip"][0], np.deg2rad(33.546))
    for k in ("hip", "knee", "ankle", "pelvis"):
        f = getattr(g, k)
        rms = np.sqrt(np.mean((f(c) - g.samples[k]) ** 2))
        assert rms < np.deg2rad(0.3), k


def test_periodic_and_exact_derivatives():
    g = normal_gait()
    c = np.linspace(0, 1, 2001)
    h = c[1] - c[0]
    f0, f1, f2 = g.knee(c), g.knee(c, 1), g.knee(c, 2)
    assert np.isclose(g.knee(0.0), g.knee(1.0))
    assert np.allclose(np.gradient(f0, h)[2:-2], f1[2:-2], atol=1e-3 * np.abs(f1).max())
    assert np.allclose(np.gradient(f1, h)[2:-2], f2[2:-2], atol=1e-3 * np.abs(f2).max())


def test_events_from_header():
    ev = normal_gait().events
    assert np.isclose(ev["opposite_foot_off"], 0.16233)
    assert np.isclose(ev["opposite_foot_contact"], 0.50423)
    assert np.isclose(ev["foot_off"], 0.65481)
