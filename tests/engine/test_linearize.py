"""Linearisation (analyses/linearize.py) against closed forms, python-control and the paper's models."""

from __future__ import annotations

import math
import sys

import control
import numpy as np
import pytest
from engine_helpers import REPO, bond, el, model, paper, resistor_loop

from bondstudio.analyses.linearize import FrequencyGrid, OperatingPoint, linearize
from bondstudio.core.diagnostics import ModelError
from bondstudio.model import parse_document
from bondstudio.solving.simulate import simulate

sys.path.insert(0, str(REPO / "bench"))
from chain import chain_document  # noqa: E402


def msd(m=2.0, k=50.0, b=3.0, force="F0", F0=0.0):
    """Se -> 1 (I: m, C: k, R: b): x is the spring's displacement, the state k.q."""
    return model(
        [
            el("F", "Se", effort=force),
            el("J", "1"),
            el("m", "I", inertance="m"),
            el("k", "C", stiffness="k"),
            el("b", "R", resistance="b"),
        ],
        [bond("b1", "F", "J"), bond("b2", "J", "m"), bond("b3", "J", "k"), bond("b4", "J", "b")],
        parameters={"F0": F0, "m": m, "k": k, "b": b},
    )


def dc_motor(R=1.2, L=0.05, kt=0.08, J=2e-4, b=1e-4):
    """Voltage -> 1 (R, L) -> GY kt -> 1 (J, b); output w is the shaft speed."""
    return model(
        [
            el("V", "Se", effort="V0"),
            el("Je", "1"),
            el("R", "R", resistance="R"),
            el("L", "I", inertance="L"),
            el("G", "GY", modulus="kt"),
            el("Jm", "1"),
            el("J", "I", inertance="J"),
            el("B", "R", resistance="b"),
        ],
        [
            bond("b1", "V", "Je"),
            bond("b2", "Je", "R"),
            bond("b3", "Je", "L"),
            bond("b4", "Je", "G", to_port="p1"),
            bond("b5", "G", "Jm", from_port="p2"),
            bond("b6", "Jm", "J"),
            bond("b7", "Jm", "B"),
        ],
        parameters={"V0": 0.0, "R": R, "L": L, "kt": kt, "J": J, "b": b},
        outputs={"w": "Jm.f", "i": "Je.f"},
    )


def same_roots(a, b, rtol=1e-9) -> bool:
    """Two lists of complex numbers are the same multiset (each matched to its nearest)."""
    rest = list(np.asarray(b, dtype=complex))
    if len(rest) != len(a):
        return False
    for z in np.asarray(a, dtype=complex):
        i = int(np.argmin([abs(z - w) for w in rest]))
        if abs(z - rest[i]) > rtol * max(1.0, abs(z)):
            return False
        rest.pop(i)
    return True


def response(lin, omega=None):
    data = lin.to_dict()
    return data, np.array(data["frequency"])


# -- closed forms -------------------------------------------------------------------------------


def test_mass_spring_damper_eigenvalues_and_response_are_the_closed_forms():
    m, k, b = 2.0, 50.0, 3.0
    lin = linearize(msd(m, k, b), inputs=["F"], outputs=["k.q"], frequencies=FrequencyGrid(0.1, 100.0, 300))
    wn, zeta = math.sqrt(k / m), b / (2 * math.sqrt(k * m))
    expected = -zeta * wn + 1j * wn * math.sqrt(1 - zeta**2)
    eig = sorted(lin.eigenvalues, key=lambda z: z.imag)
    assert np.allclose(eig, [expected.conjugate(), expected], rtol=1e-12)
    data, w = response(lin)
    (mode,) = data["modes"]
    assert math.isclose(mode["frequency"], wn, rel_tol=1e-12) and math.isclose(mode["damping"], zeta, rel_tol=1e-12)
    # k.q is the spring's displacement X: |X/F| = 1 / sqrt((k - m w^2)^2 + (b w)^2)
    magnitude = np.array(data["responses"][0]["magnitude"])
    assert np.allclose(magnitude, 1 / np.sqrt((k - m * w**2) ** 2 + (b * w) ** 2), rtol=1e-10)
    phase = np.array(data["responses"][0]["phase"])
    assert np.allclose(phase, -np.degrees(np.arctan2(b * w, k - m * w**2)), atol=1e-8)  # unwrapped: 0 .. -180
    assert lin.method == "exact"


