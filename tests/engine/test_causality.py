"""Causality (SCAP) on textbook bond graphs whose causal strokes are known, the recorded steps,
derivative causality, algebraic loops and conflicts named with their elements and bonds.

Convention: the stroke of a bond is at the end whose element receives the effort. So a bond from
an Se has its stroke at ``to``, an I in integral causality has it at its own end, a C in integral
causality at the far end, an R in resistance causality (given flow) at the far end.
"""

from __future__ import annotations

import numpy as np
import pytest
from engine_helpers import bond, chain, dc_motor, el, model, oscillator, paper, rc, resistor_loop, rlc, two_capacitors

import bondstudio as bs
from bondstudio.pipeline.causality import assign_causality
from bondstudio.pipeline.graph import build_graph

RULE_ORDER = ["source", "storage-integral", "storage-derivative", "resistor", "arbitrary"]


def analysis(doc) -> bs.Analysis:
    return bs.analyze(doc, use_cache=False)


def check_steps(a: bs.Analysis) -> None:
    """Steps come in SCAP order, each bond is fixed by exactly one step, each step gives a reason."""
    steps = a.causal.steps
    ranks = [RULE_ORDER.index(s.rule) if s.rule != "storage-derivative" else 1 for s in steps]
    assert ranks == sorted(ranks), [s.rule for s in steps]
    forced = [f.bond for s in steps for f in s.bonds]
    assert len(forced) == len(set(forced))
    assert set(forced) == {b for b, s in a.causal.strokes.items() if s is not None}
    for i, s in enumerate(steps):
        assert s.index == i and s.reason
        if s.element is not None:
            assert s.element in s.reason
            own = a.graph.elements[s.element].attachments
            assert s.bonds[0].bond in {x.bond for x in own}, "a step starts at its own element's bond"
        d = s.to_dict()
        assert d["bonds"][0]["stroke"] in ("from", "to")


def test_rc_series():
    a = analysis(rc())
    assert a.ok and a.diagnostics == []
    # Se imposes effort (stroke at J); C integral gives effort to J (stroke at J); the 1-junction's
    # flow must come from the one bond left: R receives the effort (conductance, stroke at R).
    assert a.causality == {"b1": "to", "b3": "from", "b2": "to"}
    assert a.causal.storage == {"C1": "integral"}
    assert a.causal.resistors == {"R1": "conductance"}
    assert [(s.rule, s.element) for s in a.causal.steps] == [("source", "E"), ("storage-integral", "C1")]
    check_steps(a)


def test_series_rlc():
    a = analysis(rlc())
    assert a.ok and a.diagnostics == []
    # The inertia sets the common flow (stroke at L1); R and C receive it (strokes at J).
    assert a.causality == {"b1": "to", "b3": "to", "b2": "from", "b4": "from"}
    assert a.causal.storage == {"L1": "integral", "C1": "integral"}
    assert a.causal.resistors == {"R1": "resistance"}
    check_steps(a)


def test_dc_motor_through_a_gyrator():
    a = analysis(dc_motor())
    assert a.ok and a.diagnostics == []
    # The armature inductance sets the current; the GY, given it at p1, imposes effort (torque)
    # on the rotor junction, whose speed the rotor inertia sets.
    assert a.causality == {
        "b1": "to",
        "b2": "from",
        "b3": "to",
        "b4": "from",
        "b5": "to",
        "b6": "to",
        "b7": "from",
    }
    assert a.causal.storage == {"La": "integral", "J": "integral"}
    assert a.causal.resistors == {"Ra": "resistance", "B": "resistance"}
    assert [s.name for s in a.system.states] == ["La.p", "J.p"]
    check_steps(a)


def test_mass_spring_damper():
    a = analysis(oscillator(b=0.3))
    assert a.causality == {"b1": "to", "b2": "from", "b3": "from"}
    assert [s.element for s in a.causal.steps] == ["M"], "K and B follow from M's step"
    check_steps(a)


