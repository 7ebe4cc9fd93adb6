"""C3D trials: force platforms read with ezc3d, CoP / free moment / whole-body ZMP computed by the
library's own wrench → ZMP functions, checked against ezc3d's own platform analysis."""

from __future__ import annotations

import pathlib

import ezc3d
import numpy as np
import pytest

from screwzmp.errors import RecordingFormatError, ScrewZmpError
from screwzmp.gaitlab import (
    BUNDLED_C3D,
    analyse_c3d,
    plate_reaction,
    read_c3d,
    trial_reactions,
    whole_body_zmp,
)
from screwzmp.geometry import Wrench
from screwzmp.zmp import double_support_zmp

GAIT = BUNDLED_C3D["Gait"]
SHARED = pathlib.Path("/work/shared/data/force_plate/Gait.c3d")


@pytest.fixture(scope="module")
def trial():
    return read_c3d(GAIT)


@pytest.fixture(scope="module")
def reference():
    """ezc3d's own force-platform analysis of the same file (its C++ ForcePlatform module)."""
    return ezc3d.c3d(str(GAIT), extract_forceplat_data=True)["data"]["platform"]


def test_bundled_copy_is_the_shared_file():
    if not SHARED.exists():
        pytest.skip("shared reference data not on this machine")
    assert GAIT.read_bytes() == SHARED.read_bytes()


def test_reads_plates_rates_markers(trial):
    assert trial.analog_rate == 1000.0 and trial.marker_rate == 100.0
    assert len(trial.platforms) == 2
    assert [p.type for p in trial.platforms] == [4, 4]
    # the transducers 59.4 mm and 53.0 mm below the surface (shared data README)
    assert [round(p.depth * 1000, 1) for p in trial.platforms] == [59.4, 53.0]
    for p in trial.platforms:
        assert p.corners.shape == (4, 3)
        np.testing.assert_allclose(p.corners[:, 2], 0.0, atol=1e-9)  # surfaces in z = 0 (m)
        np.testing.assert_allclose(p.normal, [0, 0, 1], atol=1e-12)
        np.testing.assert_allclose(p.rotation.T @ p.rotation, np.eye(3), atol=1e-12)
        assert np.linalg.det(p.rotation) == pytest.approx(1.0)
        # the transducer origin lies below the surface
        assert p.transducer_origin[2] == pytest.approx(-p.depth)
        # the working surface of an AMTI plate is about 0.5 × 0.6 m ... 0.9 m
        side = np.linalg.norm(np.diff(p.corners, axis=0), axis=1)
        assert np.all((side > 0.4) & (side < 1.0))
        assert p.reaction_sign == 1.0  # this lab stores the reaction (vertical force > 0 up)
    assert len(trial.marker_labels) == trial.markers.shape[1] == 33
    assert trial.markers.shape == (487, 33, 3)
    assert trial.marker_labels[0] == "RSHO"
    z = trial.markers[..., 2]
    z = z[np.isfinite(z)]
    assert 0.0 <= z.min() and z.max() < 2.0  # metres: a person in a lab
    assert len(trial) == 4870 and trial.time[-1] == pytest.approx(4.869)


def test_calibration_is_applied(trial, reference):
    """Type 4: [F; M] = CAL_MATRIX · channels; ezc3d's lab force is R·F."""
    raw = ezc3d.c3d(str(GAIT))["data"]["analogs"][0]
    for p, ref in zip(trial.platforms, reference):
        fm = p.cal_matrix @ raw[list(p.channels)]
        np.testing.assert_allclose(p.forces, fm[:3].T, rtol=1e-12)
        np.testing.assert_allclose(p.moments, fm[3:].T * 1e-3, rtol=1e-12)  # N·mm → N·m
        assert not np.allclose(p.cal_matrix, np.diag(np.diag(p.cal_matrix)))  # cross-talk terms
        np.testing.assert_allclose(p.rotation @ p.forces.T, ref["force"], atol=1e-9)


