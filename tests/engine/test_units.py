"""The unit check (pipeline/units.py): ten seeded mistakes each named with its element, field and
the units found; the library models clean; a parameter's value written with a unit; hostile unit
text refused as a warning or a 4xx, never a crash."""

from __future__ import annotations

import copy
from typing import Any

import pytest
from engine_helpers import MODELS, paper_data
from pydantic import ValidationError

import bondstudio as bs
from bondstudio.core import units as u
from bondstudio.model.document import Parameter
from bondstudio.pipeline.analysis import clear_cache


def _oscillator(**change: Any) -> dict:
    """A pushed mass on a spring and damper (translation): Se F -> 1 -> I m, C 1/k, R b; the
    keyword arguments replace an element's parameters, a parameter or add observers/outputs."""
    doc: dict[str, Any] = {
        "format": "bondstudio-model",
        "version": 2,
        "name": "oscillator",
        "parameters": {
            "F0": {"value": 1.0, "unit": "N"},
            "T0": {"value": 0.1, "unit": "N m"},
            "m": {"value": 2.0, "unit": "kg"},
            "k": {"value": 100.0, "unit": "N/m"},
            "b": {"value": 0.5, "unit": "N s/m"},
            "Cs": {"value": 0.01, "unit": "m/N"},
            "x0": {"value": 0.01, "unit": "m"},
            "w": {"value": 3.0, "unit": "rad/s"},
        },
        "elements": [
            {"id": "F", "type": "Se", "parameters": {"effort": "F0*sin(w*t)"}},
            {"id": "J", "type": "1"},
            {"id": "M", "type": "I", "parameters": {"inertance": "m"}},
            {"id": "K", "type": "C", "parameters": {"stiffness": "k"}, "initial": "x0"},
            {"id": "D", "type": "R", "parameters": {"resistance": "b"}},
        ],
        "bonds": [
            {"id": "b1", "from": "F", "to": "J"},
            {"id": "b2", "from": "J", "to": "M"},
            {"id": "b3", "from": "J", "to": "K"},
            {"id": "b4", "from": "J", "to": "D"},
        ],
        "observers": [{"name": "x", "integrand": "M.f", "unit": "m"}],
        "outputs": {"spring": {"expression": "k*K.q", "unit": "N"}},
    }
    for key, value in change.items():
        if key in doc["parameters"] and isinstance(value, dict):
            doc["parameters"][key].update(value)
        elif key in ("observers", "outputs", "domain"):
            doc[key] = value
        else:
            element = next(e for e in doc["elements"] if e["id"] == key)
            element.update(copy.deepcopy(value))
    return doc


def unit_warnings(data: dict) -> list[bs.Diagnostic]:
    analysis = bs.analyze(bs.parse_document(data), use_cache=False)
    return [d for d in analysis.diagnostics if d.code in ("unit-mismatch", "unknown-unit")]


def test_the_oscillator_is_clean_and_still_runs():
    assert unit_warnings(_oscillator()) == []
    result = bs.simulate(bs.parse_document(_oscillator()), t_end=0.1, points=11)
    assert result["K.q"][0] == pytest.approx(0.01)


#: (change to the oscillator, element or owner named, field path, words of the message)
SEEDED: list[tuple[str, dict, str, str, tuple[str, ...]]] = [
    (
        "a resistance in kg",
        {"b": {"unit": "kg"}},
        "D",
        "elements[4].parameters.resistance",
        ("D.resistance", "is kg", "expected N·s/m"),
    ),
    (
        "a compliance written as C + R",
        {"K": {"parameters": {"compliance": "Cs + b"}}},
        "K",
        "elements[3].parameters.compliance",
        ("K.compliance", "adds", "N·s/m", "m/N"),
    ),
    (
        "an effort law adding N to N·m",
        {"F": {"parameters": {"effort": "F0 + T0"}}},
        "F",
        "elements[0].parameters.effort",
        ("F.effort", "adds N·m to N"),
    ),
    (
        "an inertance in N",
        {"m": {"unit": "N"}},
        "M",
        "elements[2].parameters.inertance",
        ("M.inertance", "is N", "expected kg"),
    ),
    (
        "the sine of a length",
        {"F": {"parameters": {"effort": "F0*sin(x0)"}}},
        "F",
        "elements[0].parameters.effort",
        (
            "F.effort",
            "takes sin of m",
        ),
    ),
    (
        "a nonlinear damper whose branches differ",
        {"D": {"parameters": {"effort_law": "where(f > 0, b*f, m*f)"}}},
        "D",
        "elements[4].parameters.effort_law",
        ("D.effort_law", "chooses between N·s and N"),
    ),
    (
        "a spring law taking the max of a length and a force",
        {"K": {"parameters": {"effort_law": "k*max(q, F0)"}}},
        "K",
        "elements[3].parameters.effort_law",
        ("K.effort_law", "max of N and m"),
    ),
    (
        "an initial displacement given as a force",
        {"K": {"initial": "F0"}},
        "K",
        "elements[3].initial",
        ("K.initial", "is N", "expected m"),
    ),
    (
        "an observer integrating a velocity into an angle",
        {"observers": [{"name": "x", "integrand": "M.f", "unit": "rad"}]},
        "x",
        "observers[0].integrand",
        ("x.integrand", "is m", "expected 1"),
    ),
    (
        "an output comparing a length with a time",
        {"outputs": {"late": {"expression": "where(K.q > t, F0, 0)", "unit": "N"}}},
        "late",
        "outputs.late.expression",
        ("late.expression", "compares s with m"),
    ),
]


