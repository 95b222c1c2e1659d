"""Normalised parameter sensitivities against closed forms and an independent reference.

An RC circuit charged by a step has ``q = C V (1 - exp(-t / RC))``, whose derivatives in R, C and
V are written by hand; a mass-spring-damper's sensitivities are checked against the forward
sensitivity equations integrated by scipy on a hand-written model (no part of the engine); the
ranking puts the parameter that matters first, and a switch (an end stop moving with the
parameter) is located in every run rather than stepped over.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bondstudio.analyses.sensitivity import check, sensitivity, simulation_runner
from bondstudio.core.diagnostics import ModelError
from tests.engine.engine_helpers import bond, el, model

R, C, V = 2.0, 0.5, 3.0


def rc(t_end: float = 4.0, points: int = 401):
    return model(
        [el("E", "Se", effort="V"), el("J", "1"), el("Rr", "R", resistance="R"), el("Cc", "C", compliance="C")],
        [bond("b1", "E", "J"), bond("b2", "J", "Rr"), bond("b3", "J", "Cc")],
        parameters={"V": V, "R": R, "C": C, "unused": 7.0},
        simulation={"t_end": t_end, "points": points},
    )


def test_the_rc_charge_sensitivities_are_those_of_its_closed_form():
    doc = rc()
    s = sensitivity(doc, ["Cc.q"], simulation_runner(doc), vary=["R", "C", "V", "unused"])
    t = s.t
    tau = R * C
    x = t / tau
    # dq/dR = -C V (t / (R^2 C)) e^(-x); dq/dC = V (1 - e^(-x)) - V (t / (R C)) e^(-x); dq/dV = C (1 - e^(-x))
    dq = {
        "R": -C * V * t / (R * R * C) * np.exp(-x),
        "C": V * (1 - np.exp(-x)) - V * x * np.exp(-x),
        "V": C * (1 - np.exp(-x)),
    }
    for name, expected in dq.items():
        np.testing.assert_allclose(s.derivative["Cc.q"][name], expected, atol=2e-6)
    # normalised: (R / q) dq/dR = -x e^-x / (1 - e^-x), (V / q) dq/dV = 1 exactly
    given = t > 0.05
    np.testing.assert_allclose(s.normalised["Cc.q"]["V"][given], 1.0, atol=1e-5)
    with np.errstate(invalid="ignore"):
        expected_r = -x * np.exp(-x) / (1 - np.exp(-x))
    np.testing.assert_allclose(s.normalised["Cc.q"]["R"][given], expected_r[given], atol=1e-4)
    assert np.isnan(s.normalised["Cc.q"]["R"][0])  # q(0) = 0: (p / q) is not given there
    # a parameter the circuit does not use moves nothing, and ranks last
    assert np.all(s.derivative["Cc.q"]["unused"] == 0.0)
    order = [r.parameter for r in s.ranking["Cc.q"]]
    assert order[0] == "V" and order[-1] == "unused"
    assert s.runs == 1 + 2 * 4


M, K, B, F0 = 1.5, 40.0, 0.8, 2.0


def msd():
    return model(
        [
            el("F", "Se", effort="F0*sin(3*t)"),
            el("J", "1"),
            el("m", "I", inertance="M"),
            el("k", "C", stiffness="K"),
            el("b", "R", resistance="B"),
        ],
        [bond("b1", "F", "J"), bond("b2", "J", "m"), bond("b3", "J", "k"), bond("b4", "J", "b")],
        parameters={"M": M, "K": K, "B": B, "F0": F0},
        simulation={"t_end": 5.0, "points": 501},
    )


def forward_sensitivities(t: np.ndarray) -> dict[str, np.ndarray]:
    """dx/dK and dx/dB of m x'' + b x' + k x = F0 sin 3t from the forward sensitivity equations
    (the model differentiated by hand and integrated with scipy beside it)."""

    def rhs(s, z):
        x, v, xk, vk, xb, vb = z
        a = (F0 * math.sin(3 * s) - B * v - K * x) / M
        ak = (-B * vk - K * xk - x) / M
        ab = (-B * vb - K * xb - v) / M
        return [v, a, vk, ak, vb, ab]

    sol = solve_ivp(rhs, (0, t[-1]), [0.0] * 6, t_eval=t, rtol=1e-11, atol=1e-13, method="DOP853")
    return {"x": sol.y[0], "K": sol.y[2], "B": sol.y[4]}


def test_the_mass_spring_damper_matches_the_forward_sensitivity_equations():
    doc = msd()
    s = sensitivity(doc, ["k.q"], simulation_runner(doc), vary=["K", "B"])
    ref = forward_sensitivities(s.t)
    scale = np.abs(ref["K"]).max()
    np.testing.assert_allclose(s.derivative["k.q"]["K"], ref["K"], atol=2e-5 * scale)
    np.testing.assert_allclose(s.derivative["k.q"]["B"], ref["B"], atol=2e-5 * np.abs(ref["B"]).max())
    # the stiffness sets the response well below resonance: it ranks above the light damping
    assert [r.parameter for r in s.ranking["k.q"]] == ["K", "B"]
    assert s.ranking["k.q"][0].peak_t is not None


def test_a_contact_that_moves_with_the_parameter_is_located_in_every_run(monkeypatch):
    """A ball dropped from h0 onto a stiff, damped floor (the events tests' ball): its height's
    derivative in h0 through the first contact and rebound, against the same central difference
    of the piecewise closed form. Before contact it is 1; in contact it swings with the shifted
    contact instants, which a stepped-over switch would smear."""
    from tests.engine import test_events as ev

    doc = ev.ball(t_end=0.8, points=801)
    s = sensitivity(doc, ["floor.q"], simulation_runner(doc), vary=["h0"])
    heights = []
    for h0 in (ev.H0 * (1 + 1e-3), ev.H0 * (1 - 1e-3)):
        monkeypatch.setattr(ev, "H0", h0)
        _, height = ev.ball_closed_form(0.8)
        heights.append(np.array([height(ti) for ti in s.t]))
    expected = (heights[0] - heights[1]) / (2e-3 * 1.0)
    free = s.t < math.sqrt(2 / ev.G) - 1e-3
    np.testing.assert_allclose(s.derivative["floor.q"]["h0"][free], 1.0, atol=1e-6)
    assert expected[~free].min() < 0.0  # the contact turns it round: the check below is a real one
    np.testing.assert_allclose(s.derivative["floor.q"]["h0"], expected, atol=1e-6)


@pytest.mark.parametrize(
    ("outputs", "vary", "step", "field"),
    [
        ([], ["R"], 1e-3, "outputs"),
        (["Cc.q"], ["nope"], 1e-3, "vary[0]"),
        (["Cc.q"], ["R", "R"], 1e-3, "vary"),
        (["Cc.q"], ["R"], 0.0, "step"),
        (["Cc.q"], ["R"], float("nan"), "step"),
        (["x"] * 9, ["R"], 1e-3, "outputs"),
    ],
)
def test_a_request_that_cannot_be_answered_names_its_field(outputs, vary, step, field):
    with pytest.raises(ModelError) as info:
        check(rc(), outputs, vary, step)
    assert field in [d.field for d in info.value.diagnostics]


def test_an_unknown_output_is_named_and_a_zero_parameter_noted():
    doc = rc()
    with pytest.raises(ModelError) as info:
        sensitivity(doc, ["Cc.q", "<b>nope</b>"], simulation_runner(doc), vary=["R"])
    assert [d.field for d in info.value.diagnostics] == ["outputs[1]"]
    s = sensitivity(doc, ["Cc.q"], simulation_runner(doc), vary=["R", "unused"], parameters={"unused": 0.0})
    assert [(d.code, d.field) for d in s.notes] == [("zero-parameter", "unused")]
    assert np.all(s.normalised["Cc.q"]["unused"] == 0.0)
    assert s.runs == 3  # the zero parameter costs no run