@pytest.mark.parametrize("n", [1, 3, 25])
def test_chain_of_masses_and_springs(n):
    a = analysis(chain(n))
    assert a.ok and a.diagnostics == []
    expected = {"bF": "to"}
    for i in range(1, n + 1):
        expected[f"bm{i}"] = "to"  # each mass sets its junction's velocity
        expected[f"bd{i}"] = "from"  # each damper is given that velocity
        if i < n:
            expected[f"bk{i}"] = "from"  # each spring sets its junction's force
            expected[f"ba{i}"] = "from"  # ... which acts back on mass i
            expected[f"bb{i}"] = "to"  # ... and forward on mass i + 1
    assert a.causality == expected
    assert set(a.causal.storage.values()) == {"integral"}
    assert len(a.system.states) == 2 * n - 1
    check_steps(a)


def test_two_capacitors_on_one_0_junction_give_derivative_causality():
    a = analysis(two_capacitors())
    assert a.ok, "a linear dependent storage is eliminated, so the model still runs"
    assert a.causal.storage == {"C1": "integral", "C2": "derivative"}
    # C1 imposes the junction's effort; C2 is given it: stroke at C2 (the end receiving effort).
    assert a.causality["b4"] == "from" and a.causality["b5"] == "to"
    (d,) = [d for d in a.diagnostics if d.code == "derivative-causality"]
    assert d.severity == "warning"
    assert d.elements == ("C2", "C1") and d.bonds == ("b5",)
    assert "C2" in d.message and "C1" in d.message and "derivative" in d.message
    assert [s.name for s in a.system.states] == ["C1.q"]
    check_steps(a)


def test_rigid_strings_put_the_passive_inertia_in_derivative_causality():
    a = analysis(paper("string_tube_unlike_rigid"))
    assert a.ok
    assert a.causal.storage == {"JA": "integral", "JP": "derivative"}
    (d,) = [d for d in a.diagnostics if d.code == "derivative-causality"]
    assert set(d.elements) == {"JP", "JA"} and d.bonds == ("b18",)
    assert [s.name for s in a.system.states] == ["JA.p", "thetaA", "thetaP"]


def test_two_resistors_without_storage_between_them_form_an_algebraic_loop():
    a = analysis(resistor_loop())
    assert a.ok
    (d,) = [d for d in a.diagnostics if d.code == "algebraic-loop"]
    assert d.severity == "warning"
    assert d.elements == ("R1",) and d.bonds == ("b2",) and "R1" in d.message
    assert a.causal.loop_resistors == ["R1"]
    assert [s.rule for s in a.causal.steps] == ["source", "storage-integral", "resistor"]
    assert all(s is not None for s in a.causal.strokes.values())
    (loop,) = a.system.loops
    assert loop.linear and len(loop.tears) == 1
    check_steps(a)


def test_purely_resistive_network_is_one_algebraic_loop():
    doc = model(
        [el("E", "Se", effort=1.0), el("J1", "1"), el("R1", "R"), el("J0", "0"), el("R2", "R"), el("R3", "R")],
        [
            bond("b1", "E", "J1"),
            bond("b2", "J1", "R1"),
            bond("b3", "J1", "J0"),
            bond("b4", "J0", "R2"),
            bond("b5", "J0", "R3"),
        ],
    )
    a = analysis(doc)
    assert a.ok and a.system.states == []
    assert [d.code for d in a.diagnostics] == ["algebraic-loop"]


def test_two_effort_sources_on_one_0_junction_conflict():
    doc = model(
        [el("E1", "Se", effort=1.0), el("E2", "Se", effort=2.0), el("J0", "0"), el("R1", "R")],
        [bond("b1", "E1", "J0"), bond("b2", "E2", "J0"), bond("b3", "J0", "R1")],
    )
    a = analysis(doc)
    assert not a.ok and a.system is None
    conflicts = [d for d in a.diagnostics if d.code == "causal-conflict"]
    assert len(conflicts) == 1, [d.message for d in a.diagnostics]
    (d,) = conflicts
    assert d.severity == "error"
    assert set(d.elements) == {"J0", "E1", "E2"} and set(d.bonds) == {"b1", "b2"}
    assert "0-junction J0" in d.message and "E1" in d.message and "E2" in d.message and "effort" in d.message
    assert d.hint
    assert not [d for d in a.diagnostics if d.code == "algebraic-loop"], "no loop reported for a conflict"
    with pytest.raises(bs.ModelError, match="J0"):
        bs.simulate(doc)


