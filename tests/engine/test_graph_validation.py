"""Structural validation: every bad document is refused with a message naming the culprit (element,
bond, field, position), all problems at once, before causality is attempted."""

from __future__ import annotations

import pytest
from engine_helpers import bond, el, model

import bondstudio as bs
from bondstudio.pipeline.graph import build_graph


def rc_data() -> dict:
    """A valid series RC circuit as raw document data, to break in one place per test."""
    return model(
        [
            el("E", "Se", effort="V"),
            el("J", "1"),
            el("R1", "R", resistance="R"),
            el("C1", "C", compliance="C", initial="q0"),
        ],
        [bond("b1", "E", "J"), bond("b2", "J", "R1"), bond("b3", "J", "C1")],
        parameters={"V": 1.0, "R": 2.0, "C": 0.5, "q0": 0.0},
        outputs={"vC": "C1.e"},
        raw=True,
    )


def refused(data: dict, code: str) -> list[bs.Diagnostic]:
    """Analyse the document; it must not be simulatable, and the diagnostics of ``code`` are returned."""
    doc = bs.parse_document(data)
    analysis = bs.analyze(doc, use_cache=False)
    assert not analysis.ok
    with pytest.raises(bs.ModelError):
        analysis.raise_for_errors()
    with pytest.raises(bs.ModelError):
        bs.simulate(doc, analysis=analysis)
    found = [d for d in analysis.diagnostics if d.code == code]
    assert found, [(d.code, d.message) for d in analysis.diagnostics]
    assert all(d.severity == "error" for d in found)
    return found


def test_the_unbroken_fixture_is_valid():
    analysis = bs.analyze(bs.parse_document(rc_data()), use_cache=False)
    assert analysis.ok and analysis.errors == []


def test_unknown_element_type():
    data = rc_data()
    data["elements"][2]["type"] = "Resistor"
    (d,) = refused(data, "unknown-element-type")
    assert d.elements == ("R1",)
    assert "R1" in d.message and "'Resistor'" in d.message
    assert d.field == "elements[2].type"
    assert "Se" in d.hint and "NCTF" in d.hint  # says what to use instead


def test_element_without_a_bond_is_dangling():
    data = rc_data()
    data["elements"].append(el("C9", "C"))
    (d,) = refused(data, "dangling-port")
    assert d.elements == ("C9",) and "C9" in d.message


def test_two_port_with_an_unconnected_port_is_dangling():
    data = rc_data()
    data["elements"] += [el("T", "TF", modulus=2), el("R2", "R")]
    data["bonds"] += [bond("b4", "J", "T", to_port="p1")]
    diags = refused(data, "dangling-port")
    tf = [d for d in diags if d.elements == ("T",)]
    assert tf and "port p2" in tf[0].message and "T" in tf[0].message


def test_two_port_bond_without_a_port_name():
    data = rc_data()
    data["elements"] += [el("T", "TF", modulus=2), el("R2", "R")]
    data["bonds"] += [bond("b4", "J", "T"), bond("b5", "T", "R2", from_port="p2")]
    (d,) = refused(data, "bad-port")
    assert d.bonds == ("b4",) and "T" in d.elements and "p1" in d.message and d.field == "bonds[3].to_port"


def test_port_taken_twice():
    data = rc_data()
    data["elements"] += [el("T", "TF", modulus=2), el("R2", "R"), el("R3", "R")]
    data["bonds"] += [
        bond("b4", "J", "T", to_port="p1"),
        bond("b5", "T", "R2", from_port="p1"),
        bond("b6", "T", "R3", from_port="p2"),
    ]
    diags = refused(data, "port-taken")
    assert any(d.elements == ("T",) and set(d.bonds) == {"b4", "b5"} for d in diags)


def test_one_port_with_two_bonds():
    data = rc_data()
    data["bonds"].append(bond("b4", "E", "J"))
    (d,) = refused(data, "port-taken")
    assert d.elements == ("E",) and set(d.bonds) == {"b1", "b4"}
    assert "junction" in d.hint