def test_rlc_poles_and_the_capacitor_charge_response():
    R, L, C = 10.0, 0.1, 1e-3
    doc = model(
        [
            el("V", "Se", effort="0"),
            el("J", "1"),
            el("R", "R", resistance="R"),
            el("L", "I", inertance="L"),
            el("C", "C", compliance="C"),
        ],
        [bond("b1", "V", "J"), bond("b2", "J", "R"), bond("b3", "J", "L"), bond("b4", "J", "C")],
        parameters={"R": R, "L": L, "C": C},
    )
    lin = linearize(doc, inputs=["V"], outputs=["C.q", "b2.f"], frequencies=FrequencyGrid(1.0, 1e4, 100))
    poles = np.roots([L, R, 1 / C])
    assert same_roots(lin.eigenvalues, poles)
    data, w = response(lin)
    s = 1j * w
    charge, current = data["responses"]
    assert np.allclose(charge["magnitude"], np.abs(1 / (L * s**2 + R * s + 1 / C)))
    assert np.allclose(current["magnitude"], np.abs(s / (L * s**2 + R * s + 1 / C)))
    assert np.allclose(current["zeros"], [[0.0, 0.0]], atol=1e-9) and math.isclose(current["gain"], 1 / L)


def test_dc_motor_two_poles_against_python_control():
    R, L, kt, J, b = 1.2, 0.05, 0.08, 2e-4, 1e-4
    lin = linearize(
        dc_motor(R, L, kt, J, b), inputs=["V"], outputs=["w", "i"], frequencies=FrequencyGrid(0.1, 1e4, 200)
    )
    # closed form: (L s + R)(J s + b) + kt^2 = 0
    assert same_roots(lin.eigenvalues, np.roots([L * J, L * b + R * J, R * b + kt**2]))
    speed = control.tf([kt], [L * J, L * b + R * J, R * b + kt**2])
    current = control.tf([J, b], [L * J, L * b + R * J, R * b + kt**2])
    data, w = response(lin)
    for tf, got in zip((speed, current), data["responses"]):
        reference = control.frequency_response(tf, w)
        assert np.allclose(got["magnitude"], np.squeeze(reference.magnitude), rtol=1e-9)
        assert same_roots(control.poles(tf), [complex(*p) for p in got["poles"]])
        assert same_roots(control.zeros(tf), [complex(*z) for z in got["zeros"]])
        zpk_gain = tf.num[0][0][0] / tf.den[0][0][0]
        assert math.isclose(got["gain"], zpk_gain, rel_tol=1e-9)
    # the whole state space, as python-control sees it, has the same poles
    sys_ = control.ss(lin.A, lin.B, lin.C, lin.D)
    assert same_roots(control.poles(sys_), lin.eigenvalues)


def chain_reference(n: int, m=1.0, b=0.5, k=100.0):
    """The chain of bench/chain.py written out by hand: positions y, velocities v, the far spring to ground."""
    K = np.zeros((n, n))
    for i in range(n):
        K[i, i] = 2 * k if i > 0 else k
        if i + 1 < n:
            K[i, i + 1] = K[i + 1, i] = -k
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K / m, -b / m * np.eye(n)]])
    B = np.zeros((2 * n, 1))
    B[n, 0] = 1 / m
    C = np.zeros((1, 2 * n))
    C[0, n - 1] = 1.0  # the last spring's stretch is the last mass's position
    return control.ss(A, B, C, np.zeros((1, 1)))


def test_a_20_state_chain_against_python_control():
    n = 10
    doc = parse_document(chain_document(n))
    lin = linearize(doc, inputs=["F"], outputs=[f"k{n - 1}.q"], frequencies=FrequencyGrid(0.5, 100.0, 200))
    assert len(lin.states) == 2 * n
    reference = chain_reference(n)
    assert same_roots(lin.eigenvalues, control.poles(reference))
    data, w = response(lin)
    expected = control.frequency_response(reference, w)
    assert np.allclose(data["responses"][0]["magnitude"], np.squeeze(expected.magnitude), rtol=1e-7, atol=1e-14)
    assert len(data["modes"]) == n and all(0 < mode["damping"] < 1 for mode in data["modes"])


# -- the Jacobian ---------------------------------------------------------------------------------