def test_two_flow_sources_on_one_1_junction_conflict():
    doc = model(
        [el("F1", "Sf", flow=1.0), el("F2", "Sf", flow=2.0), el("J", "1"), el("C1", "C")],
        [bond("b1", "F1", "J"), bond("b2", "F2", "J"), bond("b3", "J", "C1")],
    )
    a = analysis(doc)
    assert not a.ok
    (d,) = [d for d in a.diagnostics if d.code == "causal-conflict"]
    assert set(d.elements) == {"J", "F1", "F2"} and set(d.bonds) == {"b1", "b2"}
    assert "1-junction J" in d.message and "flow" in d.message


def test_conflict_through_a_transformer_names_the_source_and_the_transformer():
    doc = model(
        [
            el("E1", "Se", effort=1.0),
            el("E2", "Se", effort=2.0),
            el("T", "TF", modulus=2.0),
            el("J0", "0"),
            el("R1", "R"),
        ],
        [
            bond("b1", "E1", "J0"),
            bond("b2", "E2", "T", to_port="p1"),
            bond("b3", "T", "J0", from_port="p2"),
            bond("b4", "J0", "R1"),
        ],
    )
    a = analysis(doc)
    (d,) = [d for d in a.diagnostics if d.code == "causal-conflict"]
    assert "E2" in d.message and "E2" in d.elements and "T" in d.elements and d.bonds == ("b2",)


def test_flow_source_into_an_inertia_forces_derivative_causality():
    doc = model([el("F", "Sf", flow="sin(t)"), el("M", "I", inertance=2.0)], [bond("b1", "F", "M")])
    a = analysis(doc)
    assert a.causal.storage == {"M": "derivative"} and a.causality == {"b1": "from"}
    assert a.ok and a.system.states == []


@pytest.mark.parametrize("reverse", [False, True])
def test_strokes_are_reported_relative_to_the_bond_as_drawn(reverse):
    """Drawing a bond the other way (power direction) moves the stroke's end name, not its place."""
    b3 = bond("b3", "C1", "J") if reverse else bond("b3", "J", "C1")
    b1 = bond("b1", "J", "E") if reverse else bond("b1", "E", "J")
    doc = model(
        [el("E", "Se", effort=1.0), el("J", "1"), el("R1", "R"), el("C1", "C")],
        [b1, bond("b2", "J", "R1"), b3],
    )
    s = analysis(doc).causality
    at_junction = "from" if not reverse else "to"
    assert s["b1"] == ("to" if not reverse else "from")  # at J either way
    assert s["b3"] == at_junction  # C integral: J receives the effort either way


def test_paper_model_strokes_follow_fig_3():
    a = analysis(paper("string_tube_unlike"))
    assert a.ok and a.diagnostics == []
    assert set(a.causal.storage.values()) == {"integral"} and len(a.causal.storage) == 4
    s = a.causality
    assert s["b1"] == "to"  # tauA -> wA
    assert s["b2"] == "to" and s["b18"] == "to"  # JA, JP integral: strokes at the inertias
    assert s["b7"] == "from" and s["b14"] == "from"  # Ks1, Ks2 integral: strokes at ds1, ds2
    assert s["b6"] == "from" and s["b13"] == "from"  # the string junction sets the tension (e12 = F1)
    assert s["b8"] == "from" and s["b15"] == "from"  # Rs given the stretch rate
    assert s["b4"] == "from" and s["b10"] == "to"  # the pulleys impose torques on the joints
    assert [x.name for x in a.system.states] == ["JA.p", "JP.p", "Ks1.q", "Ks2.q", "thetaA", "thetaP"]


def test_assign_causality_is_a_pure_function_of_the_graph():
    graph = build_graph(rlc())
    one, two = assign_causality(graph), assign_causality(graph)
    assert one.strokes == two.strokes
    assert [s.to_dict() for s in one.steps] == [s.to_dict() for s in two.steps]


