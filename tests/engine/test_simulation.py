"""Simulation against analytic solutions (errors scaled to the solver tolerances), the integrator
registry, the result (every state, observer, output, bond e/f/P, storage energy), power and energy
balances, settings and overrides, caching by topology and the Python API."""

from __future__ import annotations

import math

import numpy as np
import pytest
from engine_helpers import (
    MODELS,
    bond,
    chain,
    dc_motor,
    el,
    model,
    oscillator,
    paper,
    rc,
    resistive_network,
    resistor_loop,
    rlc,
    two_capacitors,
)
from scipy.linalg import expm

import bondstudio as bs
from bondstudio.pipeline import analysis as engine

RTOL, ATOL = 1e-10, 1e-12
#: Global error allowed against a closed form: a few hundred times the local tolerances.
TOL = 300 * RTOL


def tight(doc, **kw):
    kw.setdefault("rtol", RTOL)
    kw.setdefault("atol", ATOL)
    return bs.simulate(doc, **kw)


# --------------------------------------------------------------------------------------------
# Analytic comparisons


def test_rc_decay_follows_exp_minus_t_over_rc():
    R, C, q0 = 2.0, 0.5, 1.0
    r = tight(rc(R=R, C=C, q0=q0), t_end=5.0, points=201)
    exact = q0 * np.exp(-r.t / (R * C))
    assert np.max(np.abs(r["C1.q"] - exact)) < TOL * q0
    np.testing.assert_allclose(r["b3.e"], r["C1.q"] / C, rtol=1e-12)  # capacitor voltage q/C
    np.testing.assert_allclose(r["b2.f"], -exact / (R * C), rtol=1e-7, atol=TOL)  # the current, as drawn
    np.testing.assert_allclose(r["C1.E"], r["C1.q"] ** 2 / (2 * C), rtol=1e-12)


def test_rc_charging_from_a_constant_source():
    R, C, V = 3.0, 0.2, 5.0
    r = tight(rc(R=R, C=C, q0=0.0, V=V), t_end=3.0, points=61)
    np.testing.assert_allclose(r["C1.q"], C * V * (1 - np.exp(-r.t / (R * C))), atol=TOL * C * V)
    assert np.all(r["b1.e"] == V), "a bond whose effort is a bare parameter gets its series"


def test_undamped_lc_conserves_energy_to_1e_6():
    L, C, q0 = 0.5, 2.0, 0.3
    r = tight(rlc(R=0.0, L=L, C=C, q0=q0), t_end=20 * 2 * math.pi * math.sqrt(L * C), points=2001)
    energy = r["L1.E"] + r["C1.E"]
    e0 = q0**2 / (2 * C)
    assert energy[0] == pytest.approx(e0, rel=1e-15)
    assert np.max(np.abs(energy - e0)) / e0 < 1e-6
    w = 1 / math.sqrt(L * C)
    np.testing.assert_allclose(r["C1.q"], q0 * np.cos(w * r.t), atol=1e-6 * q0)
    # energy sloshes between the two stores
    assert r["L1.E"].max() == pytest.approx(e0, rel=1e-6) and r["C1.E"].min() < 1e-9 * e0


@pytest.mark.parametrize("b", [0.4, 4.0, 8.0])  # under-, critically and over-damped (m = 1, k = 4)
def test_damped_oscillator_matches_the_closed_form(b):
    m, k, x0 = 1.0, 4.0, 0.1
    r = tight(oscillator(m=m, k=k, b=b, x0=x0), t_end=8.0, points=401)
    t = r.t
    wn = math.sqrt(k / m)
    zeta = b / (2 * math.sqrt(k * m))
    if zeta < 1:
        wd = wn * math.sqrt(1 - zeta**2)
        x = x0 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
        v = -x0 * wn / math.sqrt(1 - zeta**2) * np.exp(-zeta * wn * t) * np.sin(wd * t)
    elif zeta == 1:
        x = x0 * np.exp(-wn * t) * (1 + wn * t)
        v = -x0 * wn**2 * t * np.exp(-wn * t)
    else:
        s1, s2 = -wn * (zeta - math.sqrt(zeta**2 - 1)), -wn * (zeta + math.sqrt(zeta**2 - 1))
        x = x0 * (s2 * np.exp(s1 * t) - s1 * np.exp(s2 * t)) / (s2 - s1)
        v = x0 * s1 * s2 * (np.exp(s1 * t) - np.exp(s2 * t)) / (s2 - s1)
    assert np.max(np.abs(r["x"] - x)) < TOL * x0
    assert np.max(np.abs(r["v"] - v)) < TOL * x0 * wn
    # the mechanical energy only falls: all of the loss is in the damper
    energy = r["M.E"] + r["K.E"]
    assert np.all(np.diff(energy) <= 1e-14)
    eb = bs.energy_balance(r)
    assert abs(eb["dissipated"][-1] - (energy[0] - energy[-1])) < 1e-4 * energy[0]


def test_series_rlc_driven_by_a_step_matches_the_linear_solution():
    R, L, C, V = 0.5, 1.0, 0.25, 2.0
    r = tight(rlc(R=R, L=L, C=C, q0=0.0, V=V), t_end=6.0, points=61)
    A = np.array([[-R / L, -1 / C], [1 / L, 0.0]])  # states p (flux), q
    b = np.array([V, 0.0])
    for i, t in enumerate(r.t):
        x = np.linalg.solve(A, (expm(A * t) - np.eye(2)) @ b)
        assert r["L1.p"][i] == pytest.approx(x[0], abs=TOL * C * V)
        assert r["C1.q"][i] == pytest.approx(x[1], abs=TOL * C * V)
    np.testing.assert_allclose(r["i"], r["L1.p"] / L, rtol=1e-12)