def test_exact_and_finite_difference_jacobians_agree_on_a_nonlinear_model():
    doc = model(
        [
            el("F", "Se", effort="F0*sin(3*t)"),
            el("J", "1"),
            el("m", "I", inertance="m"),
            el("k", "C", effort_law="k*q + k3*q**3"),
            el("b", "R", effort_law="b*f*abs(f) + c*tanh(f/0.1)"),
        ],
        [bond("b1", "F", "J"), bond("b2", "J", "m"), bond("b3", "J", "k"), bond("b4", "J", "b")],
        parameters={"F0": 2.0, "m": 1.5, "k": 40.0, "k3": 300.0, "b": 0.7, "c": 0.4},
    )
    kwargs = dict(inputs=["F"], outputs=["b4.e", "k.q"], at=OperatingPoint(0.7))
    exact = linearize(doc, method="exact", **kwargs)
    fd = linearize(doc, method="finite-differences", **kwargs)
    assert exact.method == "exact" and fd.method == "finite-differences"
    assert abs(exact.x[1]) > 0.01  # away from the origin, where the cubic spring matters
    for a, b in ((exact.A, fd.A), (exact.B, fd.B), (exact.C, fd.C), (exact.D, fd.D)):
        assert np.allclose(a, b, rtol=1e-6, atol=1e-8)
    k_tangent = 40.0 + 3 * 300.0 * exact.x[1] ** 2  # d(effort)/dq of the spring at the point
    assert math.isclose(-exact.A[0, 1], k_tangent, rel_tol=1e-12)


def test_an_algebraic_loop_linearises_exactly():
    lin = linearize(resistor_loop(), inputs=["E"], outputs=["i"])
    R1, R2, R3, C = 1.0, 2.0, 3.0, 0.5
    r_total = R1 * R2 / (R1 + R2) + R3
    assert np.allclose(lin.A, [[-1 / (r_total * C)]]) and np.allclose(lin.B, [[R2 / (R1 + R2) / r_total]])
    nonlinear = resistor_loop("R1*f + f**3")
    exact = linearize(nonlinear, inputs=["E"], outputs=["u"], at=OperatingPoint(0.4))
    fd = linearize(nonlinear, inputs=["E"], outputs=["u"], at=OperatingPoint(0.4), method="finite-differences")
    assert np.allclose(
        np.block([[exact.A, exact.B], [exact.C, exact.D]]), np.block([[fd.A, fd.B], [fd.C, fd.D]]), rtol=1e-6
    )


def test_derivative_causality_linearises_the_reduced_system():
    doc = paper("string_tube_unlike_rigid")
    lin = linearize(doc, inputs=["tauA"], outputs=["thetaP"])
    p = {n: doc.parameters[n].value for n in ("JA", "JP", "RjointA", "RjointP", "r1A", "r1P")}
    ratio = p["r1A"] / p["r1P"]
    inertia = p["JA"] + p["JP"] * ratio**2
    damping = p["RjointA"] + p["RjointP"] * ratio**2
    nonzero = [z for z in lin.eigenvalues if abs(z) > 1e-9]
    assert np.allclose(nonzero, [-damping / inertia])
    assert "JP.p" not in lin.states  # the dependent inertia has no state of its own


# -- operating points -----------------------------------------------------------------------------


def test_at_a_time_takes_the_state_of_the_run():
    doc = msd(force="F0*sin(2*t)", F0=1.0)
    lin = linearize(doc, at=OperatingPoint(1.3))
    result = simulate(doc, t_end=1.3)
    assert np.allclose(lin.x, [result["m.p"][-1], result["k.q"][-1]])


def test_equilibrium_holds_the_sources_and_solves_for_the_state():
    lin = linearize(msd(F0=5.0), at=OperatingPoint(0.0, equilibrium=True))
    assert np.allclose(lin.x, [0.0, 5.0 / 50.0])
    assert not lin.notes


def test_a_free_mass_pushed_has_no_equilibrium_and_says_why():
    doc = model(
        [el("F", "Se", effort="2"), el("J", "1"), el("m", "I", inertance="1")],
        [bond("b1", "F", "J"), bond("b2", "J", "m")],
    )
    with pytest.raises(ModelError) as err:
        linearize(doc, at=OperatingPoint(equilibrium=True))
    (d,) = err.value.diagnostics
    assert d.code == "no-equilibrium" and d.field == "at" and "singular along m.p" in d.message


def test_a_free_mass_at_rest_is_an_equilibrium_that_is_not_isolated():
    doc = model(
        [el("F", "Se", effort="0"), el("J", "1"), el("m", "I", inertance="1")],
        [bond("b1", "F", "J"), bond("b2", "J", "m")],
    )
    lin = linearize(doc, at=OperatingPoint(equilibrium=True))
    assert [n.code for n in lin.notes] == ["not-isolated"] and "m.p" in lin.notes[0].message
    assert lin.to_dict()["time_scales"] == {"slowest": None, "fastest": None}


def test_a_model_without_states_is_refused():
    doc = model([el("E", "Se", effort="1"), el("R", "R", resistance="2")], [bond("b1", "E", "R")])
    with pytest.raises(ModelError) as err:
        linearize(doc, inputs=["E"])
    assert err.value.diagnostics[0].code == "no-states"


