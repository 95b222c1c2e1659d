"""State equations: the compiled right-hand side against the paper's eqs. 15-19 written by hand,
ordered assignments, symbolic parameters, LaTeX, elimination of derivative causality (reflected
inertia), tearing of algebraic loops and refusals of what cannot be eliminated or inverted."""

from __future__ import annotations

import numpy as np
import pytest
from engine_helpers import bond, dc_motor, el, model, oscillator, paper, paper_data, rc, resistor_loop, rlc

import bondstudio as bs
from bondstudio.core import expressions as ex
from bondstudio.pipeline.analysis import topology_key
from bondstudio.pipeline.equations import Loop
from bondstudio.solving.simulate import parameter_values


def rhs_of(doc, overrides=None):
    """The compiled rhs(t, x) with the document's parameter values, and the state names."""
    a = bs.analyze(doc)
    a.raise_for_errors()
    values = parameter_values(doc, a.system.parameters, overrides)
    rhs, _ = a.compiled.make(tuple(values[n] for n in a.system.parameters))
    return rhs, [s.name for s in a.system.states], values


def paper_rates(x: dict[str, float], P: dict[str, float], t: float, like: bool) -> dict[str, float]:
    """Eqs. 4-19 of the paper, with the tension-only strings of eq. 13, written out by hand."""
    s = 1.0 if like else -1.0  # sign of the passive pulley moduli of string 1 (like flips them)
    wA, wP = x["JA.p"] / P["JA"], x["JP.p"] / P["JP"]
    ds1 = P["r1A"] * wA - s * P["r1P"] * wP  # (9): r1A wA + r1P wP for unlike
    ds2 = -P["r2A"] * wA + s * P["r2P"] * wP  # (10)
    F1 = max(0.0, P["Ks1"] * x["Ks1.q"] + P["Rs1"] * ds1)  # (11), (13)
    F2 = max(0.0, P["Ks2"] * x["Ks2.q"] + P["Rs2"] * ds2)  # (12), (13)
    tau = P["tau0"] * np.sin(np.pi * t)
    # the passive joint's stop (issue #15, not in the paper): a damped spring beyond its range
    th = x["thetaP"]
    stop = 0.0
    if th < P["thetaP_min"]:
        stop = P["Kstop"] * (P["thetaP_min"] - th) - P["Rstop"] * wP
    elif th > P["thetaP_max"]:
        stop = P["Kstop"] * (P["thetaP_max"] - th) - P["Rstop"] * wP
    return {
        "JA.p": tau - P["RjointA"] * wA - P["r1A"] * F1 + P["r2A"] * F2,  # (15)
        "JP.p": -P["RjointP"] * wP + s * (P["r1P"] * F1 - P["r2P"] * F2) + stop,  # (16)
        "Ks1.q": ds1,  # (17)
        "Ks2.q": ds2,  # (18)
        "thetaA": wA,  # (19)
        "thetaP": wP,
    }


@pytest.mark.parametrize(
    "name, like",
    [("string_tube_unlike", False), ("string_tube_unlike_pretensioned", False), ("string_tube_like", True)],
)
def test_compiled_rhs_of_the_paper_models_is_eqs_15_to_19(name, like):
    doc = paper(name)
    rng = np.random.default_rng(3)
    for overrides in (None, {"r1A": 0.012, "r2A": 0.008, "r1P": 0.015, "r2P": 0.011, "Rs2": 40.0, "Ks1": 3e4}):
        rhs, names, P = rhs_of(doc, overrides)
        assert names == ["JA.p", "JP.p", "Ks1.q", "Ks2.q", "thetaA", "thetaP"]
        for _ in range(40):
            x = dict(
                zip(
                    names,
                    [
                        rng.normal(0, 3e-5),
                        rng.normal(0, 3e-5),
                        rng.normal(0, 3e-7),
                        rng.normal(0, 3e-7),
                        rng.uniform(0, 3),
                        rng.uniform(0, 3),
                    ],
                )
            )
            t = float(rng.uniform(0, 2))
            got = rhs(t, np.array([x[n] for n in names]))
            want = paper_rates(x, P, t, like)
            for n, g in zip(names, got):
                assert g == pytest.approx(want[n], rel=1e-12, abs=1e-18), (n, overrides)


