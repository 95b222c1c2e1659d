"""Modules in the API: the module types of GET /api/elements and POST /api/modules/inner, the
inner graph of an instance with the whole model's causality mapped back onto it."""

from __future__ import annotations

import copy
import json

import pytest
from api_helpers import assert_problem

import bondstudio as bs
from bondstudio.core.diagnostics import ModelError
from bondstudio.elements import modules as mechanics
from bondstudio.elements.types import element_type
from bondstudio.settings import REPO_ROOT


def finger() -> dict:
    return json.loads((REPO_ROOT / "models" / "two_link_finger.json").read_text())


def inner(client, model: dict, element: str, **extra):
    return client.post("/api/modules/inner", json={"model": model, "element": element, **extra})


# -- the module types in the element library ---------------------------------------------------


def test_elements_list_the_module_types_after_the_primitives(client):
    types = client.get("/api/elements").json()
    names = [t["type"] for t in types]
    assert names[-2:] == ["RigidBody", "CompliantJoint"]
    assert all(t["category"] != "module" for t in types[:-2])
    body = next(t for t in types if t["type"] == "RigidBody")
    assert body["category"] == "module" and body["causality"] == "module"
    assert body["ports"] == ["omega", "com"]
    assert [(p["name"], p["dimension"]) for p in body["module_ports"]] == [("omega", 3), ("com", 3)]
    assert body["points"]["dimension"] == 3 and body["points"]["unit"] == "m"
    # a new body gets two points along its x axis
    points = body["points"]["default"]
    assert len(points) == 2
    (a, b) = points.values()
    assert a[1:] == [0, 0] and b[1:] == [0, 0] and a[0] < 0 < b[0]
    params = {p["name"]: p for p in body["parameters"]}
    assert list(params) == ["mass", "inertia", "position", "angle", "velocity", "angular_velocity", "gravity"]
    assert {n: p["unit"] for n, p in params.items()} == {
        "mass": "kg",
        "inertia": "kg m^2",
        "position": "m",
        "angle": "rad",
        "velocity": "m/s",
        "angular_velocity": "rad/s",
        "gravity": "m/s^2",
    }
    assert params["mass"]["required"] and params["inertia"]["required"] and not params["gravity"]["required"]
    assert params["inertia"]["dimension"] == 3 and len(params["inertia"]["default"]) == 3
    assert params["gravity"]["default"] is None  # no gravity unless asked for
    assert all(p["description"] for p in params.values())

    joint = next(t for t in types if t["type"] == "CompliantJoint")
    assert [(p["name"], p["dimension"]) for p in joint["module_ports"]] == [("a", 3), ("b", 3), ("wa", 3), ("wb", 3)]
    assert joint["points"] is None
    jp = {p["name"]: p for p in joint["parameters"]}
    assert set(jp) == {
        "stiffness",
        "damping",
        "rotational_damping",
        "torque",
        "angle",
        "angle_min",
        "angle_max",
        "stop_stiffness",
        "stop_damping",
        "stop_model",
        "restitution",
    }
    assert jp["angle_min"]["default"] is None and jp["angle_max"]["default"] is None  # no stop unless asked for
    assert jp["stiffness"]["unit"] == "N/m" and jp["stiffness"]["default"] == 1e4
    assert jp["torque"]["kind"] == "law" and jp["rotational_damping"]["unit"] == "N m s/rad"


def test_a_module_type_is_not_a_primitive_element():
    assert element_type("RigidBody") is None and element_type("CompliantJoint") is None
    assert mechanics.module_type("RigidBody") is mechanics.RIGID_BODY
    assert mechanics.module_type("I") is None


def _body(parameters: dict, points: dict | None = None) -> dict:
    return {
        "id": "B",
        "type": "RigidBody",
        "parameters": parameters,
        "points": points if points is not None else mechanics.RIGID_BODY.points.default,
    }


def test_the_builders_check_an_instance_against_the_same_table():
    spec = mechanics.RIGID_BODY
    given = {p.name: p.default for p in spec.parameters if p.default is not None} | {"gravity": [0, -9.81, 0]}
    sub = mechanics.rigid_body(_body(given))  # every parameter the table lists is taken
    assert list(sub.ports) == ["P1", "P2", "omega", "com"]  # the points' ports first
    assert sub.parameters["Ix"].value == spec.parameter("inertia").default[0]
    with pytest.raises(ModelError) as info:
        mechanics.rigid_body(_body({**given, "colour": 1}))
    (d,) = info.value.diagnostics
    assert d.code == "unknown-parameter" and d.field == "parameters.colour"
    assert all(p.name in d.message for p in spec.parameters)  # the message lists the table
    with pytest.raises(ModelError) as info:
        mechanics.rigid_body(_body({"mass": 1.0}))
    assert info.value.diagnostics[0].code == "missing-parameter" and "inertia" in info.value.diagnostics[0].message
    # a default of the table is what the engine uses when the instance leaves it out
    joint = mechanics.compliant_joint({"id": "J", "type": "CompliantJoint"})
    assert joint.parameters["Kx"].value == mechanics.COMPLIANT_JOINT.parameter("stiffness").default
    with pytest.raises(ModelError) as info:
        mechanics.rigid_body(_body(given, points={"omega": [0, 0, 0]}))
    assert info.value.diagnostics[0].field == "points.omega"