def test_port_on_a_one_port_or_junction():
    data = rc_data()
    data["bonds"][1]["to_port"] = "p2"
    (d,) = refused(data, "bad-port")
    assert d.bonds == ("b2",) and d.elements == ("R1",) and "'p2'" in d.message


def test_bond_to_a_missing_id():
    data = rc_data()
    data["bonds"][1]["to"] = "R9"
    diags = refused(data, "missing-element")
    assert len(diags) == 1
    (d,) = diags
    assert d.bonds == ("b2",) and "R9" in d.message and "b2" in d.message and d.field == "bonds[1].to"


def test_bond_from_a_missing_id():
    data = rc_data()
    data["bonds"][0]["from"] = "Ghost"
    (d,) = refused(data, "missing-element")
    assert "Ghost" in d.message and "'from'" in d.message and d.field == "bonds[0].from"


def test_duplicate_element_ids():
    data = rc_data()
    data["elements"].append(el("R1", "R", resistance=3))
    diags = refused(data, "duplicate-id")
    assert any(d.elements == ("R1",) and "R1" in d.message and d.field == "elements[4].id" for d in diags)


def test_duplicate_bond_ids_and_bond_ids_that_clash_with_elements():
    data = rc_data()
    data["bonds"][2]["id"] = "b1"
    (d,) = refused(data, "duplicate-id")
    assert d.bonds == ("b1",) and "b1" in d.message and d.field == "bonds[2].id"
    data = rc_data()
    data["bonds"][2]["id"] = "R1"
    (d,) = refused(data, "duplicate-id")
    assert "R1" in d.message


def test_bond_from_an_element_to_itself():
    data = rc_data()
    data["elements"].append(el("J2", "0"))
    data["bonds"].append(bond("b4", "J2", "J2"))
    (d,) = refused(data, "self-bond")
    assert d.bonds == ("b4",) and "J2" in d.message


def test_names_shared_between_parameters_observers_and_outputs():
    data = rc_data()
    data["outputs"]["R"] = {"expression": "R1.e"}
    (d,) = refused(data, "duplicate-name")
    assert "'R'" in d.message


def test_unknown_and_conflicting_element_parameters():
    data = rc_data()
    data["elements"][0]["parameters"]["flow"] = 1
    (d,) = refused(data, "unknown-parameter")
    assert d.elements == ("E",) and "'flow'" in d.message and "effort" in d.message
    data = rc_data()
    data["elements"][3]["parameters"]["stiffness"] = 2
    (d,) = refused(data, "conflicting-parameters")
    assert d.elements == ("C1",) and "compliance" in d.message and "stiffness" in d.message


def test_initial_value_on_an_element_without_state():
    data = rc_data()
    data["elements"][2]["initial"] = 1.0
    (d,) = refused(data, "unexpected-initial")
    assert d.elements == ("R1",) and d.field == "elements[2].initial"


def test_slider_range_upside_down():
    data = rc_data()
    data["parameters"]["R"].update(min=5.0, max=1.0)
    (d,) = refused(data, "bad-range")
    assert "R" in d.message and d.field == "parameters.R"


# --------------------------------------------------------------------------------------------
# Expressions in documents


@pytest.mark.parametrize(
    "text, culprit, position",
    [
        ("V*(", "never closed", 3),
        ("V +* 2", "syntax", 4),
        ("__import__('os').system('ls')", "__import__", 1),
        ("V.__class__", "attribute access", 1),
        ("V + C1.__class__.__bases__", "attribute access", 5),
        ("(lambda: V)()", "lambda", 1),
        ("lambda: V", "Lambda", 1),
        ("V[0]", "Subscript", 1),
        ("V + 'text'", "str", 5),
        ("exec('1')", "exec", 1),
    ],
)
def test_malformed_or_unsafe_expression(text, culprit, position):
    data = rc_data()
    data["elements"][0]["parameters"]["effort"] = text
    (d,) = refused(data, "bad-expression")
    assert d.elements == ("E",) and d.field == "elements[0].parameters.effort"
    assert "element E" in d.message and culprit in d.message
    assert f"at position {position}" in d.message
    assert repr(text) in d.message