def test_rigid_strings_reflect_the_passive_inertia_onto_the_active_joint():
    """(JA + n^2 JP) dwA/dt = tauA - (RjA + n^2 RjP) wA, with n = r1A/r1P, and wP = -n wA (unlike)."""
    doc = paper("string_tube_unlike_rigid")
    rng = np.random.default_rng(5)
    for overrides in (None, {"r1A": 0.02, "JP": 3e-5, "RjointP": 5e-4}):
        rhs, names, P = rhs_of(doc, overrides)
        assert names == ["JA.p", "thetaA", "thetaP"]
        n = P["r1A"] / P["r1P"]
        for _ in range(20):
            p, t = rng.normal(0, 3e-5), float(rng.uniform(0, 2))
            wA = p / P["JA"]
            dwA = (P["tau0"] * np.sin(np.pi * t) - (P["RjointA"] + n * n * P["RjointP"]) * wA) / (
                P["JA"] + n * n * P["JP"]
            )
            got = rhs(t, np.array([p, 1.0, 2.0]))
            assert got[0] == pytest.approx(P["JA"] * dwA, rel=1e-12, abs=1e-20)
            assert got[1] == pytest.approx(wA, rel=1e-13)
            assert got[2] == pytest.approx(-n * wA, rel=1e-13)


def all_models():
    return [rc(), rlc(), oscillator(b=0.2), dc_motor()] + [
        paper(n)
        for n in (
            "string_tube_unlike",
            "string_tube_like",
            "string_tube_unlike_pretensioned",
            "string_tube_unlike_rigid",
        )
    ]


@pytest.mark.parametrize("index", range(8))
def test_assignments_are_in_dependency_order(index):
    system = bs.analyze(all_models()[index]).system
    known = {"t"} | {s.key for s in system.states} | {"par:" + p for p in system.parameters}
    for block in system.order:
        if isinstance(block, str):
            missing = ex.variables(system.assignments[block]) - known
            assert not missing, (block, missing)
            known.add(block)
        else:
            assert isinstance(block, Loop)
            members = set(block.tears) | set(block.order)
            for k in members:
                assert not ex.variables(system.assignments[k]) - known - members, k
            known |= members
    for st in system.states:
        assert system.key_of(st.rate) in known


def test_parameters_stay_symbols_so_one_system_serves_every_value():
    data = paper_data("string_tube_unlike")
    other = paper_data("string_tube_unlike")
    other["parameters"]["Ks1"]["value"] = 123.0
    other["parameters"]["JA"]["value"] = 4e-5
    other["name"] = "renamed"
    other["layout"] = {}
    one, two = bs.parse_document(data), bs.parse_document(other)
    assert topology_key(one) == topology_key(two)
    s1 = bs.analyze(one, use_cache=False).system
    s2 = bs.analyze(two, use_cache=False).system
    assert s1.assignments == s2.assignments
    numbers = {n.value for tree in s1.assignments.values() for n in ex.walk(tree) if isinstance(n, ex.Num)}
    assert not numbers & {1e5, 1e-5, 1.2e-5, 100.0, 0.01, 1e-4}, "no parameter value is baked into the equations"


def test_topology_changes_change_the_key():
    data = paper_data("string_tube_unlike")
    base = topology_key(bs.parse_document(data))
    data["elements"][0]["parameters"]["effort"] = "tau0*cos(pi*t)"
    assert topology_key(bs.parse_document(data)) != base
    data = paper_data("string_tube_unlike")
    data["bonds"][1]["from"], data["bonds"][1]["to"] = data["bonds"][1]["to"], data["bonds"][1]["from"]
    assert topology_key(bs.parse_document(data)) != base


