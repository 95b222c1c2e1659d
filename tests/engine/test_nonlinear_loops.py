"""Issue #18: nonlinear laws in algebraic loops are used as written, a nonlinear storage element in
derivative causality is solved for its state, and the reduced equations read as a student writes
them. Each simulation is compared with the reduced ODE derived by hand (scipy's solve_ivp, the
algebraic part by brentq), not with the engine's own equations."""

from __future__ import annotations

import numpy as np
import pytest
from engine_helpers import bond, el, model, paper
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import bondstudio as bs
from bondstudio.core import expressions as ex
from bondstudio.solving.simulate import parameter_values

# -- nonlinear laws in an algebraic loop ---------------------------------------------------------


def rr_loop(r1: dict, r2: dict):
    """Se -> 1 (R1) -> 0 (R2) -> 1 (R3, C1): R1 and R2 meet with no storage between them."""
    return model(
        [
            el("E", "Se", effort="V"),
            el("J1", "1"),
            el("R1", "R", **r1),
            el("J0", "0"),
            el("R2", "R", **r2),
            el("J2", "1"),
            el("R3", "R", resistance="R3"),
            el("C1", "C", compliance="C"),
        ],
        [
            bond("b1", "E", "J1"),
            bond("b2", "J1", "R1"),
            bond("b3", "J1", "J0"),
            bond("b4", "J0", "R2"),
            bond("b5", "J0", "J2"),
            bond("b6", "J2", "R3"),
            bond("b7", "J2", "C1"),
        ],
        parameters={"V": 2.0, "R3": 1.5, "C": 0.5},
    )


def test_a_loop_of_a_flow_law_and_an_effort_law_uses_both_as_written_and_matches_the_hand_reference():
    # R1 is given as f = g(e), R2 as e = h(f): SCAP's old first choice (R1 in resistance) needed
    # g inverted and was refused; R1 in conductance and R2 in resistance need no inversion.
    doc = rr_loop({"flow_law": "e + e**3"}, {"effort_law": "2*f + f**3"})
    a = bs.analyze(doc, use_cache=False)
    assert a.ok, a.errors
    assert a.causal.resistors["R1"] == "conductance" and a.causal.resistors["R2"] == "resistance"
    assert not [d for d in a.diagnostics if d.code in ("law-not-invertible", "loop-law-form")]
    steps = [st.reason for st in a.causal.steps if st.element == "R1"]
    assert steps and "flow_law is written for" in steps[0]

    V, R3, C = 2.0, 1.5, 0.5

    def g(e):  # R1: its flow from the effort across it
        return e + e**3

    def h(f):  # R2: its effort (the 0-junction's) from its flow
        return 2 * f + f**3

    def rate(t, y):
        uc = y[0] / C
        # u: the 0-junction's effort. R1 carries g(V - u), R3 (u - uc)/R3, R2 the rest, at effort h(.)
        u = brentq(lambda u: h(g(V - u) - (u - uc) / R3) - u, -50.0, 50.0, xtol=1e-14)
        return [(u - uc) / R3]

    ts = np.linspace(0.0, 2.0, 21)
    ref = solve_ivp(rate, (0.0, 2.0), [0.0], t_eval=ts, rtol=1e-11, atol=1e-13)
    r = bs.simulate(doc, t_end=2.0, points=21)
    np.testing.assert_allclose(r.t, ts)
    assert r["C1.q"][-1] > 0.5  # it charges well away from the start
    np.testing.assert_allclose(r["C1.q"], ref.y[0], rtol=1e-6, atol=1e-9)
    # R1's law holds as written along the run: its flow is g(its effort)
    np.testing.assert_allclose(r["b2.f"], g(r["b2.e"]), rtol=1e-8, atol=1e-12)


def test_the_effort_law_first_loop_keeps_its_assignment():
    # R1 as e = h(f) and R2 as f = g(e): the old first choice already honoured both; it stays.
    doc = rr_loop({"effort_law": "f + f**3"}, {"flow_law": "e + e**3"})
    a = bs.analyze(doc, use_cache=False)
    assert a.ok and a.causal.resistors["R1"] == "resistance" and a.causal.resistors["R2"] == "conductance"