@pytest.mark.parametrize(
    "where, text, culprit",
    [
        ("output", "C1.e * Vx", "'Vx'"),
        ("output", "b9.e", "'b9'"),
        ("output", "J.e", "J.e"),
        ("output", "C1.p", "C1.p"),
        ("output", "b2.q", "b2"),
        ("law", "R*f + C1.__class__", "attribute"),
        ("parameter", "R*__import__('os')", "__import__"),
        ("parameter", "R*unknown", "'unknown'"),
        ("initial", "q0 + t", "'t'"),
        ("resistance", "R*t", "'t'"),
        ("observer", "Z.f", "'Z'"),
    ],
)
def test_bad_names_in_expressions_are_refused_with_their_field(where, text, culprit):
    data = rc_data()
    field = {
        "output": "outputs.vC.expression",
        "law": "elements[2].parameters.effort_law",
        "parameter": "parameters.C.value",
        "initial": "elements[3].initial",
        "resistance": "elements[2].parameters.resistance",
        "observer": "observers[0].integrand",
    }[where]
    if where == "output":
        data["outputs"]["vC"]["expression"] = text
    elif where == "law":
        data["elements"][2]["parameters"] = {"effort_law": text}
    elif where == "parameter":
        data["parameters"]["C"]["value"] = text
    elif where == "initial":
        data["elements"][3]["initial"] = text
    elif where == "resistance":
        data["elements"][2]["parameters"]["resistance"] = text
    elif where == "observer":
        data["observers"] = [{"name": "theta", "integrand": text}]
    analysis = bs.analyze(bs.parse_document(data), use_cache=False)
    assert not analysis.ok
    hits = [d for d in analysis.errors if d.field == field]
    assert hits, [(d.field, d.message) for d in analysis.diagnostics]
    assert any(culprit in d.message and "position" in d.message for d in hits), [d.message for d in hits]


def test_parameters_defined_in_a_circle():
    data = rc_data()
    data["parameters"]["R"]["value"] = "2*C"
    data["parameters"]["C"]["value"] = "R/4"
    (d,) = refused(data, "parameter-cycle")
    assert "R" in d.message and "C" in d.message


@pytest.mark.parametrize(
    "outputs, named",
    [
        ({"y": "y + 1"}, ["y"]),
        ({"y": "y"}, ["y"]),
        ({"y": "z", "z": "y"}, ["y", "z"]),
        ({"y": "2*z", "z": "y/2 + 1", "ok": "C1.e"}, ["y", "z"]),
    ],
)
def test_outputs_defined_in_terms_of_each_other_are_refused(outputs, named):
    data = rc_data()
    data["outputs"] = {k: {"expression": v} for k, v in outputs.items()}
    (d,) = refused(data, "output-cycle")
    assert all(n in d.message for n in named) and "ok" not in d.message
    assert d.field == f"outputs.{named[0]}.expression"


def test_every_problem_is_reported_at_once():
    data = rc_data()
    data["elements"][2]["type"] = "Resistor"
    data["bonds"][0]["from"] = "Ghost"
    data["elements"][3]["parameters"]["compliance"] = "C*("
    with pytest.raises(bs.ModelError) as info:
        build_graph(bs.parse_document(data))
    found = {d.code for d in info.value.diagnostics}
    assert {"unknown-element-type", "missing-element", "bad-expression"} <= found
    text = str(info.value)
    assert "Resistor" in text and "Ghost" in text and "C*(" in text


def test_a_junction_with_one_bond_is_a_warning_not_an_error():
    data = rc_data()
    data["elements"] += [el("J0", "0")]
    data["bonds"] += [bond("b4", "J", "J0")]
    graph = build_graph(bs.parse_document(data))
    assert [(w.code, w.severity, w.elements) for w in graph.warnings] == [("dangling-port", "warning", ("J0",))]


def test_layout_is_never_read_by_the_engine():
    data = rc_data()
    data["layout"] = {"E": "not even a position", "nonsense": [1, 2, 3]}
    assert bs.analyze(bs.parse_document(data), use_cache=False).ok