def test_latex_state_equations_read_like_the_paper():
    system = bs.analyze(paper("string_tube_unlike")).system
    equations, definitions = system.latex
    by_state = {e["state"]: e["latex"] for e in equations}
    assert list(by_state) == ["JA.p", "JP.p", "Ks1.q", "Ks2.q", "thetaA", "thetaP"]
    ja = by_state["JA.p"]
    assert ja.startswith(r"\dot{p}_{JA} = ")
    for symbol in (r"\tau_{0} \sin\left(\pi t\right)", "R_{jointA}", "r_{1A}", "r_{2A}", "F_{1}", "F_{2}"):
        assert symbol in ja, (symbol, ja)
    assert "r_{1P}" in by_state["JP.p"] and "R_{jointP}" in by_state["JP.p"]
    assert "r_{1A}" in by_state["Ks1.q"] and "r_{1P}" in by_state["Ks1.q"]
    assert "r_{2A}" in by_state["Ks2.q"] and "r_{2P}" in by_state["Ks2.q"]
    # the signs of eqs. 15-18 (unlike configuration)
    assert r"- R_{jointA} \omega_{A}" in ja and "- r_{1A} F_{1}" in ja and "+ r_{2A} F_{2}" in ja  # (15)
    jp = by_state["JP.p"]
    assert (
        jp.split(" = ")[1].startswith(r"-R_{jointP} \omega_{P}") and "- r_{1P} F_{1}" in jp and "+ r_{2P} F_{2}" in jp
    )  # (16)
    assert by_state["Ks1.q"].split(" = ")[1] == r"r_{1A} \omega_{A} + r_{1P} \omega_{P}"  # (17)
    assert by_state["Ks2.q"].split(" = ")[1] == r"-r_{2A} \omega_{A} - r_{2P} \omega_{P}"  # (18)
    assert by_state["thetaA"].startswith(r"\dot{\theta}_{A} = ")
    names = {d["name"] for d in definitions}
    assert {"F_{1}", "F_{2}"} <= names, "the string tensions are defined once and used by name"
    f1 = next(d["latex"] for d in definitions if d["name"] == "F_{1}")
    assert r"\max" in f1 and "K_{s1}" in f1 and "R_{s1}" in f1


def test_rc_equation_is_the_textbook_one():
    system = bs.analyze(rc()).system
    (eq,) = system.latex[0]
    assert eq["state"] == "C1.q"
    assert eq["latex"].startswith(r"\dot{q}_{C1} = ")
    assert r"\frac{q_{C1}}{C}" in eq["latex"] and "R" in eq["latex"]


def test_dc_motor_equations_couple_through_the_motor_constant():
    rhs, names, P = rhs_of(dc_motor())
    lam, h = 0.3, 0.02
    i, w = lam / P["La"], h / P["J"]
    got = rhs(0.0, np.array([lam, h]))
    assert got[0] == pytest.approx(P["V"] - P["Ra"] * i - P["K"] * w, rel=1e-14)
    assert got[1] == pytest.approx(P["K"] * i - P["B"] * w, rel=1e-14)


def test_a_nonlinear_law_that_cannot_be_inverted_for_its_causality_is_refused():
    # In a series RC the resistor is given the effort (conductance): an effort law f**3 must be inverted.
    doc = model(
        [el("E", "Se", effort=1.0), el("J", "1"), el("R1", "R", effort_law="f**3"), el("C1", "C")],
        [bond("b1", "E", "J"), bond("b2", "J", "R1"), bond("b3", "J", "C1")],
    )
    a = bs.analyze(doc, use_cache=False)
    (d,) = [d for d in a.errors if d.code == "law-not-invertible"]
    assert d.elements == ("R1",) and d.field == "elements[2].parameters.effort_law" and "flow_law" in d.hint