@pytest.mark.parametrize(("change", "owner", "path", "words"), [s[1:] for s in SEEDED], ids=[s[0] for s in SEEDED])
def test_a_seeded_mistake_is_named_with_its_field_and_units(change, owner, path, words):
    found = unit_warnings(_oscillator(**change))
    assert len(found) == 1, [d.message for d in found]
    (warning,) = found
    assert warning.severity == "warning"
    assert warning.field == path
    for word in words:
        assert word in warning.message, warning.message
    if path.startswith("elements"):
        assert warning.elements == (owner,)
    # a warning, not an error: the model still runs (the analysis stays ok)
    analysis = bs.analyze(bs.parse_document(_oscillator(**change)), use_cache=False)
    assert analysis.ok


def test_ten_seeded_mistakes():
    assert len(SEEDED) == 10


@pytest.mark.parametrize("path", sorted(MODELS.glob("*.json")), ids=lambda p: p.stem)
def test_no_library_model_is_flagged(path):
    doc = bs.load_document(path)
    analysis = bs.analyze(doc, use_cache=False)
    flagged = [d.message for d in analysis.diagnostics if d.code in ("unit-mismatch", "unknown-unit")]
    assert flagged == []


def test_there_are_ten_library_models():
    assert len(list(MODELS.glob("*.json"))) == 10


def test_a_wrong_unit_in_a_library_model_is_found():
    """The library models are clean because their units agree, not because nothing is checked:
    the string tube's string stiffness in N·m instead of N/m is named."""
    data = paper_data("string_tube_unlike")
    data["parameters"]["Ks1"]["unit"] = "N m"
    found = unit_warnings(data)
    assert any("Ks1" in d.message or "parameters.stiffness" in (d.field or "") for d in found), found


def test_the_domain_breaks_a_tie():
    """Se -> 1 -> R with the resistance in kg: the source's N outweighs it; in the rotation
    domain an N effort law is itself named (the domain's effort is N·m)."""
    data = {
        "format": "bondstudio-model",
        "version": 2,
        "name": "tie",
        "domain": "rotation",
        "parameters": {"T": {"value": 1.0, "unit": "N m"}, "c": {"value": 1.0, "unit": "N m s/rad"}},
        "elements": [
            {"id": "S", "type": "Se", "parameters": {"effort": "T"}},
            {"id": "J", "type": "1"},
            {"id": "R1", "type": "R", "parameters": {"resistance": "c"}},
            {"id": "C1", "type": "C", "parameters": {"compliance": "1/c"}},
        ],
        "bonds": [
            {"id": "b1", "from": "S", "to": "J"},
            {"id": "b2", "from": "J", "to": "R1"},
            {"id": "b3", "from": "J", "to": "C1"},
        ],
    }
    found = unit_warnings(data)
    # the compliance 1/c is s/(N·m), a compliance needs rad/(N·m) = 1/(N·m): named, the rest clean
    assert [d.field for d in found] == ["elements[3].parameters.compliance"], [d.message for d in found]
    assert "1/(N·m)" in found[0].message


def test_two_ports_carry_units_across():
    """Rotation to translation through a pulley of radius r [m] (e1 = r e2: torque = r force;
    f2 = r f1: speed = r omega): the damper on the far side must be in N·s/m, and one in N·m·s
    is named."""

    def doc(unit: str) -> dict:
        return {
            "format": "bondstudio-model",
            "version": 2,
            "name": "pulley",
            "parameters": {
                "T": {"value": 1.0, "unit": "N m"},
                "J0": {"value": 1.0, "unit": "kg m^2"},
                "r": {"value": 0.1, "unit": "m"},
                "c": {"value": 1.0, "unit": unit},
            },
            "elements": [
                {"id": "S", "type": "Se", "parameters": {"effort": "T"}},
                {"id": "J1", "type": "1"},
                {"id": "W", "type": "I", "parameters": {"inertance": "J0"}},
                {"id": "P", "type": "TF", "parameters": {"modulus": "r"}},
                {"id": "J2", "type": "1"},
                {"id": "D", "type": "R", "parameters": {"resistance": "c"}},
            ],
            "bonds": [
                {"id": "b1", "from": "S", "to": "J1"},
                {"id": "b2", "from": "J1", "to": "W"},
                {"id": "b3", "from": "J1", "to": "P", "to_port": "p1"},
                {"id": "b4", "from": "P", "to": "J2", "from_port": "p2"},
                {"id": "b5", "from": "J2", "to": "D"},
            ],
        }

    assert unit_warnings(doc("N s/m")) == []
    found = unit_warnings(doc("N m s"))
    assert len(found) == 1 and found[0].elements == ("D",), [d.message for d in found]
    assert "expected N·s/m" in found[0].message


