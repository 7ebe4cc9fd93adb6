"""REST routes of app/routes/geometry.py, including bad input → 422 with a message."""

import math

import numpy as np
import pytest

from screwzmp.geometry import Plane, Wrench
from screwzmp.zmp import explicit_zmp


def test_screw(client):
    r = client.post("/api/screw", json={"force": [0, 0, 35], "moment": [0, 0, -2.4], "point": [0.1, 0.2, 0]})
    assert r.status_code == 200, r.text
    b = r.json()
    assert b["pitch"] == pytest.approx(-2.4 / 35) and b["intensity"] == pytest.approx(35)
    assert b["axis_point"][:2] == pytest.approx([0.1, 0.2]) and b["kind"] == "general"
    assert b["plucker"][3:] == [0, 0, 35]
    pm = client.post("/api/screw", json={"force": [0, 0, 0], "moment": [0, 3, 4]}).json()
    assert pm["pure_moment"] and pm["pitch"] is None and pm["pseudo_intensity"] == pytest.approx(5)


def test_zmp_matches_the_library(client):
    f, m, p = [10, -5, 400], [3, 7, 1], [0.1, 0.0, 0.05]
    ground = {"point": [0, 0, 0.02], "normal": [0.1, 0.0, 1.0]}
    r = client.post("/api/zmp", json={"force": f, "moment": m, "point": p, "ground": ground})
    assert r.status_code == 200, r.text
    b = r.json()
    w = Wrench(f, np.array(m) + np.cross(p, f))
    z = explicit_zmp(w, Plane(ground["point"], ground["normal"]))
    assert b["zmp"] == pytest.approx(z.tolist(), abs=1e-12)
    assert b["explicit_zmp"] == pytest.approx(z.tolist(), abs=1e-12)
    c = b["construction"]
    for k in ("P", "W_n", "W_perp", "l", "m_bar_n", "f_n", "f_perp", "m_n", "m_perp", "theta", "pitch"):
        assert k in c
    n = np.array(ground["normal"]) / np.linalg.norm(ground["normal"])
    assert np.linalg.norm(np.cross(b["moment_at_zmp"], n)) < 1e-9
    assert client.post("/api/zmp", json={"force": [0, 0, 1], "moment": [0, 0, 0]}).json()["zmp"] == [0, 0, 0]


@pytest.mark.parametrize(
    "body, needle",
    [
        ({"force": [1, 0, 0], "moment": [0, 0, 0]}, "parallel to the ground"),
        ({"force": [0, 0, -5], "moment": [0, 0, 0]}, "pull"),
        ({"force": [0, 0, 0], "moment": [0, 1, 0]}, "no force"),
        ({"force": [0, 0, 1], "moment": [0, 0, 0], "ground": {"normal": [0, 0, 0]}}, "normal must not be the zero"),
        ({"force": [0, 0], "moment": [0, 0, 0]}, "force"),
        ({"force": [0, 0, 1], "moment": [0, 0, 0], "extra": 1}, "extra"),
    ],
)
def test_zmp_bad_input(client, body, needle):
    r = client.post("/api/zmp", json=body)
    assert r.status_code == 422
    assert needle in r.json()["detail"]


def test_nan_and_infinity_are_422(client):
    raw = '{"force": [NaN, 0, 1], "moment": [0, 0, Infinity]}'
    r = client.post("/api/zmp", content=raw, headers={"content-type": "application/json"})
    assert r.status_code == 422 and "finite" in r.json()["detail"]


def test_contacts_and_double_support(client):
    body = {"contacts": [{"point": [0, 0.1, 0], "force": [0, 0, 100]},
                         {"point": [0.2, -0.1, 0], "force": [0, 0, 300], "moment": [0, 0, 1]}]}
    r = client.post("/api/zmp/contacts", json=body)
    assert r.status_code == 200 and r.json()["zmp"] == pytest.approx([0.15, -0.05, 0])
    r = client.post("/api/zmp/double-support", json={"right": {"point": [0, 0.1, 0], "force": [0, 0, 100]},
                                                     "left": {"point": [0.2, -0.1, 0], "force": [0, 0, 300]}})
    assert r.json()["zmp"] == pytest.approx([0.15, -0.05, 0])
    bad = client.post("/api/zmp/contacts", json={"contacts": [{"point": [0, 0, 0], "force": [0, 0, -1]}]})
    assert bad.status_code == 422 and "pull" in bad.json()["detail"]
    assert client.post("/api/zmp/contacts", json={"contacts": []}).status_code == 422