def test_an_unfinished_graph_still_reports_the_strokes_that_could_be_placed():
    doc = model([el("E", "Se", effort=1.0), el("J", "1"), el("C9", "C")], [bond("b1", "E", "J")], raw=True)
    a = bs.analyze(bs.parse_document(doc), use_cache=False)
    assert not a.ok and any(d.code == "dangling-port" and d.elements == ("C9",) for d in a.diagnostics)
    assert a.to_dict()["ok"] is False


def test_analysis_is_plain_json_for_the_editor():
    """Causality, steps, states, equations and diagnostics as JSON, for good and faulty models."""
    import json

    conflict = model(
        [el("E1", "Se", effort=1.0), el("E2", "Se", effort=2.0), el("J0", "0"), el("R1", "R")],
        [bond("b1", "E1", "J0"), bond("b2", "E2", "J0"), bond("b3", "J0", "R1")],
    )
    for doc in (rc(), two_capacitors(), resistor_loop(), paper("string_tube_unlike_rigid"), conflict):
        a = analysis(doc)
        d = json.loads(json.dumps(a.to_dict()))
        assert d["ok"] is a.ok
        assert d["causality"] == a.causality and set(d["causality"].values()) <= {"from", "to"}
        assert [s["index"] for s in d["steps"]] == list(range(len(d["steps"])))
        assert all(s["reason"] and s["rule"] in RULE_ORDER for s in d["steps"])
        assert all({"code", "message", "severity", "elements", "bonds"} <= set(x) for x in d["diagnostics"])
        if a.ok:
            assert [e["state"] for e in d["equations"]] == [s["name"] for s in d["states"]]
        else:
            assert d["equations"] == [] and d["diagnostics"]


@pytest.mark.parametrize("extra", [[], [el("J3", "1")]])
def test_bonds_closing_a_loop_of_1_junctions_are_refused_not_a_crash(extra):
    """Two bonds between the same two 1-junctions (or a ring of three) carry one flow and leave an
    effort around the loop that nothing fixes: refused with the junctions and bonds named."""
    ring = [el("J1", "1"), el("J2", "1")] + extra
    bonds = [bond("r1", "J1", "J2")]
    bonds += [bond("r2", "J2", "J3"), bond("r3", "J3", "J1")] if extra else [bond("r2", "J2", "J1")]
    doc = model(
        [el("E", "Se", effort="sin(t)"), el("R1", "R", effort_law="2*f + f**3"), el("C1", "C", stiffness=4.0), *ring],
        bonds + [bond("b1", "E", "J1"), bond("b2", "J2", "R1"), bond("b3", "J1", "C1")],
    )
    a = analysis(doc)  # never raises
    assert not a.ok
    (d,) = [d for d in a.errors if d.code == "undetermined-loop"]
    assert set(d.bonds) == {b["id"] for b in bonds}
    assert set(d.elements) == {e["id"] for e in ring} and "J1" in d.message and "r1" in d.message and d.hint
    with pytest.raises(bs.ModelError):
        bs.simulate(doc)


def test_two_bonds_between_two_0_junctions_under_one_effort_conflict():
    doc = model(
        [el("E", "Se", effort="sin(t)"), el("J1", "0"), el("J2", "0"), el("R1", "R"), el("C1", "C")],
        [
            bond("b1", "E", "J1"),
            bond("r1", "J1", "J2"),
            bond("r2", "J2", "J1"),
            bond("b2", "J2", "R1"),
            bond("b3", "J1", "C1"),
        ],
    )
    a = analysis(doc)
    conflicts = [d for d in a.errors if d.code == "causal-conflict"]
    assert conflicts and "J2" in conflicts[0].elements and set(conflicts[0].bonds) & {"r1", "r2"}
    assert "0-junction J2" in conflicts[0].message
    assert len(conflicts) == len(set(conflicts)), "no conflict is reported twice"
    assert not [d for d in a.diagnostics if d.code == "algebraic-loop"]