def test_an_affine_law_is_inverted_exactly():
    # effort_law 4*f + 0.5 given effort: f = (e - 0.5)/4; with C at q = 0 the current is (1 - 0.5)/4.
    doc = model(
        [el("E", "Se", effort=1.0), el("J", "1"), el("R1", "R", effort_law="4*f + 0.5"), el("C1", "C", compliance=1.0)],
        [bond("b1", "E", "J"), bond("b2", "J", "R1"), bond("b3", "J", "C1")],
    )
    rhs, names, _ = rhs_of(doc)
    assert rhs(0.0, np.array([0.0]))[0] == pytest.approx(0.125, rel=1e-15)
    assert rhs(0.0, np.array([0.3]))[0] == pytest.approx((1.0 - 0.3 - 0.5) / 4, rel=1e-14)


def test_linear_algebraic_loop_is_torn_and_solved_exactly():
    rhs, names, P = rhs_of(resistor_loop())
    # Thevenin: the C branch sees V R2/(R1+R2) behind R1 || R2, in series with R3
    vth = P["V"] * P["R2"] / (P["R1"] + P["R2"])
    rth = P["R1"] * P["R2"] / (P["R1"] + P["R2"])
    for q in (0.0, 0.2, -0.7):
        assert rhs(0.0, np.array([q]))[0] == pytest.approx((vth - q / P["C"]) / (rth + P["R3"]), rel=1e-12)


def test_nonlinear_algebraic_loop_is_reported_and_solved_by_newton():
    from scipy.optimize import brentq

    doc = resistor_loop("a*f + b*f**3", {"V": 2.0, "a": 1.0, "b": 0.5, "R2": 3.0, "R3": 1.5, "C": 0.5})
    a = bs.analyze(doc, use_cache=False)
    assert a.ok and a.causal.resistors["R1"] == "resistance"
    (info,) = [d for d in a.diagnostics if d.code == "nonlinear-algebraic-loop"]
    assert info.severity == "info" and "R1" in info.elements
    assert [loop.linear for loop in a.system.loops] == [False]
    rhs, names, P = rhs_of(doc)
    for q in (0.0, 0.4, -0.3):
        uc = q / P["C"]

        def residual(u):  # u: the 0-junction's effort; KCL at it
            i = brentq(lambda i: P["a"] * i + P["b"] * i**3 - (P["V"] - u), -100, 100)
            return i - u / P["R2"] - (u - uc) / P["R3"]

        u = brentq(residual, -10, 10)
        assert rhs(0.0, np.array([q]))[0] == pytest.approx((u - uc) / P["R3"], rel=1e-9)


def test_elements_laws_use_their_own_power_in_orientation():
    """Inside a law, f is the element's own flow (power in): drawing its bond outward changes nothing."""

    def build(outward: bool):
        b2 = bond("b2", "R1", "J") if outward else bond("b2", "J", "R1")
        return model(
            [el("E", "Se", effort=2.0), el("J", "1"), el("R1", "R", effort_law="3*f"), el("M", "I", inertance=1.5)],
            [bond("b1", "E", "J"), b2, bond("b3", "J", "M")],
            outputs={"fR": "R1.f", "eR": "R1.e"},
        )

    ri, _, _ = rhs_of(build(False))
    ro, _, _ = rhs_of(build(True))
    for p in (0.0, 0.7, -1.1):
        assert ri(0.0, np.array([p]))[0] == pytest.approx(2.0 - 3.0 * p / 1.5, rel=1e-14)
        assert ro(0.0, np.array([p]))[0] == pytest.approx(2.0 - 3.0 * p / 1.5, rel=1e-14)
    # ... while R1.e, R1.f in an output are the bond's variables as drawn: on a 1-junction every
    # bond carries the common flow, so drawing the bond outward flips the sign of its effort
    r_in = bs.simulate(build(False), t_end=0.5, points=5)
    r_out = bs.simulate(build(True), t_end=0.5, points=5)
    np.testing.assert_allclose(r_out["fR"], r_in["fR"], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(r_out["eR"], -r_in["eR"], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(r_in["eR"], 3 * r_in["fR"], rtol=1e-12, atol=1e-15)
    assert np.all(r_in["b2.P"] >= -1e-15) and np.all(r_out["b2.P"] <= 1e-15), "power flows into the resistor"