def test_dc_motor_step_response_and_steady_state():
    p = dict(V=12.0, Ra=1.0, La=0.5, K=0.1, J=0.01, B=0.001)
    r = tight(dc_motor(**p), t_end=40.0, points=81)
    A = np.array([[-p["Ra"] / p["La"], -p["K"] / p["J"]], [p["K"] / p["La"], -p["B"] / p["J"]]])
    b = np.array([p["V"], 0.0])
    for i in (10, 40, 80):
        x = np.linalg.solve(A, (expm(A * r.t[i]) - np.eye(2)) @ b)
        assert r["La.p"][i] == pytest.approx(x[0], rel=1e-7, abs=1e-9)
        assert r["J.p"][i] == pytest.approx(x[1], rel=1e-7, abs=1e-9)
    w_ss = p["K"] * p["V"] / (p["Ra"] * p["B"] + p["K"] ** 2)
    assert r["speed"][-1] == pytest.approx(w_ss, rel=1e-6)
    assert r["current"][-1] == pytest.approx((p["V"] - p["K"] * w_ss) / p["Ra"], rel=1e-6)
    # the gyrator: torque K i, back-emf K w, power conserved across it
    np.testing.assert_allclose(r["torque"], p["K"] * r["current"], rtol=1e-12)
    np.testing.assert_allclose(r["b4.e"], p["K"] * r["speed"], rtol=1e-12)
    np.testing.assert_allclose(r["b4.P"], r["b5.P"], rtol=1e-12, atol=1e-15)


def test_chain_of_masses_and_springs_matches_the_matrix_exponential():
    n, F0, m, c, k = 3, 1.0, 1.0, 0.1, 10.0
    r = tight(chain(n), t_end=6.0, points=31)
    # states: p1..pn (masses), q1..q(n-1) (springs), in the order the engine names them
    names = [f"m{i}.p" for i in range(1, n + 1)] + [f"k{i}.q" for i in range(1, n)]
    A = np.zeros((2 * n - 1, 2 * n - 1))
    for i in range(n):
        A[i, i] = -c / m
        if i < n - 1:
            A[i, n + i] = -k  # spring i pulls mass i back
            A[n + i, i] = 1 / m  # stretch rate v_i - v_{i+1}
            A[n + i, i + 1] = -1 / m
        if i > 0:
            A[i, n + i - 1] = k  # and mass i + 1 forward
    b = np.zeros(2 * n - 1)
    b[0] = F0
    for j, t in enumerate(r.t):
        x = np.linalg.solve(A, (expm(A * t) - np.eye(2 * n - 1)) @ b)
        got = np.array([r[nm][j] for nm in names])
        np.testing.assert_allclose(got, x, atol=TOL * 10)


def test_two_capacitors_on_one_junction_act_as_their_sum():
    r = tight(two_capacitors(), t_end=8.0, points=81)
    R, C1, C2, V = 2.0, 0.5, 1.5, 1.0
    u = V * (1 - np.exp(-r.t / (R * (C1 + C2))))
    assert np.max(np.abs(r["u"] - u)) < TOL
    np.testing.assert_allclose(r["C1.q"], C1 * u, atol=TOL)
    # the dependent capacitor has no state but its flow, effort and energy are in the result
    np.testing.assert_allclose(r["b5.e"], u, atol=TOL)
    np.testing.assert_allclose(r["C2.E"], C2 * u**2 / 2, atol=TOL)
    i_total = (V - u) / R
    np.testing.assert_allclose(r["b5.f"], i_total * C2 / (C1 + C2), atol=1e-7)
    # ... and its charge, solved from its effort at each point: a series, not a state (nor a CSV column)
    np.testing.assert_allclose(r["C2.q"], C2 * u, atol=TOL)
    assert "C2.q" not in r.columns and r.columns[0] == "C1.q"


def test_algebraic_loop_simulates_like_the_hand_solved_circuit():
    r = tight(resistor_loop(), t_end=10.0, points=101)
    V, R1, R2, R3, C = 1.0, 1.0, 2.0, 3.0, 0.5
    vth, rth = V * R2 / (R1 + R2), R1 * R2 / (R1 + R2)
    q = C * vth * (1 - np.exp(-r.t / ((rth + R3) * C)))
    assert np.max(np.abs(r["C1.q"] - q)) < TOL
    ic = (vth - q / C) / (rth + R3)
    u = q / C + R3 * ic
    np.testing.assert_allclose(r["u"], u, atol=1e-8)
    np.testing.assert_allclose(r["i"], (V - u) / R1, atol=1e-8)
    assert np.max(np.abs(bs.power_balance(r)["residual"])) < 1e-12


def test_wheatstone_bridge_is_a_loop_with_two_tears_solved_like_nodal_analysis():
    """Se at node A; R1 A-C, R2 A-D, R3 C-ground, R4 D-ground, R5 C-D: no storage at all."""
    doc = model(
        [
            el("E", "Se", effort="V*(1 + 0.5*sin(t))"),
            el("A", "0"),
            el("j1", "1"),
            el("R1", "R", resistance=1.0),
            el("Cn", "0"),
            el("j2", "1"),
            el("R2", "R", resistance=2.0),
            el("Dn", "0"),
            el("R3", "R", resistance=3.0),
            el("R4", "R", resistance=4.0),
            el("j5", "1"),
            el("R5", "R", resistance=5.0),
        ],
        [
            bond("b0", "E", "A"),
            bond("a1", "A", "j1"),
            bond("a2", "j1", "Cn"),
            bond("a3", "j1", "R1"),
            bond("c1", "A", "j2"),
            bond("c2", "j2", "Dn"),
            bond("c3", "j2", "R2"),
            bond("d1", "Cn", "R3"),
            bond("d2", "Dn", "R4"),
            bond("e1", "Cn", "j5"),
            bond("e2", "j5", "Dn"),
            bond("e3", "j5", "R5"),
        ],
        parameters={"V": 1.0},
        outputs={"uC": "Cn.e", "uD": "Dn.e", "i5": "j5.f"},
    )
    a = bs.analyze(doc, use_cache=False)
    assert a.ok and [d.code for d in a.diagnostics] == ["algebraic-loop"]
    assert [(len(loop.tears), loop.linear) for loop in a.system.loops] == [(2, True)]
    r = bs.simulate(doc, t_end=2.0, points=9)
    G = np.array([[1 / 1 + 1 / 3 + 1 / 5, -1 / 5], [-1 / 5, 1 / 2 + 1 / 4 + 1 / 5]])  # nodal conductances
    for i, t in enumerate(r.t):
        v = 1 + 0.5 * math.sin(t)
        uc, ud = np.linalg.solve(G, [v / 1, v / 2])
        assert r["uC"][i] == pytest.approx(uc, rel=1e-12)
        assert r["uD"][i] == pytest.approx(ud, rel=1e-12)
        assert r["i5"][i] == pytest.approx((uc - ud) / 5, rel=1e-10)
    assert np.max(np.abs(bs.power_balance(r)["residual"])) < 1e-14