def test_a_parameter_expression_is_checked_against_its_unit():
    data = _oscillator()
    data["parameters"]["k2"] = {"value": "2*b", "unit": "N/m"}
    (warning,) = unit_warnings(data)
    assert warning.field == "parameters.k2.value"
    assert "is N·s/m" in warning.message and "expected N/m" in warning.message


def test_sin_of_pi_t_is_how_people_write_it():
    """``sin(pi*t)`` reads its number as 1/s (the paper's torque): not flagged; sin(x0*t) is."""
    assert unit_warnings(_oscillator(F={"parameters": {"effort": "F0*sin(pi*t)"}})) == []
    (warning,) = unit_warnings(_oscillator(F={"parameters": {"effort": "F0*sin(x0*t)"}}))
    assert "takes sin of m·s" in warning.message


# -- units as text ---------------------------------------------------------------------------


def test_unit_text_read_as_dimensions():
    assert u.dimension("N m s/rad") == u.dimension("kg m^2/s")
    assert u.dimension("kg·m²") == u.dimension("kg m^2")
    assert u.dimension("N/mm") == u.dimension("N/m")
    assert u.si_factor("N/mm") == pytest.approx(1000.0)
    assert u.dimension("-") == u.DIMENSIONLESS
    assert u.dimension("rad") == u.DIMENSIONLESS
    assert u.show(u.dimension("N m")) == "N·m"
    assert u.show(u.dimension("kg m^2/s^3")) == "W"
    assert u.show(u.dimension("kg^2")) == "kg²"


@pytest.mark.parametrize(
    ("text", "why"),
    [
        ("furlongz", "does not know"),
        ("__import__('os')", "not part of a unit"),
        ("m" * 65, "longer than"),
        ("m^99999", "more than two digits"),
        ("m**(123)", "more than two digits"),
        ("kg; rm -rf", "not part of a unit"),
        ("<script>", "not part of a unit"),
        ("N m (", "not written as a unit"),
        ("degC", "offset"),
        ("m\u0000", "not part of a unit"),
        ("9^9^9", "raised to a power again"),  # a 370-million-digit integer: it would never end
        ("7²9²0/1N46", "raised to a power again"),
        ("m 99", "no numbers but exponents"),
    ],
)
def test_hostile_unit_text_is_refused_with_a_reason(text, why):
    with pytest.raises(u.UnitError, match=why):
        u.dimension(text)


def test_pint_reads_units_with_its_own_parser_not_eval(monkeypatch):
    """pint tokenizes and evaluates a tree of unit arithmetic: Python's eval is never called."""
    import builtins

    def refuse(*args, **kwargs):
        raise AssertionError("eval called")

    u._parsed.cache_clear()
    monkeypatch.setattr(builtins, "eval", refuse)
    assert u.dimension("kg*m/s^2") == u.dimension("N")
    u._parsed.cache_clear()


def test_a_hostile_unit_in_a_document_is_a_warning():
    data = _oscillator(m={"unit": "<img src=x onerror=alert(1)>"})
    (warning,) = unit_warnings(data)
    assert warning.code == "unknown-unit"
    assert warning.field == "parameters.m.unit"
    assert warning.severity == "warning"
    long = _oscillator(m={"unit": "kg" * 40})
    (warning,) = unit_warnings(long)
    assert "longer than" in warning.message and len(warning.message) < 200


def test_unit_check_is_bounded():
    """A model of many bad units gives at most MAX_WARNINGS warnings plus one that counts the rest."""
    from bondstudio.pipeline.units import MAX_WARNINGS

    data = _oscillator()
    for i in range(80):
        data["parameters"][f"z{i}"] = {"value": 1.0, "unit": f"nonsense{i}"}
    found = unit_warnings(data)
    assert len(found) == MAX_WARNINGS + 1
    assert "30 more" in found[-1].message