def test_a_source_equal_to_itself_is_refused():
    doc = model([el("E", "Se", effort="E.e"), el("R1", "R")], [bond("b1", "E", "R1")])
    a = analysis(doc)
    (d,) = [d for d in a.errors if d.code == "undetermined-loop"]
    assert d.bonds == ("b1",) and "E" in d.elements


def random_graph(rng):
    """A random bond graph: a tree (sometimes a ring) of junctions, some joined through two-ports,
    with random sources, storage and resistors (linear and nonlinear laws) on the junctions."""
    junctions = [f"J{i}" for i in range(rng.randint(1, 5))]
    elements = [el(j, rng.choice(["0", "1"])) for j in junctions]
    bonds: list[dict] = []

    def join(a, b, a_port=None, b_port=None):
        n = f"b{len(bonds) + 1}"
        if rng.random() < 0.5:
            bonds.append(bond(n, a, b, from_port=a_port, to_port=b_port))
        else:
            bonds.append(bond(n, b, a, from_port=b_port, to_port=a_port))

    for i in range(1, len(junctions)):
        j = junctions[rng.randrange(i)]
        if rng.random() < 0.4:
            kind = rng.choice(["TF", "GY", "MTF", "MGY", "NCTF"])
            params = {"modulus": "1 + 0.1*sin(t)" if kind.startswith("M") else rng.choice([2.0, 0.5, -1.5])}
            if kind == "NCTF":
                params["alpha"] = 0.5
            elements.append(el(f"T{i}", kind, **params))
            join(j, f"T{i}", b_port="p1")
            join(f"T{i}", junctions[i], a_port="p2")
        else:
            join(j, junctions[i])
    if len(junctions) > 2 and rng.random() < 0.3:
        join(junctions[0], junctions[-1])
    laws = {
        "Se": [{"effort": "1.0"}, {"effort": "sin(t)"}],
        "Sf": [{"flow": "cos(t)"}],
        "I": [{"inertance": 1.0}, {"inertance": 0.5}],
        "C": [{"compliance": 1.0}, {"stiffness": 4.0}, {"effort_law": "q + q**3"}],
        "R": [{"resistance": 1.0}, {"effort_law": "2*f + f**3"}, {"flow_law": "0.5*e"}],
    }
    for k in range(rng.randint(1, 6)):
        kind = rng.choice(["Se", "Sf", "I", "C", "R", "R", "C", "I"])
        elements.append(el(f"{kind}{k}", kind, initial=0.3 if kind in ("I", "C") else None, **rng.choice(laws[kind])))
        join(rng.choice(junctions), f"{kind}{k}")
    return model(elements, bonds)


def test_random_graphs_are_analysed_without_crashing_and_conserve_power():
    """Whatever is drawn, analyze returns diagnostics (it never raises), and a model it accepts
    either simulates with a zero power balance residual or is refused with a diagnostic."""
    import json
    import random

    rng = random.Random(20261213)
    outcomes = {"ok": 0, "refused": 0, "failed": 0}
    for _ in range(400):
        doc = random_graph(rng)
        a = bs.analyze(doc, use_cache=False)
        if not a.ok:
            assert a.errors and all(d.message for d in a.errors)
            outcomes["refused"] += 1
            continue
        try:
            r = bs.simulate(doc, t_end=1.0, points=11, time_budget=5.0, energy=True)
        except bs.ModelError as exc:
            assert exc.diagnostics and exc.diagnostics[0].code in ("loop-failed", "arithmetic", "integration-failed")
            outcomes["failed"] += 1
            continue
        pb = bs.power_balance(r)
        scale = max(1.0, max(float(np.max(np.abs(v))) for v in pb.values()))
        assert np.max(np.abs(pb["residual"])) < 1e-8 * scale
        eb = bs.energy_balance(r)  # integrated by the solver: closes to its tolerance
        assert np.max(np.abs(eb["error"])) < 1e-6 * max(1.0, float(np.max(np.abs(eb["supplied"]))))
        json.dumps(a.to_dict())  # the editor's view of it, LaTeX included
        outcomes["ok"] += 1
    assert outcomes["ok"] > 150 and outcomes["refused"] > 50, outcomes
