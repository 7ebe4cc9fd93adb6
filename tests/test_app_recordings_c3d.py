"""POST /api/recordings/c3d: the issue's JSON shape, SI units, nulls, and 422 for bad files."""

from __future__ import annotations

import ezc3d
import numpy as np
import pytest

from screwzmp.gaitlab import BUNDLED_C3D, read_c3d, trial_reactions, whole_body_zmp

GAIT = BUNDLED_C3D["Gait"]


def _post(client, data: bytes, **params):
    return client.post("/api/recordings/c3d", params=params,
                       files={"file": ("trial.c3d", data, "application/octet-stream")})


def test_upload_gait_trial(client):
    r = _post(client, GAIT.read_bytes())
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["rate"] == 1000.0 and len(d["time"]) == 4870
    assert d["markers"]["labels"][:3] == ["RSHO", "ROFF", "RELB"] and d["markers"]["rate"] == 100.0
    trial = read_c3d(GAIT)
    refs = ezc3d.c3d(str(GAIT), extract_forceplat_data=True)["data"]["platform"]
    for p, plate, ref in zip(d["plates"], trial.platforms, refs):
        np.testing.assert_allclose(p["corners"], plate.corners, atol=1e-6)
        assert len(p["cop"]) == len(p["force"]) == len(p["free_moment"]) == 4870
        loaded = np.abs(ref["force"][2]) > 50
        cop = ref["center_of_pressure"].T * 1e-3  # ezc3d: mm → m
        for i in np.flatnonzero(loaded)[::25]:
            np.testing.assert_allclose(p["cop"][i], cop[i], atol=1e-4)
        assert all(p["cop"][i] is None and p["free_moment"][i] is None
                   for i in np.flatnonzero(~loaded))
        # the ground reaction on the foot, in newtons, up
        np.testing.assert_allclose(np.array(p["force"])[:, 2], ref["force"][2], atol=1e-3)
    body = whole_body_zmp(trial_reactions(trial))
    z = d["zmp"]
    assert sum(v is None for v in z) == int((~np.isfinite(body.zmp[:, 0])).sum())
    for i in np.flatnonzero(np.isfinite(body.zmp[:, 0]))[::31]:
        np.testing.assert_allclose(z[i], body.zmp[i], atol=1e-6)
    assert sum(d["double_support"]) == int(body.double_support.sum())


def test_step_and_markers(client):
    d = _post(client, GAIT.read_bytes(), step=10, markers="true").json()
    assert d["rate"] == 100.0 and len(d["time"]) == 487
    pos = d["markers"]["positions"]
    assert len(pos) == 487 and len(pos[0]) == 33
    assert 1.0 < pos[250][0][2] < 1.7  # RSHO, the right shoulder, metres above the floor
    assert pos[0][0] is None  # the subject is not yet in view of the cameras


def test_bundled(client):
    d = client.get("/api/recordings/c3d/Gait", params={"step": 5}).json()
    assert len(d["time"]) == 974 and len(d["plates"]) == 2
    assert client.get("/api/recordings/c3d/nope").status_code == 422


@pytest.mark.parametrize("data, needle", [
    (b"Time[s]\tFx[N]\tFy[N]\tFz[N]\tMx[Nm]\tMy[Nm]\tMz[Nm]\n" + b"0\t1\t2\t3\t4\t5\t6\n" * 100,
     "not a C3D file"),
    (b"", "not a C3D file"),
])
def test_not_c3d_is_422(client, data, needle):
    r = _post(client, data)
    assert r.status_code == 422
    assert needle in r.json()["detail"]


def test_no_platform_and_inconsistent_are_422(client, tmp_path):
    c = ezc3d.c3d(str(GAIT))
    c["parameters"]["FORCE_PLATFORM"]["USED"]["value"] = np.array([0])
    c.write(str(tmp_path / "none.c3d"))
    r = _post(client, (tmp_path / "none.c3d").read_bytes())
    assert r.status_code == 422 and "no force platform" in r.json()["detail"]
    c = ezc3d.c3d(str(GAIT))
    fp = c["parameters"]["FORCE_PLATFORM"]
    fp["CHANNEL"]["value"] = fp["CHANNEL"]["value"] + 40
    c.write(str(tmp_path / "bad.c3d"))
    r = _post(client, (tmp_path / "bad.c3d").read_bytes())
    assert r.status_code == 422 and "inconsistent" in r.json()["detail"]


def test_bad_options_are_422(client):
    assert _post(client, GAIT.read_bytes(), step=0).status_code == 422
    assert _post(client, GAIT.read_bytes(), min_fz=-1).status_code == 422


def test_upload_bounds(client, monkeypatch):
    """Bounded in size (a body over 32 MB is refused before it is read: 413) and in samples (a
    sentence in a 422: the bound is the route's, passed to the worker)."""
    from app.routes import recordings_c3d
    from screwzmp.gaitlab import MAX_C3D_BYTES

    big = GAIT.read_bytes() + bytes(MAX_C3D_BYTES)
    r = _post(client, big)
    assert r.status_code == 413 and r.json()["error"] == "http_413" and "larger" in r.json()["detail"]
    monkeypatch.setattr(recordings_c3d, "MAX_ANALOG_SAMPLES", 1000)
    r = _post(client, GAIT.read_bytes(), step=10)
    assert r.status_code == 422
    assert "4870 analog samples; at most 1000" in r.json()["detail"]