def test_cop_agrees_with_ezc3d_on_every_loaded_sample(trial, reference, record_property):
    """The issue's test: every sample with |Fz| > 50 N, both plates, to 0.1 mm. (Measured: the
    two computations agree to float precision, ~1e-13 mm on 567 and 561 samples; the figure is
    recorded as the test's property ``max_cop_difference_mm_plate<k>``.)"""
    for p, ref in zip(trial.platforms, reference):
        r = plate_reaction(p, min_fz=50.0)
        loaded = np.abs(ref["force"][2]) > 50.0
        assert loaded.sum() > 400  # a real stance phase on each plate
        np.testing.assert_array_equal(r.loaded, loaded)
        err = np.linalg.norm(r.cop[loaded] - ref["center_of_pressure"].T[loaded] * 1e-3, axis=1)
        record_property(f"max_cop_difference_mm_plate{p.index + 1}", float(err.max() * 1e3))
        record_property(f"loaded_samples_plate{p.index + 1}", int(loaded.sum()))
        assert err.max() < 1e-4, f"plate {p.index + 1}: {err.max() * 1e3:.4f} mm"
        # the same formula as ezc3d's, in double precision: far below the 0.1 mm asked for
        assert err.max() < 1e-9, f"plate {p.index + 1}: {err.max() * 1e3:.3g} mm"
        assert np.all(np.isnan(r.cop[~loaded]))
        # the CoP lies on the working surface, inside the plate (but for the first instants of
        # a heel strike, when a small load near the edge makes the CoP noisy)
        lo, hi = p.corners.min(axis=0), p.corners.max(axis=0)
        c = r.cop[loaded]
        inside = np.all((c[:, :2] >= lo[:2]) & (c[:, :2] <= hi[:2]), axis=1)
        assert inside.mean() > 0.95
        assert np.all((c[:, :2] >= lo[:2] - 0.05) & (c[:, :2] <= hi[:2] + 0.05))
        np.testing.assert_allclose(c[:, 2], 0.0, atol=1e-12)


def test_depth_term_matters(trial, reference):
    """Without the origin offset the CoP moves by centimetres: the test above can fail."""
    import dataclasses

    p = trial.platforms[0]
    flat = dataclasses.replace(p, origin=np.array([p.origin[0], p.origin[1], 0.0]))
    r, r0 = plate_reaction(p), plate_reaction(flat)
    d = np.linalg.norm(r.cop - r0.cop, axis=1)[r.loaded]
    assert d.max() > 0.005


def test_free_moment_is_the_whole_moment_about_the_cop(trial, reference):
    """About the CoP the ground wrench is a force plus a moment along the normal only; that
    moment is ezc3d's Tz (checked with the geometry's own Wrench.moment_about)."""
    for p, ref in zip(trial.platforms, reference):
        r = plate_reaction(p)
        idx = np.flatnonzero(r.loaded)[:: 37]
        for i in idx:
            w = Wrench(r.force[i], r.moment[i])  # world, about the lab origin
            m_cop = w.moment_about(r.cop[i])
            np.testing.assert_allclose(m_cop[:2], 0.0, atol=1e-9)
            assert m_cop[2] == pytest.approx(r.free_moment[i], abs=1e-12)
        tz = ref["Tz"].T[r.loaded] @ p.normal * 1e-3
        np.testing.assert_allclose(r.free_moment[r.loaded], tz, atol=1e-9)
        assert np.nanmax(np.abs(r.free_moment)) > 0.5  # a real walk twists the foot (N·m)


def test_whole_body_zmp_two_routes_and_double_support(trial):
    rs = trial_reactions(trial)
    body = whole_body_zmp(rs)
    ok = np.isfinite(body.zmp[:, 0])
    np.testing.assert_array_equal(ok, body.loaded.any(axis=1))
    np.testing.assert_allclose(body.zmp[ok], body.zmp_summed[ok], atol=1e-12)
    np.testing.assert_allclose(body.zmp[ok, 2], 0.0, atol=1e-12)
    ds = body.double_support
    assert 20 < ds.sum() < 400  # a walk has short double supports
    # seed 002 double support from the two CoPs (no moments at a CoP but the free one)
    r, l = rs
    p = double_support_zmp(r.cop[ds], r.force[ds], l.cop[ds], l.force[ds])
    np.testing.assert_allclose(body.zmp[ds], p, atol=1e-12)
    # it lies on the segment between the two CoPs, strictly inside
    t = np.einsum("ij,ij->i", p - l.cop[ds], r.cop[ds] - l.cop[ds]) / np.einsum(
        "ij,ij->i", r.cop[ds] - l.cop[ds], r.cop[ds] - l.cop[ds])
    assert np.all((t > 0) & (t < 1))
    # single support: the ZMP is the loaded foot's CoP
    for k, rr in enumerate(rs):
        only = body.loaded[:, k] & ~ds
        np.testing.assert_allclose(body.zmp[only], rr.cop[only], atol=1e-12)


def _rewrite(tmp_path, edit, name="edited.c3d"):
    c = ezc3d.c3d(str(GAIT))
    edit(c)
    out = tmp_path / name
    c.write(str(out))
    return out