def test_when_no_assignment_uses_every_law_as_written_the_refusal_names_the_loop():
    # Se -> 1 with R1, R2 and C1: the 1-junction takes its flow from exactly one of the resistors,
    # so one of two effort laws must give the flow (be inverted) whichever is chosen.
    doc = model(
        [
            el("E", "Se", effort=1.0),
            el("J", "1"),
            el("R1", "R", effort_law="f + f**3"),
            el("R2", "R", effort_law="2*f + f**5"),
            el("C1", "C", compliance=1.0),
        ],
        [bond("b1", "E", "J"), bond("b2", "J", "R1"), bond("b3", "J", "R2"), bond("b4", "J", "C1")],
    )
    a = bs.analyze(doc, use_cache=False)
    assert not a.ok
    (loop,) = [d for d in a.diagnostics if d.code == "loop-law-form"]
    assert set(loop.elements) == {"R1", "R2"} and "effort_law" in loop.message
    (err,) = [d for d in a.errors if d.code == "law-not-invertible"]
    assert err.elements[0] in {"R1", "R2"} and err.elements[0] in loop.elements[:1]


# -- a nonlinear storage element in derivative causality -------------------------------------------


def parallel_cs(first: dict, second: dict):
    """Se -> 1 (R1) -> 0 (C1, C2): two compliances in parallel, one of them in derivative causality."""
    return model(
        [
            el("E", "Se", effort="V"),
            el("J1", "1"),
            el("R1", "R", resistance="R"),
            el("J0", "0"),
            el("C1", "C", **first),
            el("C2", "C", **second),
        ],
        [
            bond("b1", "E", "J1"),
            bond("b2", "J1", "R1"),
            bond("b3", "J1", "J0"),
            bond("b4", "J0", "C1"),
            bond("b5", "J0", "C2"),
        ],
        parameters={"V": 1.5, "R": 0.5, "Cl": 0.8, "k3": 2.0},
    )


def parallel_reference(ts: np.ndarray, Cl: float, k3: float, V: float, R: float) -> tuple[np.ndarray, np.ndarray]:
    """The hand-reduced ODE of the parallel C's: the total charge Q = q1 + q2 is the one state;
    the common effort e solves Cl e + q2(e) = Q with e = q2 + k3 q2^3, and dQ/dt = (V - e) / R."""

    def q2_of(Q):
        return brentq(lambda q2: Cl * (q2 + k3 * q2**3) + q2 - Q, -50.0, 50.0, xtol=1e-15)

    def rate(t, y):
        q2 = q2_of(y[0])
        return [(V - (q2 + k3 * q2**3)) / R]

    sol = solve_ivp(rate, (ts[0], ts[-1]), [0.0], t_eval=ts, rtol=1e-11, atol=1e-13)
    q2 = np.array([q2_of(Q) for Q in sol.y[0]])
    return sol.y[0] - q2, q2  # q1, q2


