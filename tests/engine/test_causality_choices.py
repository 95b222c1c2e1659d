"""Causality as a teacher uses it: every valid assignment enumerated and accepted by the exercise
checker, the invalid ones refused with the right reason, choices fixed or preferred by hand.

The reference is independent of SCAP and of the search: every combination of strokes on a small
graph is tried against the textbook rules (a source imposes its variable, one bond brings the
common effort of a 0-junction and the common flow of a 1-junction, a transformer passes causality
through), and the preferred ones are those with the fewest storage elements in derivative causality.
"""

import itertools
import json
from pathlib import Path

import pytest

import bondstudio as bs
from bondstudio.analyses.assignments import other_assignments
from bondstudio.analyses.classroom import check_strokes
from bondstudio.core.diagnostics import ModelError
from bondstudio.pipeline.analysis import analyze
from bondstudio.pipeline.causal_choices import Completion, completes, search

MODELS = Path(__file__).resolve().parents[2] / "models"
FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"


def rr_loop():
    """An effort source on a 1-junction with R1, and a 0-junction with R2 and R3: an algebraic loop."""
    return json.loads((FIXTURES / "rr_loop.json").read_text())


def parallel_cs():
    """A flow source on a 0-junction with two capacitors: one of them must take derivative causality."""
    return json.loads((FIXTURES / "parallel_capacitors.json").read_text())


def series_rc():
    """An effort source on a 1-junction with R and C: C may take either causality, integral is preferred."""
    return {
        "name": "series RC",
        "elements": [
            {"id": "S", "type": "Se", "parameters": {"effort": "1"}},
            {"id": "J", "type": "1"},
            {"id": "R", "type": "R"},
            {"id": "C", "type": "C"},
        ],
        "bonds": [
            {"id": "b1", "from": "S", "to": "J"},
            {"id": "b2", "from": "J", "to": "R"},
            {"id": "b3", "from": "J", "to": "C"},
        ],
    }


def doc_of(data):
    return bs.parse_document(data)


# -- the independent reference ---------------------------------------------------------------


def _receives(data, strokes):
    """(element id, type) -> [does it receive effort on each of its bonds], from strokes."""
    types = {e["id"]: e["type"] for e in data["elements"]}
    out: dict[str, list[bool]] = {e: [] for e in types}
    for b in data["bonds"]:
        out[b["from"]].append(strokes[b["id"]] == "from")
        out[b["to"]].append(strokes[b["id"]] == "to")
    return types, out


def valid(data, strokes):
    types, rec = _receives(data, strokes)
    for el, kind in types.items():
        r = rec[el]
        if kind == "Se" and r[0]:
            return False
        if kind == "Sf" and not r[0]:
            return False
        if kind == "0" and sum(r) != 1:  # one bond brings the effort (the junction receives it there)
            return False
        if kind == "1" and sum(not x for x in r) != 1:  # one bond brings the flow
            return False
    return True


def derivatives(data, strokes):
    types, rec = _receives(data, strokes)
    return sum(1 for el, kind in types.items() if (kind == "C" and rec[el][0]) or (kind == "I" and not rec[el][0]))


def reference(data):
    """Every valid assignment, and the preferred ones (fewest storage elements in derivative causality)."""
    bonds = [b["id"] for b in data["bonds"]]
    every = [dict(zip(bonds, ends)) for ends in itertools.product(("from", "to"), repeat=len(bonds))]
    ok = [s for s in every if valid(data, s)]
    fewest = min(derivatives(data, s) for s in ok)
    return every, ok, [s for s in ok if derivatives(data, s) == fewest]


def all_correct(doc, strokes):
    return all(c.correct for c in check_strokes(doc, strokes))


# -- enumeration and the checker against the reference ------------------------------------------


@pytest.mark.parametrize("make", [rr_loop, parallel_cs, series_rc])
def test_the_search_finds_exactly_the_preferred_valid_assignments_of_the_reference(make):
    data = make()
    _, _, preferred = reference(data)
    found = search(analyze(doc_of(data)).graph)
    assert found.complete
    assert sorted(json.dumps(a.strokes, sort_keys=True) for a in found.assignments) == sorted(
        json.dumps(s, sort_keys=True) for s in preferred
    )


