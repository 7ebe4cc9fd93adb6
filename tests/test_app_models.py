"""REST routes of the biped models: listing, description, ZMP, dynamics, statics, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from screwzmp.models import load_biped


def test_list_models(client):
    r = client.get("/api/models")
    assert r.status_code == 200
    models = {m["name"]: m for m in r.json()["models"]}
    assert {"vukobratovic14", "vukobratovic20"} <= set(models)
    assert models["vukobratovic14"]["total_mass"] == pytest.approx(70.53)
    assert models["vukobratovic20"]["n"] == 20


def test_describe_a_model(client):
    d = client.get("/api/models/vukobratovic14").json()
    assert d["n"] == 14 and d["sole"]["length"] == 0.24
    j = {x["name"]: x for x in d["joints"]}
    assert j["q3"]["position_reference"][2] == pytest.approx(0.1002)
    assert j["q4"]["position_reference"][2] == pytest.approx(0.5202)
    assert j["q5"]["position_reference"][2] == pytest.approx(0.9602)
    assert j["q6"]["parent_link"] == "link5" and j["q1"]["parent_link"] == "ground"
    assert j["q1"]["powered"] is False and j["q3"]["powered"] is True
    assert d["links"][9]["mass"] == 30.85 and d["links"][9]["inertia"] == [0.1514, 0.137, 0.0283]
    assert d["ms"][1] == [1, 2, 3, 4, 5, 9, 10, 11, 12]


def test_urdf_text(client):
    r = client.get("/api/models/vukobratovic20/urdf")
    assert r.status_code == 200 and r.text.startswith("<?xml")
    assert '<joint name="q15" type="revolute">' in r.text


def test_zmp_of_a_state_matches_the_library(client):
    b = load_biped("vukobratovic14")
    rng = np.random.default_rng(5)
    q, v, a = rng.uniform(-0.3, 0.3, 14), rng.normal(0, 0.5, 14), rng.normal(0, 0.5, 14)
    body = {"q": q.tolist(), "v": v.tolist(), "a": a.tolist(), "support": {"mode": "single"}}
    r = client.post("/api/models/vukobratovic14/zmp", json=body)
    assert r.status_code == 200, r.text
    d = r.json()
    ref = b.zmp(q, v, a)
    assert np.allclose(d["zmp"], ref.zmp, atol=1e-12)
    assert np.allclose(d["ground_wrench"]["force"], ref.ground_wrench.force)
    assert d["inside"] == ref.inside and d["margin"] == pytest.approx(ref.margin)
    assert set(d) >= {"zmp", "ground_wrench", "cop", "support", "margin", "inside", "unbalanced_moment"}


def test_standing_in_double_support_and_a_push(client):
    q = [0.0] * 14
    d = client.post("/api/models/vukobratovic14/zmp", json={"q": q, "support": {"mode": "double"}}).json()
    assert d["inside"] is True and d["cop"] == pytest.approx(d["zmp"]) and d["unbalanced_moment"] == 0
    push = {"link": "link10", "force": [200.0, 0, 0], "point": [0, 0.135, 1.45]}
    d = client.post("/api/models/vukobratovic14/zmp",
                    json={"q": q, "external": [push], "support": {"mode": "double"}}).json()
    assert d["inside"] is False and d["izmp"] is True
    assert d["cop"][0] == pytest.approx(0.18) and d["margin"] < 0
    assert d["unbalanced_moment"] == pytest.approx(d["normal_force"] * (d["zmp"][0] - 0.18))
    d = client.post("/api/models/vukobratovic14/zmp",
                    json={"q": q, "support": {"mode": "double", "swing_sole": [0.5, 0.3, 0.2]}}).json()
    assert d["support"]["mode"] == "double" and len(d["support"]["vertices"]) >= 4


def test_trajectory_dynamics_static(client):
    Q = np.zeros((3, 20))
    Q[1, 14] = 0.2
    r = client.post("/api/models/vukobratovic20/zmp/trajectory", json={"q": Q.tolist()})
    assert r.status_code == 200, r.text
    d = r.json()
    assert len(d["zmp"]) == 3 and d["valid"] == [True, True, True]
    r = client.post("/api/models/vukobratovic20/zmp/trajectory",
                    json={"q": Q.tolist(), "support": {"mode": "double", "swing_sole": [0.0, 0.27, 0.0]}})
    assert r.status_code == 200 and r.json()["inside"] == [True, True, True]
    assert r.json()["support"]["mode"] == "double"
    r = client.post("/api/models/vukobratovic20/zmp/trajectory", json={"q": Q.tolist(), "support": {"mode": "double"}})
    assert r.status_code == 422 and "swing sole" in r.json()["detail"]
    r = client.post("/api/models/vukobratovic20/dynamics", json={"q": [0.0] * 20})
    d = r.json()
    assert len(d["P"]) == 20 and len(d["H"]) == 20 and d["unpowered_torques"][0] == pytest.approx(93.4064055)
    r = client.post("/api/models/vukobratovic14/static", json={"q": [0.0] * 14, "support": {"mode": "double"}})
    assert r.json()["inside"] is True


@pytest.mark.parametrize(
    "url, body, fragment",
    [
        ("/api/models/vukobratovic14/zmp", {"q": [0.0] * 13}, "14 numbers"),
        ("/api/models/vukobratovic20/zmp", {"q": [0.0] * 20, "v": [0.0] * 19}, "20 numbers"),
        ("/api/models/vukobratovic14/zmp", {"q": [0.0] * 13 + ["NaN"]}, "finite"),
        ("/api/models/asimo/zmp", {"q": [0.0] * 14}, "no biped model"),
        ("/api/models/vukobratovic14/zmp",
         {"q": [0.0] * 14, "external": [{"link": "tail", "force": [1, 0, 0]}]}, "no link"),
        ("/api/models/vukobratovic14/zmp", {"q": [0.0] * 14, "support": {"mode": "triple"}}, "support"),
        ("/api/models/vukobratovic14/zmp", {"q": [0.0] * 13 + [0.8] , "support": {"mode": "double"}}, None),
        ("/api/models/vukobratovic14/zmp", {"q": [0.0] * 14, "speed": 3}, "extra"),
        ("/api/models/vukobratovic14/zmp/trajectory", {"q": [[0.0] * 14, [0.0] * 13]}, "every row"),
        ("/api/models/vukobratovic14/dynamics", {"q": [0.0] * 15}, "14 numbers"),
    ],
)
def test_bad_input_is_422_with_a_message(client, url, body, fragment):
    r = client.post(url, json=body) if "NaN" not in str(body) else client.post(
        url, content=str(body).replace("'NaN'", "NaN").replace("'", '"'),
        headers={"content-type": "application/json"})
    if fragment is None:  # a valid request (a bent swing elbow keeps both feet down)
        assert r.status_code == 200
        return
    assert r.status_code == 422, r.text
    assert fragment.lower() in r.json()["detail"].lower()


def test_unknown_model_get_is_422(client):
    r = client.get("/api/models/asimo")
    assert r.status_code == 422 and "known models" in r.json()["detail"]


def test_ground_pulls_is_422(client):
    q = [0.0] * 14
    q[3] = 1.0
    a = [0.0] * 14
    a[3] = 400.0
    r = client.post("/api/models/vukobratovic14/zmp", json={"q": q, "a": a})
    assert r.status_code == 422 and "pull" in r.json()["detail"]


def test_humanoids_are_listed(client):
    models = {m["name"]: m for m in client.get("/api/models").json()["models"]}
    assert models["talos"]["kind"] == "humanoid" and models["g1"]["kind"] == "humanoid"
    assert models["vukobratovic14"]["kind"] == "biped"
    assert models["talos"]["total_mass"] == pytest.approx(90.27, abs=0.01)
    assert "leg_left_4_joint" in models["talos"]["joint_names"]
    d = client.get("/api/models/talos").json()
    assert d["reference"]["name"] == "half_sitting" and len(d["soles"]["left"]["patch"]) >= 4
    assert client.get("/api/models/g1/urdf").text.lstrip().startswith("<")


def test_humanoid_zmp_by_joint_name(client):
    from screwzmp.humanoids import load_humanoid
    from screwzmp.humanoids.postures import lean

    h = load_humanoid("talos")
    q = lean(h, 0.08)
    joints = {n: float(q[h._jq[n]]) for n in h.joint_names}
    rpy = __import__("pinocchio").rpy.matrixToRpy(
        __import__("pinocchio").Quaternion(q[3:7]).matrix()).tolist()
    body = {"joints": joints, "base": {"position": q[:3].tolist(), "rpy": rpy}}
    r = client.post("/api/models/talos/zmp", json=body)
    assert r.status_code == 200, r.text
    d = r.json()
    ref = h.zmp(q)
    np.testing.assert_allclose(d["zmp"], ref.zmp, atol=1e-9)
    np.testing.assert_allclose(d["ground_wrench"]["moment"], d["ground_wrench_centroidal"]["moment"], atol=1e-8)
    assert d["support"]["mode"] == "double" and d["inside"] is True and d["margin"] > 0
    # on one foot (the right one lifted) with a push: single support, an IZMP
    body = {"joints": {"leg_right_3_joint": -0.9, "leg_right_4_joint": 1.4},
            "pushes": [{"link": "torso_2_link", "force": [0, -80, 0], "point": [0, 0, 1.3]}]}
    d = client.post("/api/models/talos/zmp", json=body).json()
    assert d["support"]["mode"] == "single" and d["soles_on_ground"] == {"left": True, "right": False}
    assert d["izmp"] is True and d["unbalanced_moment"] > 0
    assert set(d["joint_torques"]) == set(h.joint_names)


@pytest.mark.parametrize("body, needle", [
    ({"joints": {"knee": 1.0}}, "no joint 'knee'"),
    ({"joints": {"leg_left_4_joint": 9.0}}, "outside the joint's range"),
    ({"joints": {}, "base": {"position": [0, 0, 2.0]}}, "no sole"),
    ({"joints": {}, "contact": "left", "base": {"position": [0, 0, 1.2]}}, "off the ground"),
    ({"q": [0.0] * 14}, "humanoid"),
])
def test_humanoid_bad_state_is_422(client, body, needle):
    r = client.post("/api/models/talos/zmp", json=body)
    assert r.status_code == 422, r.text
    assert needle in r.json()["detail"]


def test_biped_given_joint_names_is_422(client):
    r = client.post("/api/models/vukobratovic14/zmp", json={"joints": {"q3": 0.1}})
    assert r.status_code == 422 and "seed biped" in r.json()["detail"]


def test_describe_biped_is_plain_data():
    import json

    from app.routes.models import describe_biped

    d = describe_biped(load_biped("vukobratovic20"))
    json.dumps(d)
    assert d["joints"][6]["axis_as_printed"] == [1.0, 0.0, 0.0]
    assert d["joints"][14]["role"] == "trunk_sagittal"