@pytest.mark.parametrize("flips", range(8))
def test_drawing_bonds_the_other_way_changes_no_physics(flips):
    """Every orientation of the three bonds of a mass-spring-damper released from a stretch. States
    are in each element's own power-in orientation, so the spring's stretch and every energy are the
    same; the mass's momentum changes sign when its bond and the spring's point differently at J.
    As drawn, every bond on the 1-junction has its flow and the efforts sum to zero with the sign of
    their direction."""
    names = [("b1", "M"), ("b2", "K"), ("b3", "B")]
    elements = [
        el("J", "1"),
        el("M", "I", inertance=1.0),
        el("K", "C", stiffness=4.0, initial=0.1),
        el("B", "R", effort_law="0.3*f + 0.1*f**3"),
    ]
    bonds = [bond(b, e, "J") if flips >> i & 1 else bond(b, "J", e) for i, (b, e) in enumerate(names)]
    r = tight(model(elements, bonds), t_end=4.0, points=41)
    ref = tight(model(elements, [bond(b, "J", e) for b, e in names]), t_end=4.0, points=41)
    inward = {b["id"]: b["from"] == "J" for b in bonds}  # power into the element
    relative = 1.0 if inward["b1"] == inward["b2"] else -1.0
    np.testing.assert_allclose(r["K.q"], ref["K.q"], atol=TOL)
    np.testing.assert_allclose(r["M.p"], relative * ref["M.p"], atol=TOL)
    for name in ("M.E", "K.E"):
        np.testing.assert_allclose(r[name], ref[name], atol=TOL)
    np.testing.assert_allclose(bs.power_balance(r)["dissipated"], bs.power_balance(ref)["dissipated"], atol=TOL)
    np.testing.assert_allclose(r["b1.f"], r["b2.f"], rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(r["b1.f"], r["b3.f"], rtol=1e-14, atol=1e-15)
    total = sum((1.0 if b["to"] == "J" else -1.0) * r[f"{b['id']}.e"] for b in bonds)
    assert np.max(np.abs(total)) < 1e-14
    assert np.all(bs.power_balance(r)["dissipated"] >= 0)
    assert abs(ref["M.p"]).max() > 0.05


def test_purely_resistive_network_without_states():
    doc = resistive_network()
    r = bs.simulate(doc, t_end=3.0, points=31)
    np.testing.assert_allclose(r["i"], 2.0 * np.sin(r.t) / (1.0 + 2.0 * 6.0 / 8.0), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(r["b4.f"] + r["b5.f"], r["i"], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("overrides", [{"R2": 0.0}, {"R2": 0.0, "R3": 0.0}])
def test_a_singular_resistor_network_is_a_simulation_error_not_a_crash(overrides):
    doc = resistive_network()
    with pytest.raises(bs.SimulationError) as info:
        bs.simulate(doc, parameters=overrides, t_end=1.0, points=3)
    assert info.value.diagnostics[0].code in ("arithmetic", "loop-failed")
    # ... while a short-circuited R1 is fine: i = V sin(t) / (R2 || R3)
    r = bs.simulate(doc, parameters={"R1": 0.0}, t_end=1.0, points=3)
    np.testing.assert_allclose(r["i"], 2.0 * np.sin(r.t) / 1.5, rtol=1e-12)


def test_nonlinear_algebraic_loop_reaches_the_dc_operating_point():
    from scipy.optimize import brentq

    params = {"V": 2.0, "a": 1.0, "b": 0.5, "R2": 3.0, "R3": 1.5, "C": 0.5}
    doc = resistor_loop("a*f + b*f**3", params)
    r = tight(doc, t_end=30.0, points=31)
    # at rest no current reaches C: V - u = a i + b i^3 with i = u/R2
    u = brentq(
        lambda u: params["a"] * u / params["R2"] + params["b"] * (u / params["R2"]) ** 3 - (params["V"] - u), 0, 2
    )
    assert r["C1.q"][-1] == pytest.approx(params["C"] * u, rel=1e-7)
    assert np.all(np.diff(r["C1.q"]) > 0)


def test_a_nonlinear_loop_whose_newton_start_is_flat_still_converges():
    """e = tanh(e) + 1 has zero slope at the start guess e = 0: Newton must step off it."""
    from scipy.optimize import brentq

    doc = model([el("E", "Se", effort="tanh(E.e) + 1 + 0*t"), el("R1", "R", resistance=2.0)], [bond("b1", "E", "R1")])
    a = bs.analyze(doc, use_cache=False)
    assert [d.code for d in a.diagnostics] == ["nonlinear-algebraic-loop"]
    r = bs.simulate(doc, t_end=1.0, points=3)
    root = brentq(lambda e: math.tanh(e) + 1 - e, 0, 5)
    np.testing.assert_allclose(r["b1.e"], root, rtol=1e-10)
    np.testing.assert_allclose(r["b1.f"], root / 2.0, rtol=1e-10)


def test_modulated_transformer_and_gyrator_with_time_varying_moduli():
    doc = model(
        [
            el("F", "Sf", flow=1.0),
            el("T", "MTF", modulus="t"),
            el("C1", "C", compliance=1.0),
            el("E", "Se", effort=1.0),
            el("G", "MGY", modulus="1 + t"),
            el("C2", "C", compliance=2.0),
        ],
        [
            bond("b1", "F", "T", to_port="p1"),
            bond("b2", "T", "C1", from_port="p2"),
            bond("b3", "E", "G", to_port="p1"),
            bond("b4", "G", "C2", from_port="p2"),
        ],
    )
    r = tight(doc, t_end=2.0, points=21)
    np.testing.assert_allclose(r["C1.q"], r.t**2 / 2, atol=TOL)  # f2 = m f1 = t
    np.testing.assert_allclose(r["C2.q"], np.log1p(r.t), atol=TOL)  # f2 = e1 / r = 1/(1 + t)
    np.testing.assert_allclose(r["b1.P"], r["b2.P"], rtol=1e-12, atol=1e-14)  # power conserving
    np.testing.assert_allclose(r["b3.P"], r["b4.P"], rtol=1e-12, atol=1e-14)


def test_dependent_inertia_behind_a_time_varying_transformer_feels_dm_dt():
    """Sf(1) -> MTF(m = t) -> I(2): the mass is driven at v = t, so p = 2 t and the force is 2;
    the source feels e1 = m e2 = 2 t. Only the time derivative of the modulus produces it."""
    doc = model(
        [el("F", "Sf", flow=1.0), el("T", "MTF", modulus="t"), el("M", "I", inertance=2.0)],
        [bond("b1", "F", "T", to_port="p1"), bond("b2", "T", "M", from_port="p2")],
    )
    a = bs.analyze(doc, use_cache=False)
    assert a.causal.storage == {"M": "derivative"} and a.system.states == []
    r = bs.simulate(doc, t_end=1.0, points=5)
    np.testing.assert_allclose(r["b2.e"], 2.0, rtol=1e-14)
    np.testing.assert_allclose(r["b2.f"], r.t, rtol=1e-14)
    np.testing.assert_allclose(r["b1.e"], 2.0 * r.t, rtol=1e-14)
    np.testing.assert_allclose(r["M.E"], (2.0 * r.t) ** 2 / 4.0, rtol=1e-14)


@pytest.mark.parametrize("reverse", [False, True])
def test_transformer_given_effort_at_p1_drives_an_inertia(reverse):
    """Se -> TF -> I: e2 = e1/m drives the mass; drawing the mass's bond into the TF changes no physics."""
    b2 = bond("b2", "M", "T", to_port="p2") if reverse else bond("b2", "T", "M", from_port="p2")
    doc = model(
        [el("E", "Se", effort=3.0), el("T", "TF", modulus="m"), el("M", "I", inertance=2.0)],
        [bond("b1", "E", "T", to_port="p1"), b2],
        parameters={"m": 1.5},
    )
    a = bs.analyze(doc, use_cache=False)
    assert a.causal.storage == {"M": "integral"}
    r = tight(doc, t_end=1.0, points=11, energy=True)
    np.testing.assert_allclose(r["M.p"], 3.0 / 1.5 * r.t, atol=TOL)
    np.testing.assert_allclose(r["b1.f"], (r["M.p"] / 2.0) / 1.5, atol=TOL)  # f1 = f2 / m
    np.testing.assert_allclose(r["b1.P"], (3.0 / 1.5) ** 2 * r.t / 2.0, atol=TOL)  # = d/dt p^2/(2M)
    assert np.max(np.abs(bs.power_balance(r)["residual"])) < 1e-12


def test_state_modulated_transformer_onto_a_dependent_inertia_matches_lagrange():
    """A lever whose ratio m(theta) = 1 + 0.1 theta moves a second mass rigidly: its inertia is in
    derivative causality and the engine must reproduce (m1 + m2 m^2) w' + m2 m m' w^2 = tau."""
    from scipy.integrate import solve_ivp

    doc = model(
        [
            el("E", "Se", effort="sin(t)"),
            el("J1", "1"),
            el("M1", "I", inertance=1.0),
            el("T", "MTF", modulus="1 + 0.1*theta"),
            el("J2", "1"),
            el("M2", "I", inertance=2.0),
        ],
        [
            bond("b1", "E", "J1"),
            bond("b2", "J1", "M1"),
            bond("b3", "J1", "T", to_port="p1"),
            bond("b4", "T", "J2", from_port="p2"),
            bond("b5", "J2", "M2"),
        ],
        observers=[{"name": "theta", "integrand": "J1.f"}],
    )
    a = bs.analyze(doc, use_cache=False)
    assert a.causal.storage == {"M1": "integral", "M2": "derivative"}
    r = tight(doc, t_end=3.0, points=61, energy=True)

    def lagrange(t, y):
        theta, w = y
        m, dm = 1 + 0.1 * theta, 0.1
        return [w, (np.sin(t) - 2.0 * m * dm * w * w) / (1.0 + 2.0 * m * m)]

    ref = solve_ivp(lagrange, (0, 3), [0.0, 0.0], t_eval=r.t, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(r["M1.p"], ref.y[1], atol=TOL)
    np.testing.assert_allclose(r["theta"], ref.y[0], atol=TOL)
    np.testing.assert_allclose(r["b5.f"], (1 + 0.1 * ref.y[0]) * ref.y[1], atol=TOL)
    assert np.max(np.abs(bs.energy_balance(r)["error"])) < 1e-8


@pytest.mark.parametrize("alpha", [1.0, 0.25])
def test_nctf_feeds_back_a_fraction_of_the_effort_and_the_rest_is_external_power(alpha):
    doc = model(
        [el("F", "Sf", flow="sin(t)"), el("N", "NCTF", modulus=2.0, alpha="alpha"), el("C1", "C", compliance=0.5)],
        [bond("b1", "F", "N", to_port="p1"), bond("b2", "N", "C1", from_port="p2")],
        parameters={"alpha": alpha},
    )
    r = tight(doc, t_end=4.0, points=81)
    np.testing.assert_allclose(r["C1.q"], 2 * (1 - np.cos(r.t)), atol=TOL)  # f2 = m f1
    np.testing.assert_allclose(r["b1.e"], alpha * 2 * r["b2.e"], rtol=1e-12, atol=1e-15)  # e1 = alpha m e2
    pb = bs.power_balance(r)
    np.testing.assert_allclose(pb["input"], alpha * pb["stored"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(pb["external"], (1 - alpha) * pb["stored"], rtol=1e-9, atol=1e-12)
    assert np.max(np.abs(pb["residual"])) < 1e-12


def test_nonlinear_spring_energy_is_the_integral_of_its_power():
    k, k3, x0 = 4.0, 10.0, 0.3
    doc = model(
        [el("J", "1"), el("M", "I", inertance=1.0), el("K", "C", effort_law="k*q + k3*q**3", initial=x0)],
        [bond("b1", "J", "M"), bond("b2", "J", "K")],
        parameters={"k": k, "k3": k3},
    )
    r = tight(doc, t_end=3.0, points=3001)
    q = r["K.q"]
    potential = k * q**2 / 2 + k3 * q**4 / 4
    # a nonlinear law has no closed-form energy in the engine: its value at t = 0 is the law
    # integrated over q from 0, then what came in through its bond is added (a trapezoid over the
    # output times, dt = 1e-3: second order in dt)
    np.testing.assert_allclose(r["K.E"][0], potential[0], rtol=1e-12)
    np.testing.assert_allclose(r["K.E"], potential, atol=1e-5 * potential[0])
    total = r["M.E"] + potential
    assert np.max(np.abs(total - potential[0])) < 1e-7 * potential[0]
    # with energy=True the solver integrates it: exact to its tolerance, and the balance closes
    exact = tight(doc, t_end=3.0, points=31, energy=True)
    q = exact["K.q"]
    potential = k * q**2 / 2 + k3 * q**4 / 4
    np.testing.assert_allclose(exact["K.E"], potential, atol=TOL * potential[0])
    assert np.max(np.abs(bs.energy_balance(exact)["error"])) < TOL * potential[0]


# --------------------------------------------------------------------------------------------
# Integrators, settings, output times


@pytest.mark.parametrize("method", sorted(n for n, i in bs.INTEGRATORS.items() if not i.fixed_step))
def test_every_adaptive_integrator_meets_its_tolerance_on_the_rc_decay(method):
    errors = []
    for rtol in (1e-5, 1e-9):  # (steps not capped, so the tolerance is what bounds the error)
        r = bs.simulate(rc(), method=method, rtol=rtol, atol=rtol * 1e-3, t_end=3.0, points=31, max_step=np.inf)
        errors.append(np.max(np.abs(r["C1.q"] - np.exp(-r.t))))
        assert errors[-1] < 500 * rtol, (method, rtol, errors[-1])
        assert r.stats["method"] == method and r.stats["nfev"] > 0
    assert errors[1] < errors[0], "a tighter tolerance gives a smaller error"


def test_output_times_are_evenly_spaced_from_zero_to_t_end_inclusive():
    r = bs.simulate(rc(), t_end=2.5, points=11)
    np.testing.assert_array_equal(r.t, np.linspace(0.0, 2.5, 11))
    assert all(len(v) == 11 for v in r.series.values())


@pytest.mark.parametrize("method", ["RK45", "LSODA"])
def test_max_step_is_honoured(method):
    free = bs.simulate(rc(), method=method, t_end=2.0, points=3, rtol=1e-4, atol=1e-6)
    capped = bs.simulate(rc(), method=method, t_end=2.0, points=3, rtol=1e-4, atol=1e-6, max_step=0.01)
    assert capped.stats["nfev"] >= 2.0 / 0.01 > free.stats["nfev"]
    np.testing.assert_allclose(capped["C1.q"], np.exp(-capped.t), rtol=1e-4)


def test_document_simulation_settings_are_the_defaults():
    doc = rc(t_end=1.5, points=7, method="RK45")
    r = bs.simulate(doc)
    assert r.t[-1] == 1.5 and len(r.t) == 7 and r.stats["method"] == "RK45"


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"t_end": 0.0}, "t_end"),
        ({"t_end": -1.0}, "t_end"),
        ({"t_end": math.inf}, "t_end"),
        ({"points": 1}, "points"),
        ({"points": 2.5}, "points"),
        ({"method": "Heun"}, "method"),
        ({"rtol": 0.0}, "rtol"),
        ({"atol": -1.0}, "atol"),
        ({"max_step": 0.0}, "max_step"),
    ],
)
def test_bad_settings_are_refused_naming_the_setting(kwargs, field):
    with pytest.raises(bs.ModelError) as info:
        bs.simulate(rc(), **kwargs)
    (d,) = info.value.diagnostics
    assert d.field == field and field in d.message
    if field == "method":
        assert "Heun" in d.message and "LSODA" in d.message


def test_unknown_or_non_numeric_overrides_are_refused_naming_them():
    with pytest.raises(bs.ModelError) as info:
        bs.simulate(rc(), parameters={"Rx": 2.0})
    (d,) = info.value.diagnostics
    assert d.code == "unknown-parameter" and "'Rx'" in d.message and d.field == "parameters.Rx"
    assert "R" in d.message.split("it has:")[1]
    for bad in (math.nan, math.inf, "2", True):
        with pytest.raises(bs.ModelError, match="not a finite number"):
            bs.simulate(rc(), parameters={"R": bad})


def test_derived_parameters_follow_their_overridden_inputs():
    doc = model(
        [
            el("E", "Se", effort=0.0),
            el("J", "1"),
            el("R1", "R", resistance="R"),
            el("C1", "C", compliance="tau/R", initial=1.0),
        ],
        [bond("b1", "E", "J"), bond("b2", "J", "R1"), bond("b3", "J", "C1")],
        parameters={"tau": 0.5, "R": 2.0},
    )
    for tau in (0.5, 2.0):
        r = tight(doc, parameters={"tau": tau}, t_end=1.0, points=11)
        np.testing.assert_allclose(r["C1.q"], np.exp(-r.t / tau), atol=TOL)


def test_a_time_budget_stops_a_runaway_simulation():
    with pytest.raises(bs.SimulationTimeout) as info:
        bs.simulate(paper("string_tube_unlike"), method="RK45", time_budget=1e-9)
    assert info.value.diagnostics[0].code == "time-budget"


def test_arithmetic_errors_in_a_law_are_reported_not_raised_raw():
    doc = model(
        [el("E", "Se", effort="sqrt(0.5 - t)"), el("J", "1"), el("R1", "R"), el("C1", "C")],
        [bond("b1", "E", "J"), bond("b2", "J", "R1"), bond("b3", "J", "C1")],
    )
    with pytest.raises(bs.SimulationError) as info:
        bs.simulate(doc, t_end=1.0)
    assert info.value.diagnostics[0].code == "arithmetic"


@pytest.mark.parametrize("where", ["law", "parameter", "initial"])
def test_a_negative_base_to_a_fractional_power_is_reported_not_a_crash(where):
    law = "(t - 2)**0.5" if where == "law" else "1.0"
    doc = model(
        [el("E", "Se", effort=law), el("J", "1"), el("R1", "R", resistance="R"), el("C1", "C", initial="q0")],
        [bond("b1", "E", "J"), bond("b2", "J", "R1"), bond("b3", "J", "C1")],
        parameters={
            "R": "(-8)**(1/3)" if where == "parameter" else 1.0,
            "q0": "(-1)**0.5" if where == "initial" else 0.0,
        },
    )
    with pytest.raises(bs.ModelError) as info:
        bs.simulate(doc, t_end=1.0, points=3)
    assert "domain" in str(info.value)


# --------------------------------------------------------------------------------------------
# The result


def test_result_holds_states_outputs_bonds_and_energies():
    doc = rlc()
    r = bs.simulate(doc, t_end=1.0, points=11)
    bonds = [b.id for b in doc.bonds]
    assert r.columns == ["L1.p", "C1.q", "i", "vC"] + [f"{b}.{v}" for b in bonds for v in "ef"]
    for b in bonds:
        np.testing.assert_array_equal(r[f"{b}.P"], r[f"{b}.e"] * r[f"{b}.f"])
    for name in ("L1.E", "C1.E"):
        assert name in r.names
    with pytest.raises(KeyError, match="nope.*L1.p"):
        r["nope"]
    d = r.to_dict(["i"])
    assert list(d["series"]) == ["i"] and d["t"] == r.t.tolist()
    csv = r.to_csv().splitlines()
    assert csv[0] == ",".join(["t", *r.columns]) and len(csv) == 12


def test_power_balance_of_a_driven_damped_circuit():
    doc = rlc(R=0.7, effort="sin(3*t)")
    r = tight(doc, t_end=5.0, points=501, energy=True)
    pb = bs.power_balance(r)
    assert np.max(np.abs(pb["input"])) > 0.05
    assert np.max(np.abs(pb["residual"])) < 1e-12 * np.max(np.abs(pb["input"])) + 1e-15
    np.testing.assert_allclose(pb["dissipated"], 0.7 * r["i"] ** 2, rtol=1e-9, atol=1e-15)
    eb = bs.energy_balance(r)
    assert np.max(np.abs(eb["error"])) < 1e-6 * np.max(np.abs(eb["supplied"]))
    assert eb["dissipated"][-1] > 0


def test_sources_imposing_flow_count_as_input_power():
    doc = model(
        [el("F", "Sf", flow="cos(t)"), el("J", "0"), el("R1", "R", resistance=2.0)],
        [bond("b1", "F", "J"), bond("b2", "J", "R1")],
    )
    r = bs.simulate(doc, t_end=2.0, points=21)
    pb = bs.power_balance(r)
    np.testing.assert_allclose(pb["input"], 2.0 * np.cos(r.t) ** 2, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(pb["dissipated"], pb["input"], rtol=1e-12, atol=1e-15)


# --------------------------------------------------------------------------------------------
# Caching by topology


@pytest.fixture
def spy(monkeypatch):
    """Counts the derivations: engine._analyze and the stages it calls."""
    calls = {"analyze": 0, "causality": 0, "equations": 0, "compile": 0}

    def wrap(name, key):
        real = getattr(engine, name)

        def spy_fn(*args, **kwargs):
            calls[key] += 1
            return real(*args, **kwargs)

        monkeypatch.setattr(engine, name, spy_fn)

    wrap("_analyze", "analyze")
    wrap("assign_causality", "causality")
    wrap("derive_equations", "equations")
    wrap("compile_system", "compile")
    engine.clear_cache()
    yield calls
    engine.clear_cache()


def test_a_parameter_change_does_not_rederive(spy):
    doc = paper("string_tube_unlike")
    r1 = tight(doc, t_end=1.0, points=101)
    assert spy == {"analyze": 1, "causality": 1, "equations": 1, "compile": 1}
    r2 = tight(doc, parameters={"tau0": 0.00025}, t_end=1.0, points=101)
    r3 = bs.simulate(doc, parameters={"JP": 2.4e-5, "Ks1": 2e5}, t_end=1.0, points=101)
    assert spy == {"analyze": 1, "causality": 1, "equations": 1, "compile": 1}
    # the physics did change: the model is positively homogeneous in the torque (tension-only
    # strings clip at zero), so from rest halving tauA halves every motion and every tension
    # (doubling it would swing the thumb onto its joint stop, which is not homogeneous)
    np.testing.assert_allclose(
        r2["thetaA"] - r2["thetaA"][0], 0.5 * (r1["thetaA"] - r1["thetaA"][0]), rtol=1e-6, atol=1e-9
    )
    np.testing.assert_allclose(r2["F1"], 0.5 * r1["F1"], rtol=1e-4, atol=1e-6)
    assert r2["F1"].max() > 0.01

    # ... and a heavier passive link slows the joints as the reflected inertia JA + JP says:
    # J w' + R w = tau0 sin(pi t) with R = RjointA + RjointP (equal radii), from rest
    def rigid_peak(J, R=2e-4, tau0=5e-4):
        t, a = np.linspace(0, 1, 2001), R / J
        return np.max(
            tau0
            / (J * (a * a + np.pi**2))
            * (a * np.sin(np.pi * t) - np.pi * np.cos(np.pi * t) + np.pi * np.exp(-a * t))
        )

    ratio = r3["omegaA"].max() / r1["omegaA"].max()
    assert ratio < 0.97
    assert ratio == pytest.approx(rigid_peak(1e-5 + 2.4e-5) / rigid_peak(1e-5 + 1.2e-5), rel=2e-3)


def test_documents_differing_only_in_values_share_one_analysis(spy):
    data = paper("string_tube_unlike").to_json_dict()
    a1 = bs.analyze(bs.parse_document(data))
    data["parameters"]["Ks1"]["value"] = 5e4
    data["name"] = "another name"
    data["layout"] = {}
    a2 = bs.analyze(bs.parse_document(data))
    assert a2 is a1 and spy["analyze"] == 1
    assert (data["bonds"][1]["id"], data["bonds"][1]["from"], data["bonds"][1]["to"]) == ("b2", "wA", "JA")
    data["bonds"][1]["from"], data["bonds"][1]["to"] = "JA", "wA"  # the same graph drawn another way
    a3 = bs.analyze(bs.parse_document(data))
    assert a3 is not a1 and spy["analyze"] == 2 and spy["equations"] == 2


@pytest.mark.parametrize("bad", ["0.5*(", "__import__('os')", "C", "Zq*2"])
def test_a_bad_parameter_expression_is_never_hidden_by_the_cache(spy, bad):
    """Numbers stay out of the topology, expressions do not: a document whose only change is a
    broken parameter expression is analysed afresh and refused, not served a cached 'ok'."""
    data = model(
        [
            el("E", "Se", effort=0.0),
            el("J", "1"),
            el("R1", "R", resistance="R"),
            el("C1", "C", compliance="C", initial=1.0),
        ],
        [bond("b1", "E", "J"), bond("b2", "J", "R1"), bond("b3", "J", "C1")],
        parameters={"R": 2.0, "C": "0.5"},
        raw=True,
    )
    good = bs.analyze(bs.parse_document(data))
    assert good.ok
    data["parameters"]["C"]["value"] = bad
    doc = bs.parse_document(data)
    a = bs.analyze(doc)
    assert a is not good and not a.ok
    assert any((d.field or "").startswith("parameters") and "C" in d.message for d in a.errors)
    with pytest.raises(bs.ModelError):
        bs.simulate(doc)
    with pytest.raises(bs.ModelError, match="parameters.C"):  # even when handed the good analysis
        bs.simulate(doc, analysis=good)
    data["parameters"]["C"]["value"] = 0.25  # numbers again: one analysis for every value
    numeric = bs.analyze(bs.parse_document(data))
    data["parameters"]["C"]["value"] = 0.75
    data["parameters"]["R"]["value"] = 7.0
    assert numeric.ok and bs.analyze(bs.parse_document(data)) is numeric


def test_use_cache_false_always_derives(spy):
    doc = rc()
    bs.analyze(doc, use_cache=False)
    bs.analyze(doc, use_cache=False)
    assert spy["analyze"] == 2


# --------------------------------------------------------------------------------------------
# The Python API


def test_python_api_for_scripts():
    import bondstudio

    doc = bondstudio.load_document(MODELS / "string_tube_unlike.json")
    analysis = bondstudio.analyze(doc)
    assert isinstance(analysis, bondstudio.Analysis) and analysis.ok
    assert [s.name for s in analysis.system.states][:4] == ["JA.p", "JP.p", "Ks1.q", "Ks2.q"]
    result = bondstudio.simulate(doc, parameters={"Ks1": 2e5}, t_end=0.5, points=51)
    assert isinstance(result, bondstudio.Result)
    for name in ("F1", "thetaA", "JA.p", "b3.e", "b3.f", "b3.P", "JA.E"):
        assert isinstance(result[name], np.ndarray) and result[name].shape == (51,)
    assert result.t[-1] == 0.5
    assert set(bondstudio.__all__) >= {"load_document", "parse_document", "analyze", "simulate", "Result", "ModelError"}


def test_numpy_scalars_from_a_script_are_accepted_as_settings_and_overrides():
    for n in np.arange(3, 5):  # a script's loop hands numpy integers
        r = bs.simulate(rc(), points=n, t_end=np.float32(1.0), parameters={"R": np.int64(3), "C": np.float64(0.5)})
        assert len(r.t) == n and r.t[-1] == 1.0
        np.testing.assert_allclose(r["C1.q"], np.exp(-r.t / 1.5), rtol=1e-5)
    with pytest.raises(bs.ModelError, match="not a finite number"):
        bs.simulate(rc(), parameters={"R": np.bool_(True)})


def test_nonlinear_inertia_and_kinked_spring_energies_are_absolute():
    # I with flow p + p**3 (energy p**2/2 + p**4/4); a tension-only string starting stretched
    K, p0 = 50.0, 0.4
    doc = model(
        [
            el("J", "1"),
            el("M", "I", flow_law="p + p**3", initial=p0),
            el("S", "C", effort_law="K*max(q, 0)", initial=0.02),
        ],
        [bond("b1", "J", "M"), bond("b2", "J", "S")],
        parameters={"K": K},
    )
    r = tight(doc, t_end=0.5, points=11)
    np.testing.assert_allclose(r["M.E"][0], p0**2 / 2 + p0**4 / 4, rtol=1e-12)
    np.testing.assert_allclose(r["S.E"][0], K * 0.02**2 / 2, rtol=1e-10)  # the kink at q = 0 is an end
    stored = r["M.E"] + r["S.E"]
    assert np.max(np.abs(stored - stored[0])) < 1e-6 * stored[0]  # no damping: conserved


def test_a_time_varying_law_keeps_its_energy_measured_from_the_start():
    doc = model(
        [el("J", "1"), el("M", "I", inertance=1.0), el("K", "C", effort_law="q*(1 + 0.1*sin(t))", initial=0.3)],
        [bond("b1", "J", "M"), bond("b2", "J", "K")],
    )
    r = tight(doc, t_end=0.2, points=5)
    assert r["K.E"][0] == 0.0  # a law of t is not a function of the state alone


# --------------------------------------------------------------------------------------------
# The Jacobian's sparsity pattern (passed to Radau and BDF on large, sparse systems)


def _numeric_jacobian(analysis, doc, x, t=0.3):
    from bondstudio.pipeline.analysis import flattened
    from bondstudio.solving.simulate import parameter_values

    system = analysis.system
    values = parameter_values(flattened(doc).document, system.parameters, {})
    rhs, _ = analysis.compiled.make(tuple(values[n] for n in system.parameters))
    f0 = np.asarray(rhs(t, x), dtype=float)
    jac = np.zeros((len(x), len(x)))
    for j in range(len(x)):
        h = 1e-6 * max(1.0, abs(x[j]))
        xp = x.copy()
        xp[j] += h
        jac[:, j] = (np.asarray(rhs(t, xp), dtype=float) - f0) / h
    return jac


@pytest.mark.parametrize(
    "name",
    [
        "string_tube_unlike",
        "string_tube_like",
        "string_tube_unlike_rigid",
        "active_prosthesis",
        "rigid_body",
        "two_link_finger",
        "grasp_like_I2_T1",
    ],
)
def test_the_jacobian_pattern_covers_every_dependence_of_the_library_models(name):
    from bondstudio.model.load import load_document
    from bondstudio.pipeline.analysis import analyze

    doc = load_document(MODELS / f"{name}.json")
    analysis = analyze(doc)
    pattern = analysis.system.jacobian_sparsity.toarray()
    rng = np.random.default_rng(7)
    n = len(analysis.system.states)
    for _ in range(3):  # states where every law is off its kinks and zeros
        x = rng.uniform(-1.0, 1.0, n) * 0.01 + 0.002
        jac = _numeric_jacobian(analysis, doc, x)
        outside = (np.abs(jac) > 1e-9 * (1 + np.abs(jac).max())) & ~pattern
        assert not outside.any(), [
            (analysis.system.states[i].name, analysis.system.states[j].name) for i, j in zip(*np.nonzero(outside))
        ][:5]
    assert pattern.sum() < n * n or n <= 2  # and it is a pattern, not everything


def test_the_jacobian_pattern_of_a_chain_is_local():
    from bondstudio.pipeline.analysis import analyze

    doc = chain(31)
    system = analyze(doc).system
    pattern = system.jacobian_sparsity
    names = [s.name for s in system.states]
    row = pattern.getrow(names.index("m10.p")).indices
    assert {names[j] for j in row} == {"m10.p", "k9.q", "k10.q"}  # the mass between two springs
    assert pattern.nnz < 5 * len(names)


@pytest.mark.parametrize("method", ["Radau", "BDF"])
def test_a_large_sparse_model_integrates_the_same_with_its_jacobian_pattern(method, monkeypatch):
    import bondstudio.solving.integrators as simulation

    doc = chain(31)  # 61 states, 4% filled: the pattern is used
    assert simulation._jacobian_options(bs.analyze(doc).system, method)
    sparse = bs.simulate(doc, method=method, t_end=2.0, rtol=1e-9, atol=1e-12)
    monkeypatch.setattr(simulation, "SPARSE_JACOBIAN_MAX_FILL", -1.0)
    assert not simulation._jacobian_options(bs.analyze(doc).system, method)
    dense = bs.simulate(doc, method=method, t_end=2.0, rtol=1e-9, atol=1e-12)
    for name in ("m1.p", "m31.p", "k15.q"):
        np.testing.assert_allclose(sparse[name], dense[name], rtol=1e-6, atol=1e-9)


def test_small_or_dense_models_keep_the_dense_jacobian():
    import bondstudio.solving.integrators as simulation
    from bondstudio.model.load import load_document

    finger = bs.analyze(load_document(MODELS / "two_link_finger.json")).system
    assert simulation._jacobian_options(finger, "Radau") == {}  # 44 states, 37% filled
    long_chain = bs.analyze(chain(31)).system
    assert simulation._jacobian_options(long_chain, "Radau")
    assert simulation._jacobian_options(long_chain, "LSODA") == {}  # LSODA takes no pattern


def test_the_jacobian_pattern_follows_dependences_through_an_algebraic_loop():
    doc = resistor_loop()
    data = doc.to_json_dict()
    data["elements"].append({"id": "C2", "type": "C", "parameters": {"compliance": 0.25}, "initial": 0.1})
    data["bonds"].append({"id": "b8", "from": "J2", "to": "C2"})
    doc = bs.parse_document(data)
    analysis = bs.analyze(doc)
    assert analysis.system.loops  # R1 and R2 meet without a storage between them
    pattern = analysis.system.jacobian_sparsity.toarray()
    jac = _numeric_jacobian(analysis, doc, np.array([0.3, -0.2]))
    assert (np.abs(jac) > 1e-9).all() and pattern.all()  # each charge moves the loop's current