def test_the_rr_loop_has_three_assignments_by_hand():
    # J1 takes its flow from R1 (then J0 takes its effort from R2 or from R3), or from J0 (then R1
    # is given flow and J0 has its effort from J1 through b3)
    found = search(analyze(doc_of(rr_loop())).graph)
    by_hand = [
        {"b1": "to", "b2": "to", "b3": "from", "b4": "to", "b5": "from"},
        {"b1": "to", "b2": "to", "b3": "from", "b4": "from", "b5": "to"},
        {"b1": "to", "b2": "from", "b3": "to", "b4": "to", "b5": "to"},
    ]
    assert sorted(map(str, (a.strokes for a in found.assignments))) == sorted(map(str, by_hand))


@pytest.mark.parametrize("make", [rr_loop, parallel_cs, series_rc])
def test_the_checker_accepts_every_preferred_valid_assignment_and_refuses_every_other(make):
    data = make()
    doc = doc_of(data)
    every, _, preferred = reference(data)
    accepted = [s for s in every if all_correct(doc, s)]
    assert sorted(map(str, accepted)) == sorted(map(str, preferred))
    assert len(preferred) >= 2 or make is series_rc  # a free choice, not just SCAP's answer


def test_a_wrong_stroke_is_explained_by_the_students_own_strokes():
    doc = doc_of(rr_loop())
    # J1 takes its flow from R1 (b2 at J1): then b3 must take its flow from J1 (stroke at J0)
    checks = {c.bond: c for c in check_strokes(doc, {"b1": "to", "b2": "from", "b3": "from", "b4": "to", "b5": "to"})}
    assert checks["b1"].correct and checks["b2"].correct
    assert checks["b3"].status == "wrong" and checks["b3"].expected == "to"
    assert "1-junction J1" in checks["b3"].reason and "b3 must bring the flow" in checks["b3"].reason
    # the other choice, followed through: J0 has its effort from b3, so R2 and R3 take it from J0
    checks = {c.bond: c for c in check_strokes(doc, {"b1": "to", "b2": "from", "b3": "to", "b4": "from"})}
    assert checks["b4"].status == "wrong"
    assert "you gave 0-junction J0 its effort from b3" in checks["b4"].reason
    assert "b4 must take its effort from J0" in checks["b4"].reason


def test_a_source_stroke_placed_the_wrong_way_names_the_source():
    checks = {c.bond: c for c in check_strokes(doc_of(parallel_cs()), {"b1": "to", "b2": "from", "b3": "to"})}
    assert checks["b1"].status == "wrong" and "Sf S" in checks["b1"].reason
    assert checks["b2"].correct and checks["b3"].correct


def test_derivative_causality_where_integral_is_possible_is_wrong_with_that_reason():
    doc = doc_of(series_rc())
    # C in derivative causality (the stroke at C: it is given effort), R given flow: valid, not preferred
    checks = {c.bond: c for c in check_strokes(doc, {"b1": "to", "b2": "to", "b3": "to"})}
    assert checks["b3"].status == "wrong"
    assert "puts C in derivative causality" in checks["b3"].reason
    assert "integral causality is preferred" in checks["b3"].reason


def test_a_partial_answer_grades_each_stroke_and_says_which_are_open():
    doc = doc_of(rr_loop())
    checks = {c.bond: c for c in check_strokes(doc, {"b3": "to"})}
    assert checks["b3"].status == "correct"
    assert {b for b, c in checks.items() if c.status == "open"} == {"b1", "b2", "b4", "b5"}
    # what the student's stroke on b3 forces is said in their terms
    assert checks["b4"].expected == "to" and "you gave 0-junction J0 its effort from b3" in checks["b4"].reason
    assert checks["b2"].expected == "from"
    # with nothing forced yet, an open bond is a choice still to make
    checks = {c.bond: c for c in check_strokes(doc, {})}
    assert checks["b1"].expected == "to"  # the source's
    assert checks["b4"].expected is None and "free" in checks["b4"].reason


def string_tubes():
    return [bs.load_document(MODELS / f"{n}.json") for n in ("string_tube_unlike", "string_tube_unlike_rigid")]


