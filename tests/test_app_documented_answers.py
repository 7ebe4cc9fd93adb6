"""The answers documented in /docs (app/schemas.py's ``…Out`` models) are what the routes answer:
each main route's OpenAPI 200 response names its model, and a real answer validates against it
(the routes answer with their own JSON, which FastAPI does not re-validate: this test does)."""

import json

import pytest

from app import schemas
from app.jobs import Job
from app.routes.stability import analyse_task

DOCUMENTED = {
    ("post", "/api/screw"): "ScrewOut",
    ("post", "/api/zmp"): "ZmpOut",
    ("post", "/api/zmp/contacts"): "ContactsZmpOut",
    ("post", "/api/zmp/double-support"): "PointZmpOut",
    ("post", "/api/zmp/sensor"): "SensorCopOut",
    ("post", "/api/zmp/three-sensors"): "ThreeSensorsOut",
    ("post", "/api/decompose"): "DecomposeOut",
    ("get", "/api/models"): "ModelsOut",
    ("get", "/api/models/{name}"): "ModelOut",
    ("post", "/api/models/{name}/zmp"): "ModelZmpOut",
    ("post", "/api/models/{name}/dynamics"): "DynamicsOut",
    ("post", "/api/models/{name}/static"): "StaticOut",
    ("post", "/api/synthesis"): "SynthesisOut",
    ("post", "/api/control/simulate"): "SimulateOut",
    ("post", "/api/stability/analyse"): "AnalyseOut",
    ("get", "/api/jobs/{job_id}"): "JobOut",
    ("post", "/api/widgets/{name}"): "WidgetOut",
    ("post", "/api/lessons/{slug}/exercises/{exercise}/check"): "CheckOut",
}


@pytest.fixture(scope="module")
def spec(client):
    return client.get("/openapi.json").json()


@pytest.mark.parametrize(("method", "path"), sorted(DOCUMENTED), ids=lambda x: str(x))
def test_openapi_names_the_answer_model(spec, method, path):
    content = spec["paths"][path][method]["responses"]["200"]["content"]["application/json"]
    assert content["schema"] == {"$ref": f"#/components/schemas/{DOCUMENTED[method, path]}"}


def _ok(client, method, path, model, **kw):
    r = getattr(client, method)(path, **kw)
    assert r.status_code == 200, r.text[:300]
    return getattr(schemas, model).model_validate(r.json())


def test_geometry_answers_match_their_models(client):
    _ok(client, "post", "/api/screw", "ScrewOut", json={"force": [0, 0, 35], "moment": [0, 0, -2.4]})
    pure = _ok(client, "post", "/api/screw", "ScrewOut", json={"force": [0, 0, 0], "moment": [0, 3, 4]})
    assert pure.pitch is None and pure.pure_moment
    body = {"contacts": [{"point": [0, 0.1, 0], "force": [0, 0, 100]},
                         {"point": [0.2, -0.1, 0], "force": [0, 0, 300], "moment": [0, 0, 1]}]}
    _ok(client, "post", "/api/zmp/contacts", "ContactsZmpOut", json=body)
    _ok(client, "post", "/api/zmp/double-support", "PointZmpOut",
        json={"right": {"point": [0, 0.1, 0], "force": [0, 0, 100]},
              "left": {"point": [0.2, -0.1, 0], "force": [0, 0, 300]}})
    _ok(client, "post", "/api/zmp/sensor", "SensorCopOut",
        json={"force": [10, 0, 500], "moment": [5, -20, 0], "dz": 0.04})
    _ok(client, "post", "/api/zmp/three-sensors", "ThreeSensorsOut", json={"R_A": 100, "R_B": 200, "R_C": 300})


def test_model_answers_match_their_models(client):
    listed = _ok(client, "get", "/api/models", "ModelsOut")
    assert {"biped", "humanoid"} <= {m.kind for m in listed.models}
    one = _ok(client, "get", "/api/models/vukobratovic14", "ModelOut")
    assert one.name == "vukobratovic14" and len(one.joint_names) == 14
    dyn = _ok(client, "post", "/api/models/vukobratovic20/dynamics", "DynamicsOut", json={"q": [0.0] * 20})
    assert len(dyn.P) == 20 and len(dyn.H) == 20
    _ok(client, "post", "/api/models/vukobratovic14/static", "StaticOut",
        json={"q": [0.0] * 14, "support": {"mode": "double"}})


def test_widget_answers_match_their_model(client):
    out = _ok(client, "post", "/api/widgets/wrench", "WidgetOut", json={"values": {}, "seq": 3})
    assert out.widget == "wrench" and out.seq == 3 and out.error is None


def test_job_and_analysis_answers_match_their_models():
    schemas.JobOut.model_validate(Job("doc-job").snapshot())
    body = schemas.AnalyseIn.model_validate({"laws": [1], "samples": 0})
    report = schemas.AnalyseOut.model_validate(json.loads(analyse_task(body)))
    assert [law["law"] for law in report.laws] == [1]