# -- the paper's string tube ------------------------------------------------------------------------


def string_tube_reference(doc, taut: bool):
    """The two joints and the two strings written out: M, stiffness and damping on (thetaA, thetaP)."""
    p = {n: float(v.value) for n, v in doc.parameters.items() if isinstance(v.value, (int, float))}
    r = p["r1A"]
    assert all(p[n] == r for n in ("r1A", "r2A", "r1P", "r2P"))
    coupling = np.array([[1.0, -1.0], [-1.0, 1.0]]) * r**2 * (1.0 if taut else 0.0)
    M = np.diag([p["JA"], p["JP"]])
    K = (p["Ks1"] + p["Ks2"]) * coupling
    D = (p["Rs1"] + p["Rs2"]) * coupling + np.diag([p["RjointA"], p["RjointP"]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
    return np.linalg.eigvals(A)


def nonzero(values):
    return [z for z in values if abs(z) > 1e-6]


def test_the_pretensioned_string_tube_has_its_string_mode():
    doc = paper("string_tube_unlike_pretensioned")
    lin = linearize(doc, inputs=["tauA"], outputs=["thetaP"])
    assert same_roots(nonzero(lin.eigenvalues), nonzero(string_tube_reference(doc, taut=True)))
    data = lin.to_dict()
    oscillatory = [m for m in data["modes"] if m["damped_frequency"] > 0]
    assert len(oscillatory) == 1
    string_mode = oscillatory[0]
    assert string_mode["participation"]["Ks1.q"] > 0.05 and string_mode["participation"]["Ks2.q"] > 0.05
    assert {n["code"] for n in data["notes"]} == {"branch"}
    strings = [n for n in data["notes"] if n["elements"] != ["stopP"]]
    assert len(strings) == 2
    assert all("Rs1 * ds1.f" in n["message"] or "Rs2 * ds2.f" in n["message"] for n in strings)
    # the passive joint's stop is inside its range there: its law follows the branch 0
    assert any(
        n["message"].endswith("follows its branch 0.0 at this point; the linear model holds while it does")
        for n in data["notes"]
        if n["elements"] == ["stopP"]
    )


def test_a_slack_string_tube_loses_the_string_mode_and_the_notes_say_why():
    doc = paper("string_tube_unlike_pretensioned")
    lin = linearize(doc, parameters={"F0": -10.0}, inputs=["tauA"], outputs=["thetaP"])
    assert all(abs(z.imag) < 1e-9 for z in lin.eigenvalues)  # no oscillation left
    assert same_roots(nonzero(lin.eigenvalues), nonzero(string_tube_reference(doc, taut=False)))
    messages = [n.message for n in lin.notes]
    assert any(m.startswith("Rs1: max(-Ks1.e, Rs1 * ds1.f) follows its branch -Ks1.e") for m in messages), messages
    assert any(m.startswith("Rs2: max(-Ks2.e, Rs2 * ds2.f) follows its branch -Ks2.e") for m in messages), messages


def test_a_string_exactly_at_zero_tension_is_a_kink():
    lin = linearize(paper("string_tube_unlike"), inputs=["tauA"], outputs=["thetaP"])
    kinks = [n for n in lin.notes if n.code == "kink"]
    assert {n.elements for n in kinks} == {("Rs1",), ("Rs2",)} and all(n.severity == "warning" for n in kinks)


def test_an_output_that_does_not_see_the_input_has_a_zero_response():
    doc = model(
        [
            el("F", "Se", effort="0"),
            el("J", "1"),
            el("m", "I", inertance="1"),
            el("C2", "C", compliance="1", initial=1.0),
            el("R2", "R", resistance="1"),
            el("J2", "0"),
        ],
        [bond("b1", "F", "J"), bond("b2", "J", "m"), bond("b3", "J2", "C2"), bond("b4", "J2", "R2")],
    )
    lin = linearize(doc, inputs=["F"], outputs=["C2.q"], frequencies=FrequencyGrid(0.1, 10.0, 5))
    (resp,) = lin.to_dict()["responses"]
    assert resp["zeros"] == [] and resp["gain"] == 0.0 and resp["magnitude"] == [0.0] * 5


def test_too_many_pairs_are_refused_naming_the_outputs():
    doc = parse_document(chain_document(25))
    outputs = [f"k{i}.q" for i in range(25)] + [f"m{i}.p" for i in range(25)]
    with pytest.raises(ModelError) as err:
        linearize(doc, inputs=["F"] * 1, outputs=outputs * 9)
    assert err.value.diagnostics[0].code == "too-many-pairs" and err.value.diagnostics[0].field == "outputs"