def test_the_string_tubes_assignments_are_enumerated_accepted_and_single_flips_refused():
    unlike, rigid = string_tubes()
    assert len(search(analyze(unlike).graph).assignments) == 1
    found = search(analyze(rigid).graph).assignments
    # the rigid string: one of the two inertias takes derivative causality, either one
    assert len(found) == 2 and sorted(sorted(a.storage.values()) for a in found) == [["derivative", "integral"]] * 2
    assert {next(e for e, k in a.storage.items() if k == "derivative") for a in found} == {"JA", "JP"}
    for doc in (unlike, rigid):
        for a in search(analyze(doc).graph).assignments:
            assert all_correct(doc, a.strokes)
            for bond in a.strokes:
                flipped = {**a.strokes, bond: "to" if a.strokes[bond] == "from" else "from"}
                checks = check_strokes(doc, flipped)
                assert any(c.status == "wrong" for c in checks), (doc.name, bond)


# -- preferences and overrides ------------------------------------------------------------------


def test_a_storage_preference_chooses_which_capacitor_takes_derivative_causality():
    data = parallel_cs()
    assert analyze(doc_of(data)).causal.storage == {"C1": "integral", "C2": "derivative"}
    data["elements"][2]["causality"] = {"kind": "derivative"}  # C1: derivative preferred
    doc = doc_of(data)
    assert analyze(doc).causal.storage == {"C1": "derivative", "C2": "integral"}
    (only,) = search(analyze(doc).graph).assignments
    assert only.storage == {"C1": "derivative", "C2": "integral"}
    checks = {c.bond: c for c in check_strokes(doc, {"b1": "from", "b2": "from", "b3": "to"})}
    assert not all(c.correct for c in checks.values())  # C2 in derivative is now against the preference


def test_a_fixed_stroke_stays_and_the_step_says_what_it_forces():
    data = parallel_cs()
    data["bonds"][1]["causality"] = {"stroke": "to"}  # b2 at C1: C1 in derivative causality, fixed
    analysis = analyze(doc_of(data))
    assert analysis.causal.strokes["b2"] == "to" and analysis.causal.storage == {"C1": "derivative", "C2": "integral"}
    (step,) = [s for s in analysis.causal.steps if s.rule == "fixed"]
    assert step.bonds[0].bond == "b2" and "fixed at C1 by hand" in step.reason
    assert "it forces b3 at" in step.reason


def test_a_fixed_stroke_that_conflicts_is_named_with_its_bond():
    data = parallel_cs()
    data["bonds"][0]["causality"] = {"stroke": "to"}  # against the flow source
    analysis = analyze(doc_of(data))
    (d,) = [d for d in analysis.diagnostics if d.code == "fixed-causality-conflict"]
    assert (
        d.bonds == ("b1",)
        and "S" in d.elements
        and "Sf S already puts it at S" in d.message
        and d.field == "bonds[0].causality"
    )
    assert not analysis.ok
    data = parallel_cs()
    for i in (2, 3):  # both capacitors fixed in integral causality: the second cannot be
        data["elements"][i]["causality"] = {"kind": "integral", "strength": "fixed"}
    analysis = analyze(doc_of(data))
    (d,) = [d for d in analysis.diagnostics if d.code == "fixed-causality-conflict"]
    assert d.bonds == ("b3",) and "C2" in d.elements and "C C1 already puts it at C2 through 0-junction J" in d.message
    assert search(analysis.graph).assignments == []


def test_a_preferred_stroke_is_taken_when_it_can_be_and_warned_about_when_not():
    data = rr_loop()
    data["bonds"][4]["causality"] = {"stroke": "from", "strength": "preferred"}  # b5 at J0: R3 gives effort
    analysis = analyze(doc_of(data))
    assert analysis.causal.strokes["b5"] == "from" and analysis.causal.strokes["b4"] == "to"
    (only,) = search(analysis.graph).assignments
    assert only.strokes["b5"] == "from"
    data = rr_loop()
    data["bonds"][0]["causality"] = {"stroke": "from", "strength": "preferred"}  # against the source
    analysis = analyze(doc_of(data))
    (d,) = [d for d in analysis.diagnostics if d.code == "preferred-causality"]
    assert d.severity == "warning" and d.bonds == ("b1",) and analysis.ok