def test_a_body_dropped_with_the_defaults_and_driven_at_a_port_is_integrally_causal(client):
    # What the editor makes: a RigidBody with the library's defaults and points, an Se bonded
    # to its first port with the port's dimension.
    types = {t["type"]: t for t in client.get("/api/elements").json()}
    body = types["RigidBody"]
    params = {p["name"]: p["default"] for p in body["parameters"] if p["default"] is not None}
    first = next(iter(body["points"]["default"]))
    doc = {
        "format": "bondstudio-model",
        "version": 2,
        "name": "pushed body",
        "elements": [
            {"id": "Se1", "type": "Se", "parameters": {"effort": 0.0}},
            {"id": "RigidBody1", "type": "RigidBody", "parameters": params, "points": body["points"]["default"]},
        ],
        "bonds": [{"id": "b1", "from": "Se1", "to": "RigidBody1", "to_port": first, "dimension": 3}],
    }
    r = client.post("/api/analyze", json={"model": doc})
    assert r.status_code == 200, r.text
    assert r.json()["ok"] and r.json()["causality"]["b1"] == "to"


# -- the inner graph of an instance ------------------------------------------------------------


def test_inner_graph_of_a_rigid_body_with_its_ports_and_causality(client):
    model = finger()
    r = inner(client, model, "link1")
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["element"] == "link1" and body["path"] == ["link1"] and body["type"] == "RigidBody"
    assert body["prefix"] == "link1__"
    sub = mechanics.rigid_body(next(e for e in model["elements"] if e["id"] == "link1"))
    assert [e["id"] for e in body["elements"]] == [e.id for e in sub.elements]
    assert {b["id"]: b["dimension"] for b in body["bonds"]} == {b.id: b.dimension for b in sub.bonds}
    assert body["ports"] == [
        {"name": "O1", "element": "P_O1", "port": None, "dimension": 3, "bonds": ["c1"]},
        {"name": "O2", "element": "P_O2", "port": None, "dimension": 3, "bonds": ["c3"]},
        {"name": "omega", "element": "w", "port": None, "dimension": 3, "bonds": ["c2", "c4"]},
        {"name": "com", "element": "vC", "port": None, "dimension": 3, "bonds": []},
    ]
    assert body["parameters"]["m"]["value"] == "m1" and body["parameters"]["m"]["unit"] == "kg"
    assert body["parameters"]["O2_x"]["value"] == "L1/2"
    # every inner bond has the stroke of its components in the whole model's analysis
    flat = bs.analyze(bs.parse_document(model)).causality
    assert body["analysed"] is True
    assert set(body["causality"]) == {b.id for b in sub.bonds}
    for bond_id, stroke in body["causality"].items():
        assert stroke == flat[f"link1__{bond_id}"]
        if next(b for b in sub.bonds if b.id == bond_id).dimension == 3:
            assert {flat[f"link1__{bond_id}_{c}"] for c in "xyz"} == {stroke}
    assert body["causality"]["bM"] == "to"  # I: [m] in integral causality: the stroke at the I
    assert body["storage"] == {"M": "integral", "Jx": "integral", "Jy": "integral", "Jz": "integral"}
    assert body["diagnostics"] == []


def test_inner_graph_of_a_joint_maps_a_port_to_a_two_port(client):
    body = inner(client, finger(), "j2").json()
    ports = {p["name"]: p for p in body["ports"]}
    assert ports["wb"] == {"name": "wb", "element": "projB", "port": "p1", "dimension": 3, "bonds": ["c6"]}
    assert ports["a"]["bonds"] == ["c3"] and ports["a"]["element"] == "X"
    assert body["causality"]["bT"] == "to"  # from the torque source: the stroke away from it
    assert body["parameters"]["Kx"]["value"] == "K"