def test_type_2_plate_gives_the_same_cop(tmp_path, trial):
    """The same trial stored as type-2 plates (channels already in N, N·mm): same CoP."""

    def to_type2(c):
        fp = c["parameters"]["FORCE_PLATFORM"]
        an = c["data"]["analogs"]
        for i in range(2):
            idx = fp["CHANNEL"]["value"][:, i] - 1
            an[0, idx] = fp["CAL_MATRIX"]["value"][:, :, i] @ an[0, idx]
        c["data"]["analogs"] = an
        fp["TYPE"]["value"] = np.array([2, 2])

    t2 = read_c3d(_rewrite(tmp_path, to_type2))
    assert [p.type for p in t2.platforms] == [2, 2]
    assert all(p.cal_matrix is None for p in t2.platforms)
    ref2 = ezc3d.c3d(str(tmp_path / "edited.c3d"), extract_forceplat_data=True)["data"]["platform"]
    for p2, p4, ref in zip(t2.platforms, trial.platforms, ref2):
        a, b = plate_reaction(p2), plate_reaction(p4)
        both = a.loaded & b.loaded
        assert both.sum() > 400
        # float32 storage of the rewritten channels: agreement to a micrometre
        assert np.nanmax(np.abs(a.cop[both] - b.cop[both])) < 1e-6
        err = np.abs(a.cop[a.loaded] - ref["center_of_pressure"].T[a.loaded] * 1e-3)
        assert err.max() < 1e-4


def test_not_c3d(tmp_path):
    with pytest.raises(RecordingFormatError, match="not a C3D file"):
        read_c3d(b"Fx,Fy,Fz,Mx,My,Mz\n1,2,3,4,5,6\n" * 40)
    with pytest.raises(RecordingFormatError, match="not a C3D file"):
        read_c3d(b"")
    bad = bytearray(GAIT.read_bytes()[:600])  # a valid header, then nothing
    with pytest.raises(RecordingFormatError):
        read_c3d(bytes(bad))
    # cut in the data: ezc3d would fill the missing frames with zeros
    with pytest.raises(RecordingFormatError, match="truncated"):
        read_c3d(GAIT.read_bytes()[:300_000])


def test_no_platform(tmp_path):
    def none(c):
        c["parameters"]["FORCE_PLATFORM"]["USED"]["value"] = np.array([0])

    with pytest.raises(RecordingFormatError, match="no force platform"):
        read_c3d(_rewrite(tmp_path, none))


@pytest.mark.parametrize("what, edit, match", [
    ("channel beyond the analogs",
     lambda fp: fp["CHANNEL"].__setitem__("value", fp["CHANNEL"]["value"] + 40), "analog channels"),
    ("unsupported type", lambda fp: fp["TYPE"].__setitem__("value", np.array([5, 4])), "type 5"),
    ("degenerate corners",
     lambda fp: fp["CORNERS"].__setitem__("value", np.zeros_like(fp["CORNERS"]["value"])), "CORNERS"),
    ("more plates than types", lambda fp: fp["USED"].__setitem__("value", np.array([3])), "inconsistent"),
])
def test_inconsistent_parameters(tmp_path, what, edit, match):
    def e(c):
        edit(c["parameters"]["FORCE_PLATFORM"])

    with pytest.raises(RecordingFormatError, match=match):
        read_c3d(_rewrite(tmp_path, e))


def test_bounds():
    data = GAIT.read_bytes()
    with pytest.raises(RecordingFormatError, match="MB"):
        read_c3d(data, max_bytes=100_000)
    with pytest.raises(RecordingFormatError, match="4870 analog samples"):
        read_c3d(data, max_samples=1000)


def test_analyse_shape_si_units():
    d = analyse_c3d(GAIT.read_bytes(), step=10)
    assert d["rate"] == 100.0 and len(d["time"]) == 487
    assert d["markers"]["rate"] == 100.0 and len(d["markers"]["labels"]) == 33
    assert len(d["plates"]) == 2
    for p in d["plates"]:
        assert len(p["corners"]) == 4 and len(p["cop"]) == len(p["force"]) == len(p["free_moment"]) == 487
        fz = np.array([f[2] for f in p["force"]])
        assert 600 < fz.max() < 1000  # N: a person of 60-90 kg walking
        for c, f in zip(p["cop"], p["force"]):
            assert (c is None) == (f[2] <= 50.0)
    assert len(d["zmp"]) == 487
    assert any(z is None for z in d["zmp"]) and any(z is not None for z in d["zmp"])
    with pytest.raises(ScrewZmpError, match="step"):
        analyse_c3d(GAIT, step=0)