def test_sensor_routes(client):
    r = client.post("/api/zmp/sensor", json={"force": [10, 0, 500], "moment": [5, -20, 0], "dz": 0.04})
    assert r.json()["cop"] == pytest.approx([(20 - 0.4) / 500, 5 / 500, -0.04])
    r = client.post("/api/zmp/sensor", json={"force": [0, 0, 0], "moment": [0, 0, 0]})
    assert r.status_code == 422 and "normal force" in r.json()["detail"]
    r = client.post("/api/zmp/sensor/batch", json={"forces": [[0, 0, 100], [0, 0, 0]], "moments": [[1, 0, 0], [0, 0,
                                                                                                               0]]})
    assert r.json()["cop"][0] == pytest.approx([0, 0.01, 0]) and r.json()["cop"][1] == [None, None, None]
    r = client.post("/api/zmp/three-sensors", json={"R_A": 100, "R_B": 100, "R_C": 100})
    assert r.json()["zmp"] == pytest.approx([(0.24 - 0.06) / 3, 0, 0])
    assert client.post("/api/zmp/three-sensors", json={"R_A": 0, "R_B": 0, "R_C": 0}).status_code == 422
    assert client.post("/api/zmp/three-sensors", json={"R_A": -1, "R_B": 0, "R_C": 0}).status_code == 422


def test_decompose(client):
    w = {"force": [0, 0, 10], "moment": [0, 0, 0], "point": [1, 0, 0]}
    r = client.post("/api/decompose", json={**w, "rule": "DEC1", "axes": [
        {"point": [1, 0, 0], "direction": [1, 0, 1]}, {"point": [1, 0, 0], "direction": [-1, 0, 1]}]})
    assert r.status_code == 200, r.text
    b = r.json()
    assert b["unique"] and b["intensities"] == pytest.approx([math.sqrt(50)] * 2)
    tot = np.sum([c["force"] for c in b["components"]], axis=0)
    assert tot == pytest.approx([0, 0, 10])
    r = client.post("/api/decompose", json={**w, "rule": "DEC1", "axes": [
        {"point": [0, 0, 0], "direction": [1, 0, 1]}, {"point": [0, 0, 1], "direction": [-1, 0, 1]}]})
    assert r.status_code == 422 and r.json()["values"]["condition"] == "concurrent"
    r = client.post("/api/decompose", json={**w, "rule": "theorem3", "axes": [
        {"point": [0, 0, 0], "direction": [0, 0, 1]}, {"direction": [0, 1, 0]}]})
    assert r.status_code == 200 and r.json()["intensities"] == pytest.approx([10, -10])
    r = client.post("/api/decompose", json={**w, "rule": "theorem3", "axes": [
        {"point": [0, 0, 0], "direction": [0, 0, 1]}, {"direction": [1, 0, 0]}]})
    assert r.status_code == 422 and r.json()["values"]["condition"] == "condition_7"
    r = client.post("/api/decompose", json={**w, "rule": "theorem2", "axes": [
        {"point": [1, 0, 0], "direction": [1, 0, 1], "pitch": 0.1}, {"point": [1, 0, 0], "direction": [-1, 0, 1],
                                                                     "pitch": 0}]})
    assert r.status_code == 422 and r.json()["values"]["condition"] == "pitches"
    r = client.post("/api/decompose", json={**w, "rule": "DEC2", "axes": [{"direction": [0, 0, 1]}, {"direction": [1,
                                                                                                                   0,
                                                                                                                   0]}]})
    assert r.status_code == 422 and "pure moment" in r.json()["detail"]
    assert client.post("/api/decompose", json={**w, "rule": "nope", "axes": []}).status_code == 422
    r = client.post("/api/decompose", json={**w, "rule": "DEC1", "axes": [{"direction": [0, 0, 0]}, {"direction": [1,
                                                                                                                   0,
                                                                                                                   0]}]})
    assert r.status_code == 422 and "zero vector" in r.json()["detail"]


