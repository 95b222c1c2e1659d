"""The model document: version 1 schema, ordered migrations (tested on a version 0 fixture),
loading from text and files, and the exported JSON Schema."""

from __future__ import annotations

import json

import jsonschema_rs
import numpy as np
import pytest
from engine_helpers import FIXTURES, MODELS, bond, el, model, paper_data, rc

import bondstudio as bs
from bondstudio.model import FORMAT, VERSION, json_schema, parse_document
from bondstudio.model.migrations import MIGRATIONS, migrate

V0 = FIXTURES / "model_v0_rc.json"


def codes(exc: bs.ModelError) -> list[str]:
    return [d.code for d in exc.diagnostics]


# --------------------------------------------------------------------------------------------
# Migrations


def test_one_migration_per_version_step():
    assert VERSION >= 1 and len(MIGRATIONS) == VERSION


def test_v0_to_v1_step_on_the_v0_fixture():
    old = json.loads(V0.read_text())
    assert "version" not in old and "format" not in old
    new = MIGRATIONS[0](json.loads(V0.read_text()))
    assert new["format"] == FORMAT and new["version"] == 1
    assert new["parameters"]["R"] == {"value": 2.0}
    assert new["parameters"]["C"] == {"value": 0.5, "unit": "F"}  # already a dict: kept
    assert [(b["id"], b["from"], b["to"]) for b in new["bonds"]] == [
        ("b1", "E", "J"),
        ("b2", "J", "R1"),
        ("b3", "J", "C1"),
    ]
    assert all("source" not in b and "target" not in b for b in new["bonds"])
    assert new["layout"] == old["layout"] and new["elements"] == old["elements"]


@pytest.mark.parametrize(
    "field, value",
    [("bonds", None), ("bonds", "b1"), ("bonds", [None, 3]), ("parameters", None), ("parameters", [1, 2])],
)
def test_a_v0_document_of_the_wrong_shape_is_a_model_error_naming_the_field(field, value):
    """A document with no version is read as version 0; its bonds or parameters of another shape
    than a list or a map are left for validation to name (they crashed the v0 step: a 500)."""
    old = json.loads(V0.read_text())
    old[field] = value
    with pytest.raises(bs.ModelError) as caught:
        parse_document(old)
    assert any((d.field or "").startswith(field) for d in caught.value.diagnostics), caught.value.diagnostics


def test_v0_fixture_migrates_through_every_step_to_the_current_version():
    old = json.loads(V0.read_text())
    new = migrate(old)
    assert new["format"] == FORMAT and new["version"] == VERSION
    assert [(b["id"], b["from"], b["to"]) for b in new["bonds"]] == [
        ("b1", "E", "J"),
        ("b2", "J", "R1"),
        ("b3", "J", "C1"),
    ]
    assert old == json.loads(V0.read_text()), "the input is not changed"
    data = json.loads(V0.read_text())
    for n, step in enumerate(MIGRATIONS):  # each step takes version n to n + 1
        assert data.get("version", 0) == n
        data = step(data)
        assert data["version"] == n + 1
        assert step.__doc__, f"migration {n} -> {n + 1} says what it changes"
    assert data == new