def test_inner_causality_follows_the_outer_graph(client):
    # Without the compliant joints the bodies' translational inertias take derivative causality:
    # the inner view says so, for M and for the diagnostics that name it.
    model = finger()
    model["elements"] = [e for e in model["elements"] if e["id"] not in ("j1", "j2", "ground_w")]
    model["bonds"] = [
        {"id": "g1", "from": "ground_v", "to": "link1", "to_port": "O1", "dimension": 3},
        {"id": "c3", "from": "link1", "from_port": "O2", "to": "link2", "to_port": "O2", "dimension": 3},
        {"id": "c7", "from": "tip", "to": "link2", "to_port": "O3", "dimension": 3},
    ]
    model["outputs"], model["plots"], model["observers"] = {}, [], []
    model.pop("scene", None)
    body = inner(client, model, "link2").json()
    assert body["storage"]["M"] == "derivative" and body["storage"]["Jz"] == "integral"
    named = [d for d in body["diagnostics"] if d["code"] == "derivative-causality"]
    assert named and all("M" in d["elements"] for d in named)
    assert all(not e.startswith("link") for d in body["diagnostics"] for e in d["elements"])
    assert body["causality"]["bM"] == "from"  # derivative: the stroke at the junction's end


def test_inner_graph_of_a_user_submodel_and_of_one_nested_in_it(client):
    cell = {
        "description": "a mass on a spring",
        "parameters": {"m": {"value": 1.0, "unit": "kg"}, "k": {"value": 4.0}},
        "elements": [
            {"id": "v", "type": "1"},
            {"id": "M", "type": "I", "parameters": {"inertance": "m"}},
            {"id": "K", "type": "C", "parameters": {"stiffness": "k"}},
        ],
        "bonds": [{"id": "b1", "from": "v", "to": "M"}, {"id": "b2", "from": "v", "to": "K"}],
        "ports": {"p": {"element": "v"}},
    }
    pair = {
        "elements": [
            {"id": "left", "type": "module", "module": "cell"},
            {"id": "right", "type": "module", "module": "cell"},
            {"id": "link", "type": "0"},
        ],
        "bonds": [
            {"id": "l", "from": "link", "to": "left", "to_port": "p"},
            {"id": "r", "from": "link", "to": "right", "to_port": "p"},
        ],
        "ports": {"drive": {"element": "link"}},
    }
    model = {
        "format": "bondstudio-model",
        "version": 2,
        "name": "two cells",
        "modules": {"cell": cell, "pair": pair},
        "elements": [
            {"id": "F", "type": "Se", "parameters": {"effort": "sin(t)"}},
            {"id": "P", "type": "module", "module": "pair"},
        ],
        "bonds": [{"id": "d", "from": "F", "to": "P", "to_port": "drive"}],
    }
    outer = inner(client, model, "P").json()
    assert outer["type"] == "module" and outer["module"] == "pair" and outer["prefix"] == "P__"
    assert outer["ports"] == [{"name": "drive", "element": "link", "port": None, "dimension": 1, "bonds": ["d"]}]
    flat = bs.analyze(bs.parse_document(model)).causality
    assert outer["causality"] == {"l": flat["P__l"], "r": flat["P__r"]}
    nested = inner(client, model, "P", path=["right"]).json()
    assert nested["element"] == "right" and nested["path"] == ["P", "right"] and nested["prefix"] == "P__right__"
    assert nested["ports"][0]["bonds"] == ["r"]  # the bond of the enclosing module at its port
    assert nested["causality"] == {"b1": flat["P__right__b1"], "b2": flat["P__right__b2"]}
    assert nested["parameters"]["k"]["value"] == 4.0
    assert_problem(
        inner(client, model, "P", path=["nope"]), 422, field="path[0]", code="unknown-element", element="nope"
    )


def test_inner_graph_is_given_when_the_rest_of_the_model_is_broken(client):
    model = finger()
    model["bonds"].append({"id": "loose", "from": "tip", "to": "ghost"})
    body = inner(client, model, "link1")
    assert body.status_code == 200
    assert body.json()["analysed"] is False and body.json()["causality"] == {}
    assert [p["name"] for p in body.json()["ports"]] == ["O1", "O2", "omega", "com"]


@pytest.mark.parametrize(
    "change, element, field, code",
    [
        (lambda m: None, "nope", "element", "unknown-element"),
        (lambda m: None, "tip", "element", "not-a-module"),
        (
            lambda m: m["elements"][3]["parameters"].pop("mass"),
            "link1",
            "model.elements[3].parameters",
            "missing-parameter",
        ),
        (
            lambda m: m["elements"][3]["parameters"].update(colour=1),
            "link1",
            "model.elements[3].parameters.colour",
            "unknown-parameter",
        ),
    ],
)
def test_errors_name_the_element(client, change, element, field, code):
    model = finger()
    change(model)
    p = assert_problem(inner(client, model, element), 422, field=field, code=code, element=element)
    assert element in p["message"] and p["hint"]


def test_unknown_submodel_and_bad_requests_are_named(client):
    model = copy.deepcopy(finger())
    model["elements"].append({"id": "U", "type": "module", "module": "missing"})
    assert_problem(inner(client, model, "U"), 422, code="unknown-module", element="U")
    assert_problem(client.post("/api/modules/inner", json={"model": finger()}), 422, field="element")
    assert_problem(inner(client, finger(), "not an id"), 422, field="element")
