"""Classroom aids: strokes checked against SCAP with reasons, textbook fixes, equations traced."""

import json
from pathlib import Path

import bondstudio as bs
from bondstudio.analyses.classroom import check_strokes, suggest_fixes

MODELS = Path(__file__).resolve().parent.parent / "models"


def unlike():
    return bs.load_document(MODELS / "string_tube_unlike.json")


def test_correct_strokes_are_all_right_and_one_wrong_stroke_is_named_with_its_reason():
    doc = unlike()
    strokes = dict(bs.analyze(doc).causality)
    assert all(c.correct for c in check_strokes(doc, strokes))
    strokes["b3"] = "to" if strokes["b3"] == "from" else "from"  # the active bearing's stroke, flipped
    checks = {c.bond: c for c in check_strokes(doc, strokes)}
    wrong = [c for c in checks.values() if not c.correct]
    assert [c.bond for c in wrong] == ["b3"]
    reason = checks["b3"].reason
    assert (
        "1-junction wA" in reason
        and "JA" in reason
        and "you gave 1-junction wA its flow from b2" in reason
        and "its stroke belongs at wA" in reason
    )


def test_missing_strokes_are_reported():
    doc = unlike()
    checks = check_strokes(doc, {})
    assert not any(c.correct for c in checks)
    assert all("no stroke placed" in c.reason for c in checks)


def two_capacitors():
    """A flow source on a 0-junction with two capacitors: one of them must take derivative causality."""
    return bs.parse_document(json.loads((Path(__file__).parent / "fixtures" / "parallel_capacitors.json").read_text()))


def test_derivative_causality_fix_gives_the_storage_a_state_and_the_model_runs():
    doc = two_capacitors()
    (fix,) = suggest_fixes(doc)
    assert fix["diagnostic"]["code"] == "derivative-causality" and fix["resolves"]
    fixed = bs.parse_document(fix["model"])
    analysis = bs.analyze(fixed)
    assert analysis.ok and set(analysis.causal.storage.values()) == {"integral"}
    assert len(analysis.system.states) == 2
    bs.simulate(fixed, t_end=1, points=11)


def test_two_sources_conflict_fix_inserts_a_resistor():
    doc = bs.parse_document(
        {
            "name": "two sources",
            "elements": [
                {"id": "E1", "type": "Se", "parameters": {"effort": 1}},
                {"id": "E2", "type": "Se", "parameters": {"effort": 2}},
                {"id": "J", "type": "0"},
                {"id": "C", "type": "C"},
            ],
            "bonds": [
                {"id": "b1", "from": "E1", "to": "J"},
                {"id": "b2", "from": "E2", "to": "J"},
                {"id": "b3", "from": "J", "to": "C"},
            ],
        }
    )
    assert not bs.analyze(doc).ok
    conflicts = [f for f in suggest_fixes(doc) if f["diagnostic"]["code"] == "causal-conflict"]
    assert conflicts and all(f["resolves"] for f in conflicts)
    fixed = bs.parse_document(conflicts[0]["model"])
    assert any(e.type == "R" for e in fixed.elements)
    assert not [d for d in bs.analyze(fixed).diagnostics if d.code == "causal-conflict"]


def test_each_term_of_a_state_equation_is_traced_to_its_bonds_and_elements():
    equations, definitions = bs.analyze(unlike()).system.latex
    ja = next(e for e in equations if e["state"] == "JA.p")
    terms = {t["latex"]: t for t in ja["terms"]}
    assert terms[r"\tau_{0} \sin\left(\pi t\right)"]["elements"] == ["tauA"]
    bearing = terms[r"-R_{jointA} \omega_{A}"]
    assert bearing["bonds"] == ["b3"] and "RjA" in bearing["elements"]
    string1 = terms[r"-r_{1A} F_{1}"]
    assert string1["bonds"] == ["b4"] and {"TF1A", "F1"} <= set(string1["elements"])
    f1 = next(d for d in definitions if d["name"] == "F_{1}")
    assert {"Ks1", "Rs1"} <= set(f1["elements"])
    # hovering a bond: which equations use it
    users = [e["state"] for e in equations if "b3" in e["bonds"]]
    assert users == ["JA.p"]