@pytest.mark.parametrize("cubic_first", [False, True])
def test_a_cubic_compliance_in_parallel_simulates_against_the_hand_reduced_ode(cubic_first):
    linear, cubic = {"compliance": "Cl"}, {"effort_law": "q + k3*q**3"}
    doc = parallel_cs(cubic, linear) if cubic_first else parallel_cs(linear, cubic)
    a = bs.analyze(doc, use_cache=False)
    assert a.ok, a.errors
    lin_id, cub_id = ("C2", "C1") if cubic_first else ("C1", "C2")
    # SCAP takes the first one in integral causality: the cubic one is the derivative one unless first
    assert a.causal.storage[cub_id] == ("integral" if cubic_first else "derivative")
    assert not [d for d in a.diagnostics if d.code == "nonlinear-derivative-storage"]
    ts = np.linspace(0.0, 3.0, 31)
    r = bs.simulate(doc, t_end=3.0, points=31)
    q_lin, q_cub = parallel_reference(ts, Cl=0.8, k3=2.0, V=1.5, R=0.5)
    assert q_cub[-1] > 0.3 and q_lin[-1] > 0.5
    # the derivative-causality element's state and effort are in the result, as the integral one's
    np.testing.assert_allclose(r[f"{lin_id}.q"], q_lin, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(r[f"{cub_id}.q"], q_cub, rtol=1e-6, atol=1e-9)
    e_cub = r["b5.e"] if not cubic_first else r["b4.e"]
    np.testing.assert_allclose(e_cub, q_cub + 2.0 * q_cub**3, rtol=1e-6, atol=1e-9)
    # the common effort is the linear one's too: q1 = Cl e
    np.testing.assert_allclose(r[f"{lin_id}.q"], 0.8 * e_cub, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("method", ["Radau", "BDF", "RK45"])
def test_the_solved_state_serves_every_integrator(method):
    # the implicit ones differentiate the rates through the solved state (the analytic Jacobian)
    doc = parallel_cs({"compliance": "Cl"}, {"effort_law": "q + k3*q**3"})
    ts = np.linspace(0.0, 3.0, 31)
    q_lin, q_cub = parallel_reference(ts, Cl=0.8, k3=2.0, V=1.5, R=0.5)
    r = bs.simulate(doc, t_end=3.0, points=31, method=method, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(r["C2.q"], q_cub, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(r["C1.q"], q_lin, rtol=1e-6, atol=1e-8)


def test_a_nonlinear_inertia_in_derivative_causality_simulates_against_the_hand_reduced_ode():
    # Se -> 1 (M1 linear, M2 with v = p + k3 p^3, damper b): one velocity, the total momentum P the state
    doc = model(
        [
            el("F", "Se", effort="F0"),
            el("J", "1"),
            el("M1", "I", inertance="m1"),
            el("M2", "I", flow_law="p + k3*p**3"),
            el("B", "R", resistance="b"),
        ],
        [bond("b1", "F", "J"), bond("b2", "J", "M1"), bond("b3", "J", "M2"), bond("b4", "J", "B")],
        parameters={"F0": 2.0, "m1": 0.7, "k3": 1.5, "b": 0.4},
    )
    a = bs.analyze(doc, use_cache=False)
    assert a.ok and a.causal.storage == {"M1": "integral", "M2": "derivative"}
    F0, m1, k3, b = 2.0, 0.7, 1.5, 0.4

    def p2_of(P):  # m1 v + p2 = P with v = p2 + k3 p2^3
        return brentq(lambda p2: m1 * (p2 + k3 * p2**3) + p2 - P, -50.0, 50.0, xtol=1e-15)

    def rate(t, y):
        p2 = p2_of(y[0])
        return [F0 - b * (p2 + k3 * p2**3)]

    ts = np.linspace(0.0, 3.0, 31)
    ref = solve_ivp(rate, (0.0, 3.0), [0.0], t_eval=ts, rtol=1e-11, atol=1e-13)
    p2 = np.array([p2_of(P) for P in ref.y[0]])
    r = bs.simulate(doc, t_end=3.0, points=31)
    assert p2[-1] > 1.0
    np.testing.assert_allclose(r["M2.p"], p2, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(r["M1.p"], ref.y[0] - p2, rtol=1e-6, atol=1e-9)
    _, definitions = a.system.latex
    by_name = {d["name"]: d["latex"] for d in definitions}
    assert by_name["p_{M2}"].startswith(r"p_{M2} + k_{3} p_{M2}^{3} = f_{J} ")


def test_the_cubic_compliance_in_derivative_causality_shows_the_constraint_it_solves():
    doc = parallel_cs({"compliance": "Cl"}, {"effort_law": "q + k3*q**3"})
    equations, definitions = bs.analyze(doc, use_cache=False).system.latex
    by_name = {d["name"]: d["latex"] for d in definitions}
    assert by_name["e_{J0}"] == r"e_{J0} = \frac{q_{C1}}{C_{l}}"
    assert by_name["q_{C2}"].startswith(r"q_{C2} + k_{3} q_{C2}^{3} = e_{J0} "), by_name
    assert "at every step" in by_name["q_{C2}"]
    # its rate, solved from k3 3 q^2 dq + dq = d(q1/Cl): no dq on the right any more
    rate = by_name[r"\dot{q}_{C2}"]
    assert rate.count(r"\dot{q}_{C2}") == 1, rate
    (eq,) = equations
    assert eq["latex"] == r"\dot{q}_{C1} = f_{J1} - \dot{q}_{C2}"


def test_a_derivative_storage_whose_law_does_not_read_its_state_is_refused_saying_why():
    doc = parallel_cs({"compliance": "Cl"}, {"effort_law": "V"})
    a = bs.analyze(doc, use_cache=False)
    (d,) = [d for d in a.errors if d.code == "nonlinear-derivative-storage"]
    assert d.elements == ("C2",) and d.field == "elements[5].parameters.effort_law"
    assert "does not read its state q" in d.message and "compliance" in d.hint


# -- readable reduced equations -----------------------------------------------------------------


def fluid_piston():
    """A fluid line (inertance If, resistance Rf) driving a piston of area A on a mass m with a
    damper b: the mass is in derivative causality, its inertia reflected onto the fluid's."""
    return model(
        [
            el("P", "Se", effort="P0"),
            el("J1", "1"),
            el("Lf", "I", inertance="If"),
            el("Rf", "R", resistance="Rf"),
            el("T", "TF", modulus="A"),
            el("J2", "1"),
            el("M", "I", inertance="m"),
            el("B", "R", resistance="b"),
        ],
        [
            bond("b1", "P", "J1"),
            bond("b2", "J1", "Lf"),
            bond("b3", "J1", "Rf"),
            bond("b4", "J1", "T", to_port="p1"),
            bond("b5", "T", "J2", from_port="p2"),
            bond("b6", "J2", "M"),
            bond("b7", "J2", "B"),
        ],
        parameters={"P0": 1.0, "If": 2.0, "A": 0.5, "m": 3.0, "Rf": 0.1, "b": 0.2},
    )


def test_the_fluid_pistons_reduced_equation_shows_the_reflected_inertia():
    a = bs.analyze(fluid_piston(), use_cache=False)
    assert a.causal.storage["M"] == "derivative"
    (eq,) = a.system.latex[0]
    text = eq["latex"]
    assert text.startswith(r"\dot{p}_{Lf} = \frac{")
    assert r"{I_{f} + A^{2} m}" in text, text  # the (If + A^2 m) factor, as a student writes it
    assert r"\dot{p}_{Lf}" not in text.split(" = ", 1)[1], "the rate no longer appears on its own right side"
    for d in a.system.latex[1]:
        assert "solved with its loop" not in d["latex"], d


def test_the_pistons_displayed_equation_means_what_the_compiled_one_computes():
    # (If + A^2 m) dp/dt = If (P0 - (Rf + A^2 b) p / If), evaluated from the LaTeX's own tree
    doc = fluid_piston()
    a = bs.analyze(doc, use_cache=False)
    values = parameter_values(doc, a.system.parameters)
    rhs, _ = a.compiled.make(tuple(values[n] for n in a.system.parameters))
    P = values
    for p in (0.0, 0.3, -1.2):
        want = P["If"] * (P["P0"] - (P["Rf"] + P["A"] ** 2 * P["b"]) * p / P["If"]) / (P["If"] + P["A"] ** 2 * P["m"])
        assert rhs(0.0, np.array([p]))[0] == pytest.approx(want, rel=1e-12)


def test_solved_for_writes_an_affine_loop_over_one_denominator():
    z, A, m, If, c = (ex.Var(k) for k in ("z", "par:A", "par:m", "par:If", "c"))
    tree = ex.sub(c, ex.mul(A, ex.div(ex.mul(m, ex.mul(A, z)), If)))  # z = c - A (m A z / If)
    solved = ex.solved_for(tree, "z")
    assert solved is not None
    values = {"par:A": 0.5, "par:m": 3.0, "par:If": 2.0, "c": 0.7}
    got = ex.evaluate(solved, values.__getitem__)
    assert got == pytest.approx(0.7 * 2.0 / (2.0 + 0.25 * 3.0), rel=1e-14)
    names = {"par:A": "A", "par:m": "m", "par:If": "I_{f}", "c": "c"}
    assert ex.to_latex(solved, names.__getitem__) == r"\frac{I_{f} c}{I_{f} + A^{2} m}"
    assert ex.solved_for(ex.mul(z, z), "z") is None  # not affine
    assert ex.solved_for(ex.add(z, c), "z") is None  # z = z + c: no solution to write


def test_a_compliance_given_as_one_over_k_prints_as_k_q():
    doc = model(
        [el("F", "Se", effort="F0"), el("J", "1"), el("M", "I", inertance="m"), el("K", "C", compliance="1/k")],
        [bond("b1", "F", "J"), bond("b2", "J", "M"), bond("b3", "J", "K")],
        parameters={"F0": 1.0, "m": 1.0, "k": 4.0},
    )
    by_state = {e["state"]: e["latex"] for e in bs.analyze(doc, use_cache=False).system.latex[0]}
    assert by_state["M.p"] == r"\dot{p}_{M} = F_{0} - k q_{K}"
    q, k = ex.Var("q"), ex.Var("k")
    assert ex.to_latex(ex.div(q, ex.div(ex.ONE, k)), lambda key: key) == "k q"


LIBRARY = [
    "string_tube_unlike",
    "string_tube_like",
    "string_tube_unlike_pretensioned",
    "string_tube_unlike_rigid",
    "string_tube_unlike_coulomb",
    "active_prosthesis",
    "grasp_like_I2_T1",
    "multi_active_one_passive",
    "rigid_body",
    "two_link_finger",
]


@pytest.mark.parametrize("name", LIBRARY)
def test_a_library_models_displayed_state_equations_compute_its_rates(name):
    """The displayed (possibly solved) state equations, evaluated as trees, give the compiled
    right-hand side's rates: the reading forms change how the equations look, not what they say."""
    doc = paper(name)
    graph, system, compiled = bs.analyze(doc).simulable()
    values = parameter_values(graph.doc, system.parameters)
    rhs, point = compiled.make(tuple(values[n] for n in system.parameters))
    rng = np.random.default_rng(7)
    x = rng.normal(0.0, 1e-3, len(system.states))
    rates = rhs(0.3, x)
    assert np.all(np.isfinite(rates))
    # every variable at that point, by key, so the displayed trees can be evaluated
    known = dict(zip(compiled.value_keys, point(0.3, x)))
    known.update({st.key: float(v) for st, v in zip(system.states, x)})
    known.update({"par:" + n: float(values[n]) for n in system.parameters})
    known["t"] = 0.3
    equations, _ = system.latex
    assert [e["state"] for e in equations] == [st.name for st in system.states]
    for loop in system.loops:
        if loop.linear and len(loop.tears) == 1:
            (tear,) = loop.tears
            solved = ex.solved_for(_inlined_tree(system, tear), tear)
            if solved is not None:
                assert ex.evaluate(solved, known.__getitem__) == pytest.approx(known[tear], rel=1e-9, abs=1e-12)


def _inlined_tree(system, key: str):
    """The tear's assignment with its loop's other members substituted, as the display reads it."""
    members = {k for loop in system.loops for k in loop.order}

    def rep(n):
        if isinstance(n, ex.Var) and n.key in members:
            return ex.substitute(system.assignments[n.key], rep)
        return None

    return ex.substitute(system.assignments[key], rep)


def test_the_parallel_cs_linearise_through_the_solved_state():
    """At q = 0 the cubic law's slope is 1: dq1/dt = -q1 / (R (Cl + 1)), the two in parallel."""
    from bondstudio.analyses.linearize import linearize

    lin = linearize(parallel_cs({"compliance": "Cl"}, {"effort_law": "q + k3*q**3"}))
    np.testing.assert_allclose(lin.A, [[-1.0 / (0.5 * (0.8 + 1.0))]], rtol=1e-6)


def test_newton_on_one_unknown_takes_the_matrix_forms_steps():
    """The float path for one unknown lands where the numpy matrix path does, from the same guess,
    on smooth, flat-start and clipped residuals, and fails where it fails (a clipped law from too
    far out, a residual with no root)."""
    from bondstudio.pipeline.compiler import LoopSolveError, _solve_newton, _solve_newton_matrix

    blocks = {
        "cubic": lambda z: ((1.2 - z - 2.0 * z**3,), (z, z * z)),
        "flat near 0": lambda z: ((-0.5 if abs(z) < 0.005 else z - 0.5,), (z,)),
        "clipped": lambda z: ((min(max(z, -1.0), 1.0) * 3.0 + 0.25 * z - 0.7,), (z,)),
        "exp": lambda z: ((np.exp(z) - 3.0,), (z,)),
        "no root": lambda z: ((z * z + 1.0,), (z,)),
    }

    def outcome(solve, block, start):
        guess = [start]
        try:
            return solve(block, guess), guess[0]
        except LoopSolveError:
            return "fails"

    failures = 0
    for name, block in blocks.items():
        for start in (0.0, 0.4, -2.0):
            one = outcome(lambda b, g: _solve_newton(b, 1, g), block, start)
            matrix = outcome(lambda b, g: _solve_newton_matrix(b, 1, g), block, start)
            if matrix == "fails":
                failures += 1
                assert one == "fails", (name, start)
                continue
            assert one != "fails", (name, start)
            np.testing.assert_allclose(one[0], matrix[0], rtol=1e-13, atol=1e-15, err_msg=name)
            assert one[1] == pytest.approx(matrix[1], rel=1e-13, abs=1e-15), name
            assert abs(block(one[1])[0][0]) < 1e-10, name
    assert failures == 4  # no root from each start, and the clipped law from -2