# -- a value written with a unit -------------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "unit", "number"),
    [
        ("10 mm", "m", 0.01),
        ("5 N/mm", "N/m", 5000.0),
        ("2.5e3 g", "kg", 2.5),
        ("30 %", "-", 0.3),
        ("-4 cm", "m", -0.04),
    ],
)
def test_a_value_with_a_unit_is_converted_to_the_parameters_unit(value, unit, number):
    assert Parameter(value=value, unit=unit).value == pytest.approx(number)


def test_a_value_with_a_unit_and_no_unit_takes_the_si_base_unit():
    p = Parameter(value="5 N/mm")
    assert p.value == pytest.approx(5000.0)
    assert u.dimension(p.unit) == u.dimension("N/m")


def test_expressions_and_numbers_are_left_alone():
    assert Parameter(value="2*k", unit="N/m").value == "2*k"
    assert Parameter(value="1e-3", unit="m").value == "1e-3"
    assert Parameter(value=3.0, unit="m").value == 3.0


def test_a_value_of_the_wrong_dimension_names_the_parameter():
    data = _oscillator(x0={"value": "5 N"})
    with pytest.raises(bs.ModelError) as info:
        bs.parse_document(data)
    (problem,) = info.value.diagnostics
    assert problem.field == "parameters.x0"
    assert "'N' is N, not m" in problem.message
    with pytest.raises(ValidationError):
        Parameter(value="5 N", unit="m")


def test_a_document_with_values_in_units_simulates_as_one_in_si():
    with_units = _oscillator(x0={"value": "10 mm"}, k={"value": "0.1 N/mm"})
    plain = _oscillator(x0={"value": 0.01}, k={"value": 100.0})
    a = bs.simulate(bs.parse_document(with_units), t_end=0.5, points=21)
    b = bs.simulate(bs.parse_document(plain), t_end=0.5, points=21)
    assert a["K.q"] == pytest.approx(b["K.q"], rel=1e-9, abs=1e-15)
    assert bs.parse_document(with_units).to_json_dict()["parameters"]["x0"]["value"] == pytest.approx(0.01)


def test_a_unit_change_is_a_new_analysis():
    clear_cache()
    doc = bs.parse_document(_oscillator())
    assert not [d for d in bs.analyze(doc).diagnostics if d.code == "unit-mismatch"]
    bad = bs.parse_document(_oscillator(b={"unit": "kg"}))
    assert [d for d in bs.analyze(bad).diagnostics if d.code == "unit-mismatch"]


def test_the_check_is_linear_in_the_graph():
    """A chain of 2000 cells (10,000 bonds) is checked in one pass (votes and field reads are
    memoised per law): no warning, every bond with its units."""
    import sys

    sys.path.insert(0, str(MODELS.parent / "bench"))
    from chain import chain_document

    from bondstudio.pipeline.graph import build_graph
    from bondstudio.pipeline.units import bond_units, check_units

    g = build_graph(bs.parse_document(chain_document(2000)))
    assert check_units(g) == []
    units = bond_units(g)
    assert len(units) == len(g.bonds)
    assert set(units.values()) == {("N", "m/s")}


# -- elements alike are checked once ------------------------------------------------------------


def _chain_with_mistakes() -> dict:
    """A 30-cell chain whose cells are alike but for a few: a spring of the wrong unit at
    cells 3 and 17 (the same mistake twice), a damper reading another cell's momentum at 9,
    an initial value of the wrong unit at 21."""
    import sys

    from bondstudio.settings import REPO_ROOT

    sys.path.insert(0, str(REPO_ROOT / "bench"))
    from chain import chain_document

    data = chain_document(30)
    data["parameters"]["kw"] = {"value": 100.0, "unit": "N"}
    data["parameters"]["x0"] = {"value": 0.1, "unit": "kg"}
    for element in data["elements"]:
        if element["id"] in ("k3", "k17"):
            element["parameters"] = {"stiffness": "kw"}
        if element["id"] == "d9":
            element["parameters"] = {"resistance": "b + m4.p"}
        if element["id"] == "k21":
            element["initial"] = "x0"
    return data


@pytest.mark.parametrize("mistakes", [True, False])
def test_elements_alike_checked_once_warn_as_each_checked_alone(mistakes, monkeypatch):
    """``check_element`` skips an element like one checked without a warning: the warnings are
    those of checking every element (each of the alike mistakes named, in the same order)."""
    from bondstudio.pipeline.units import UnitCheck

    data = _chain_with_mistakes() if mistakes else _oscillator()
    once = unit_warnings(data)
    with monkeypatch.context() as m:
        m.setattr(UnitCheck, "check_element", lambda self, el: None if el.spec.is_junction else self._check_fields(el))
        each = unit_warnings(data)
    assert once == each
    if mistakes:
        named = [d.elements for d in once]
        assert ("k3",) in named and ("k17",) in named and ("d9",) in named and ("k21",) in named
    else:
        assert once == []