def test_v0_fixture_loads_and_simulates_like_its_v1_equivalent():
    doc = bs.load_document(V0)
    assert doc.version == VERSION and doc.parameters["R"].value == 2.0
    assert doc.bonds[0].from_ == "E" and doc.bonds[0].to == "J"
    r_old = bs.simulate(doc, t_end=2.0, points=21, rtol=1e-10, atol=1e-12)
    r_new = bs.simulate(rc(R=2.0, C=0.5, q0=1.0), t_end=2.0, points=21, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r_old["C1.q"], r_new["C1.q"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(r_old["vC"], r_old["C1.q"] / 0.5, rtol=1e-12)


def test_current_documents_pass_through_migration_unchanged():
    data = bs.parse_document(paper_data("string_tube_unlike")).to_json_dict()
    assert data["version"] == VERSION
    assert migrate(data) == data


def test_newer_and_malformed_versions_and_foreign_formats_are_refused():
    data = paper_data("string_tube_unlike")
    for version, code in (
        (VERSION + 1, "newer-version"),
        (-1, "bad-version"),
        ("1", "bad-version"),
        (True, "bad-version"),
    ):
        with pytest.raises(bs.ModelError) as info:
            bs.parse_document({**data, "version": version})
        assert codes(info.value) == [code]
        assert info.value.diagnostics[0].field == "version"
    with pytest.raises(bs.ModelError) as info:
        bs.parse_document({**data, "format": "some-other-format"})
    assert codes(info.value) == ["bad-format"]
    assert "some-other-format" in str(info.value)


# --------------------------------------------------------------------------------------------
# Schema v1 via pydantic


def test_round_trip_keeps_from_spelled_as_in_the_file():
    data = paper_data("string_tube_unlike")
    doc = bs.parse_document(data)
    out = doc.to_json_dict()
    assert {k: out["bonds"][0][k] for k in ("id", "from", "to")} == {"id": "b1", "from": "tauA", "to": "wA"}
    assert "from_" not in out["bonds"][0]
    assert bs.parse_document(out) == doc
    assert bs.parse_document(json.dumps(data)) == doc
    assert bs.parse_document(json.dumps(data).encode()) == doc


def test_every_library_model_is_a_valid_v1_document():
    files = sorted(MODELS.glob("*.json"))
    assert len(files) >= 4
    for path in files:
        doc = bs.load_document(path)
        assert doc.format == FORMAT and doc.version == VERSION


@pytest.mark.parametrize(
    "mutate, field",
    [
        (lambda d: d["elements"][0].update(colour="red"), "elements[0].colour"),
        (lambda d: d["bonds"][1].update(**{"from": "9bad"}), "bonds[1].from"),
        (lambda d: d["elements"][2].update(id="has space"), "elements[2].id"),
        (lambda d: d.update(name=""), "name"),
        (lambda d: d["simulation"].update(t_end=-1), "simulation.t_end"),
        (lambda d: d["simulation"].update(points=1), "simulation.points"),
        (lambda d: d["parameters"].update(pi={"value": 3}), "parameters"),
        (lambda d: d["parameters"]["JA"].update(value=[1, 2]), "parameters.JA.value"),
        (lambda d: d.pop("name"), "name"),
    ],
)
def test_shape_errors_name_the_field(mutate, field):
    data = paper_data("string_tube_unlike")
    mutate(data)
    with pytest.raises(bs.ModelError) as info:
        bs.parse_document(data)
    fields = [d.field for d in info.value.diagnostics]
    assert any(f == field or (f or "").startswith(field) for f in fields), fields


def test_shape_errors_in_elements_and_bonds_name_their_id():
    data = paper_data("string_tube_unlike")
    data["elements"][2]["colour"] = "red"
    data["bonds"][3]["weight"] = 2
    with pytest.raises(bs.ModelError) as info:
        bs.parse_document(data)
    diags = info.value.diagnostics
    assert any(d.elements == (data["elements"][2]["id"],) and data["elements"][2]["id"] in d.message for d in diags)
    assert any(d.bonds == (data["bonds"][3]["id"],) and data["bonds"][3]["id"] in d.message for d in diags)


def test_invalid_json_and_non_objects_are_refused_with_a_position():
    with pytest.raises(bs.ModelError) as info:
        bs.parse_document('{"name": "x",\n "elements": [}')
    assert codes(info.value) == ["invalid-json"]
    assert "line 2" in str(info.value)
    with pytest.raises(bs.ModelError, match="JSON object"):
        bs.parse_document("[1, 2]")


def test_a_missing_file_is_reported_with_its_path(tmp_path):
    path = tmp_path / "nope.json"
    with pytest.raises(bs.ModelError) as info:
        bs.load_document(path)
    assert codes(info.value) == ["unreadable"]
    assert str(path) in str(info.value)


def test_layout_and_plots_are_kept_apart_from_the_model():
    doc = model([el("E", "Se"), el("R1", "R")], [bond("b1", "E", "R1")], raw=True)
    doc["layout"] = {"E": {"x": 1, "y": 2}}
    doc["plots"] = [{"title": "p", "signals": ["b1.e"]}]
    parsed = bs.parse_document(doc)
    assert parsed.layout == {"E": {"x": 1, "y": 2}}
    assert parsed.plots[0].signals == ["b1.e"]


# --------------------------------------------------------------------------------------------
# JSON Schema export


@pytest.fixture(scope="module")
def validator():
    return jsonschema_rs.validator_for(json_schema())


def test_json_schema_is_plain_json_and_describes_the_envelope():
    schema = json.loads(json.dumps(json_schema()))
    assert schema["type"] == "object"
    props = schema["properties"]
    assert {"format", "version", "name", "parameters", "elements", "bonds", "observers", "outputs", "layout"} <= set(
        props
    )
    assert "name" in schema["required"]
    bond_schema = schema["$defs"]["Bond"]
    assert "from" in bond_schema["properties"] and "from_" not in bond_schema["properties"]


def test_library_models_validate_against_the_exported_schema(validator):
    for path in sorted(MODELS.glob("*.json")):
        errors = list(validator.iter_errors(migrate(json.loads(path.read_text()))))
        assert not errors, (path.name, [str(e) for e in errors][:3])


def test_the_exported_schema_refuses_what_pydantic_refuses(validator):
    good = bs.parse_document(paper_data("string_tube_unlike")).to_json_dict()
    assert validator.is_valid(good)
    bad_cases = []
    d = json.loads(json.dumps(good))
    d["elements"][0]["typo"] = 1
    bad_cases.append(d)  # noqa: E702
    d = json.loads(json.dumps(good))
    d["bonds"][0]["from"] = "1abc"
    bad_cases.append(d)  # noqa: E702
    d = json.loads(json.dumps(good))
    d["version"] = VERSION + 5
    bad_cases.append(d)  # noqa: E702
    d = json.loads(json.dumps(good))
    del d["name"]
    bad_cases.append(d)  # noqa: E702
    for case in bad_cases:
        assert not validator.is_valid(case)
        with pytest.raises(bs.ModelError):
            bs.parse_document(case)