def test_recordings(client):
    r = client.get("/api/recordings/bundled/BDS00001", params={"step": 10})
    assert r.status_code == 200
    b = r.json()
    assert b["n"] == 6000 and len(b["cop"]) == 600 and b["max_difference"] < 1e-6
    assert client.get("/api/recordings/bundled/nope").status_code == 422
    csv = b"Fx,Fy,Fz,Mx,My,Mz\n0,0,100,1,-2,0\n0,0,200,2,-4,0\n"
    r = client.post("/api/recordings/cop", files={"file": ("trial.csv", csv, "text/csv")})
    assert r.status_code == 200 and np.allclose(r.json()["cop"], [[0.02, 0.01], [0.02, 0.01]])
    r = client.post("/api/recordings/cop", files={"file": ("bad.csv", b"Fx,Fy\n1,2\n", "text/csv")})
    assert r.status_code == 422 and "no column for Fz" in r.json()["detail"]
    r = client.post("/api/recordings/cop", files={"file": ("b.bin", b"\xff\xfe\x00\x01", "application/octet-stream")})
    assert r.status_code == 422 and "not a text file" in r.json()["detail"]
    assert client.post("/api/recordings/cop").status_code == 422


@pytest.mark.filterwarnings("ignore:overflow:RuntimeWarning")
def test_overflowing_input_is_422_not_null(client):
    # huge but representable: the right answer (the ZMP does not change when a wrench is scaled;
    # eq. 15 gives (−m_y/f_z, m_x/f_z) = (−1, 1)), never "parallel to the ground"
    r = client.post("/api/zmp", json={"force": [1e300, 0, 1e300], "moment": [1e300, 1e300, 0]})
    assert r.status_code == 200, r.text
    assert np.allclose(r.json()["zmp"], [-1, 1, 0]) and np.allclose(r.json()["explicit_zmp"], [-1, 1, 0])
    r = client.post("/api/screw", json={"force": [1e200, 1e200, 1e200], "moment": [1e200, -1e200, 1e200]})
    assert r.status_code == 200 and r.json()["pitch"] == pytest.approx(1 / 3)
    # intermediates beyond 1.8e308: a 422 that says so
    r = client.post("/api/zmp", json={"force": [1e308, 1e308, 1e308], "moment": [1, -1, 1]})
    assert r.status_code == 422 and "overflow" in r.json()["detail"]
    r = client.post("/api/zmp", json={"force": [0, 0, 1], "moment": [1e308, 1e308, 0]})
    assert r.status_code in (200, 422)
    r = client.post("/api/zmp/sensor", json={"force": [1e308, 0, 1], "moment": [0, 1e308, 0], "dz": 10})
    assert r.status_code == 422 and "overflow" in r.json()["detail"]
    # in the batch, null means "nobody on the sensor" (|Fz| <= 1 N), never an overflow
    r = client.post("/api/zmp/sensor/batch", json={"forces": [[0, 0, 500], [0, 0, 0.5], [1e308, 0, 2]],
                                                   "moments": [[10, 0, 0], [0, 0, 0], [0, 0, 0]], "dz": 10})
    assert r.status_code == 422 and "sample 2" in r.json()["detail"] and "overflow" in r.json()["detail"]
    r = client.post("/api/zmp/sensor/batch", json={"forces": [[0, 0, 500], [0, 0, 0.5]],
                                                   "moments": [[10, 0, 0], [0, 0, 0]]})
    assert r.status_code == 200 and r.json()["cop"] == [[0.0, 0.02, 0.0], [None, None, None]]


#: Routes that run on the event loop on purpose: bounded, sub-millisecond numpy work with no I/O
#: (a thread-pool hop costs more than the work; see the comment on ``POST /api/zmp``).
EVENT_LOOP_ROUTES = {"/api/zmp"}


def test_routes_are_plain_def_so_they_run_in_the_thread_pool():
    """A numpy route declared ``async def`` runs on the event loop and stalls every other request
    (and the scene websockets) while it computes: only the listed sub-millisecond routes may."""
    import inspect

    from app.routes import geometry, models

    for router in (geometry.router, models.router):
        for route in router.routes:
            if route.path in EVENT_LOOP_ROUTES:
                continue
            if inspect.iscoroutinefunction(route.endpoint):
                # a heavy route: it only awaits its computation in a worker process (app.heavy)
                assert "run_heavy(" in inspect.getsource(route.endpoint), route.path
                continue