def test_choices_round_trip_through_the_document_and_old_documents_load():
    data = parallel_cs()
    data["bonds"][1]["causality"] = {"stroke": "to", "strength": "preferred"}
    data["elements"][3]["causality"] = {"kind": "integral", "strength": "fixed"}
    out = doc_of(data).to_json_dict()
    assert out["bonds"][1]["causality"] == {"stroke": "to", "strength": "preferred"}
    assert out["elements"][3]["causality"] == {"kind": "integral", "strength": "fixed"}
    assert "causality" not in out["bonds"][0]  # an old document stays as it was
    assert doc_of(out).to_json_dict() == out


def test_a_causality_choice_on_an_element_that_is_not_storage_is_refused_naming_it():
    data = rr_loop()
    data["elements"][2]["causality"] = {"kind": "integral"}
    with pytest.raises(ModelError) as err:
        analyze(doc_of(data)).raise_for_errors()
    (d,) = err.value.diagnostics
    assert d.code == "bad-causality-choice" and d.elements == ("R1",) and d.field == "elements[2].causality"


# -- the other assignments ----------------------------------------------------------------------


@pytest.mark.parametrize("make", [rr_loop, parallel_cs])
def test_each_other_assignment_sticks_when_its_overrides_are_applied(make):
    data = make()
    listed = other_assignments(doc_of(data))
    assert listed["complete"] and listed["assignments"][0]["scap"]
    assert len(listed["assignments"]) == len(reference(data)[2])
    for a in listed["assignments"]:
        applied = json.loads(json.dumps(data))
        for b in applied["bonds"]:
            if b["id"] in a["overrides"]:
                b["causality"] = {"stroke": a["overrides"][b["id"]], "strength": "fixed"}
        analysis = analyze(doc_of(applied))
        assert analysis.ok and analysis.causality == a["strokes"]
        assert [e["latex"] for e in a["equations"]] == [e["latex"] for e in analysis.system.latex[0]]


def test_the_two_capacitors_equations_differ_by_which_one_keeps_its_state():
    first, second = other_assignments(doc_of(parallel_cs()))["assignments"]
    assert [e["state"] for e in first["equations"]] == ["C1.q"]
    assert [e["state"] for e in second["equations"]] == ["C2.q"]
    assert second["differs"] == ["b2", "b3"] and second["overrides"] == {"b2": "to"}


def test_the_search_is_bounded():
    found = search(analyze(doc_of(rr_loop())).graph, limit=2)
    assert len(found.assignments) == 2 and not found.complete and found.stopped == "limit"
    found = search(analyze(doc_of(rr_loop())).graph, node_budget=3)
    assert not found.complete and found.stopped == "budget"


# -- a source's direction -----------------------------------------------------------------------


def test_a_source_whose_bond_points_into_it_is_warned_about():
    data = series_rc()
    data["bonds"][0] = {"id": "b1", "from": "J", "to": "S"}
    analysis = analyze(doc_of(data))
    (d,) = [d for d in analysis.diagnostics if d.code == "source-direction"]
    assert d.severity == "warning" and d.elements == ("S",) and d.bonds == ("b1",)
    assert analysis.ok
    assert not [d for d in analyze(doc_of(series_rc())).diagnostics if d.code == "source-direction"]
    for name in ("string_tube_unlike", "two_link_finger", "active_prosthesis"):
        assert not [
            d for d in analyze(bs.load_document(MODELS / f"{name}.json")).diagnostics if d.code == "source-direction"
        ]


@pytest.mark.parametrize("make", [rr_loop, parallel_cs, series_rc])
def test_the_incremental_completion_answers_as_a_search_from_scratch(make):
    # the checker's fast path (strokes accepted one by one, a witness answering at once) against
    # the plain question asked afresh for every stroke: the same answer for every answer sheet
    graph = analyze(doc_of(make())).graph
    best = search(graph, limit=1).best_cost
    bonds = list(graph.bonds)
    for ends in itertools.product(("from", "to", None), repeat=len(bonds)):
        completion = Completion(graph, best)
        accepted: dict = {}
        for bond, end in zip(bonds, ends):
            if end is None:
                continue
            fits = completion.fits(bond, end)
            assert fits == completes(graph, {**accepted, bond: end}, best), (ends, bond)
            if fits:
                accepted[bond] = end
                completion.accept(bond, end)
