"""The paper's models (Vaz & Hirai, Section IV.C) against what its figures show (ranges in
PAPER.md), the rigid-string model against the hand-derived reflected-inertia ODE, and the
compliant model converging to the rigid one as the string stiffness grows."""

from __future__ import annotations

import math

import numpy as np
import pytest
from engine_helpers import paper

import bondstudio as bs

TAU0, JA, JP, RJ, R = 5e-4, 1e-5, 1.2e-5, 1e-4, 0.01
THETA_A0, THETA_P0 = math.radians(60), math.radians(120)


@pytest.fixture(scope="module")
def unlike() -> bs.Result:
    return bs.simulate(paper("string_tube_unlike"), points=801)


@pytest.fixture(scope="module")
def pretensioned() -> bs.Result:
    return bs.simulate(paper("string_tube_unlike_pretensioned"), points=801)


@pytest.fixture(scope="module")
def like() -> bs.Result:
    return bs.simulate(paper("string_tube_like"), points=801)


def rigid_closed_form(t, n=1.0, tau0=TAU0):
    """(JA + n^2 JP) w' + (RjA + n^2 RjP) w = tau0 sin(pi t), w(0) = 0: w, w' and the angle rise."""
    J, Rd = JA + n * n * JP, RJ + n * n * RJ
    a, k = Rd / J, tau0 / (J * ((Rd / J) ** 2 + math.pi**2))
    pi = math.pi
    w = k * (a * np.sin(pi * t) - pi * np.cos(pi * t) + pi * np.exp(-a * t))
    dw = k * (a * pi * np.cos(pi * t) + pi * pi * np.sin(pi * t) - a * pi * np.exp(-a * t))
    rise = k * (a * (1 - np.cos(pi * t)) / pi - np.sin(pi * t) + pi * (1 - np.exp(-a * t)) / a)
    return w, dw, rise


def test_the_models_carry_the_section_iv_c_values():
    doc = paper("string_tube_unlike")
    p = {k: v.value for k, v in doc.parameters.items()}
    assert (p["JA"], p["JP"], p["Ks1"], p["Ks2"], p["Rs1"], p["Rs2"]) == (1e-5, 1.2e-5, 1e5, 1e5, 100.0, 100.0)
    assert p["r1A"] == p["r2A"] == p["r1P"] == p["r2P"] == 0.01 and p["RjointA"] == p["RjointP"] == 1e-4
    assert p["thetaA0"] == pytest.approx(THETA_A0) and p["thetaP0"] == pytest.approx(THETA_P0)
    assert doc.simulation.t_end == 2.0
    ids = {e.id for e in doc.elements}
    assert {"JA", "JP", "Ks1", "Ks2", "Rs1", "Rs2", "RjA", "RjP", "tauA"} <= ids
    assert {o.name for o in doc.observers} == {"thetaA", "thetaP"}
    assert {"omegaA", "omegaP", "F1", "F2", "P_in", "P_RjA", "P_RjP"} <= set(doc.outputs)
    # tension only (eq. 13) is in the model's laws, not special-cased in code
    assert all("max(" in str(e.parameters.get("effort_law", "")) for e in doc.elements if e.id in ("Rs1", "Rs2"))


# --------------------------------------------------------------------------------------------
# Fig. 8: joint angles and rates


def test_fig_8_angles(unlike):
    t, thA, thP = unlike.t, unlike["thetaA"], unlike["thetaP"]
    assert thA[0] == pytest.approx(1.0472, abs=1e-4) and thP[0] == pytest.approx(2.0944, abs=1e-4)
    assert 2.5 < thA.max() < 2.7 and 0.9 < t[np.argmax(thA)] < 1.2
    assert 0.45 < thP.min() < 0.65 and 0.9 < t[np.argmin(thP)] < 1.2
    assert thA[-1] < 1.3 and thP[-1] > 1.85, "and they come back"
    # unlike: the joints turn in opposite senses, by the same angle (equal radii)
    np.testing.assert_allclose(thP - THETA_P0, -(thA - THETA_A0), atol=1e-4)


def test_fig_8_rates_mirror_each_other(unlike):
    t, wA, wP = unlike.t, unlike["omegaA"], unlike["omegaP"]
    assert 2.2 < wA.max() < 2.6 and 2.2 < -wA.min() < 2.6
    assert 2.2 < wP.max() < 2.6
    first = (t > 0.01) & (t < 1.0)
    assert np.all(wA[first] > 0) and np.all(wP[first] < 0), "active positive in the first second"
    assert np.max(np.abs(wA + wP)) < 1e-3 * wA.max()
    assert wA[0] == 0.0 and wP[0] == 0.0


# --------------------------------------------------------------------------------------------
# Fig. 9: tensions without pretension, Fig. 10: with 10 N pretension


def test_fig_9_string_1_pulls_in_the_first_second_string_2_in_the_second(unlike):
    t, F1, F2 = unlike.t, unlike["F1"], unlike["F2"]
    assert np.all(F1 >= 0) and np.all(F2 >= 0), "strings pull only"
    assert 0.022 < F1.max() < 0.028 and 0.022 < F2.max() < 0.028
    assert F1.max() == pytest.approx(F2.max(), rel=0.02)
    assert 0.3 < t[np.argmax(F1)] < 0.7 and 1.3 < t[np.argmax(F2)] < 1.7
    first, second = (t > 0.005) & (t < 0.99), (t > 1.005) & (t < 1.99)
    assert np.all(F1[first] > 0) and np.all(F2[second] > 0)
    assert np.all(F1[second] == 0.0) and np.all(F2[first] == 0.0), "zero the rest of the time"


def test_fig_10_pretension_keeps_both_strings_near_10_newtons(pretensioned):
    for name in ("F1", "F2"):
        F = pretensioned[name]
        assert F[0] == pytest.approx(10.0, rel=1e-12)
        assert 0.010 < np.max(np.abs(F - 10.0)) < 0.015  # 10 +/- 0.013 N
    # one string gains what the other loses
    np.testing.assert_allclose(pretensioned["F1"] - 10, -(pretensioned["F2"] - 10), atol=2e-4)


def test_pretension_leaves_the_motion_and_the_powers_unchanged(unlike, pretensioned):
    for name in ("thetaA", "thetaP"):
        assert np.max(np.abs(pretensioned[name] - unlike[name])) < 1e-4
    for name in ("omegaA", "omegaP"):
        assert np.max(np.abs(pretensioned[name] - unlike[name])) < 1e-4 * np.max(np.abs(unlike[name]))
    for name in ("P_in", "P_JA", "P_JP", "P_RjA", "P_RjP"):
        assert np.max(np.abs(pretensioned[name] - unlike[name])) < 1e-4 * np.max(np.abs(unlike["P_in"]))


# --------------------------------------------------------------------------------------------
# Fig. 11: power transactions


def test_fig_11_input_power_and_where_it_goes(unlike):
    P_in = unlike["P_in"]
    assert 1.10e-3 < P_in.max() < 1.20e-3
    np.testing.assert_allclose(P_in, TAU0 * np.sin(np.pi * unlike.t) * unlike["omegaA"], rtol=1e-12, atol=1e-18)
    # into accelerating the two fingers and the two bearings (the strings take almost nothing)
    parts = unlike["P_JA"] + unlike["P_JP"] + unlike["P_RjA"] + unlike["P_RjP"]
    assert np.max(np.abs(P_in - parts)) < 1e-3 * P_in.max()
    np.testing.assert_allclose(unlike["P_RjA"], RJ * unlike["omegaA"] ** 2, rtol=1e-12)
    assert np.all(unlike["P_RjA"] >= 0) and np.all(unlike["P_RjP"] >= 0)


@pytest.mark.parametrize(
    "name", ["string_tube_unlike", "string_tube_unlike_pretensioned", "string_tube_like", "string_tube_unlike_rigid"]
)
def test_power_balance_residual_is_zero(name):
    r = bs.simulate(paper(name), points=401, energy=True)
    pb = bs.power_balance(r)
    scale = np.max(np.abs(pb["input"]))
    assert 1.1e-3 < scale < 1.2e-3
    assert np.max(np.abs(pb["residual"])) < 1e-10 * scale
    eb = bs.energy_balance(r)
    assert np.max(np.abs(eb["error"])) < 1e-6 * np.max(np.abs(eb["supplied"]))


# --------------------------------------------------------------------------------------------
# Like configuration


def test_like_configuration_turns_the_passive_joint_the_same_sense(like, unlike):
    np.testing.assert_allclose(like["omegaP"], like["omegaA"], atol=1e-3 * like["omegaA"].max())
    rise_A = like["thetaA"] - like["thetaA"][0]
    rise_P = like["thetaP"] - like["thetaP"][0]
    np.testing.assert_allclose(rise_P, rise_A, atol=1e-4)
    assert rise_P.max() > 1.4
    # the same motion as the unlike one, mirrored on the passive side
    np.testing.assert_allclose(like["omegaA"], unlike["omegaA"], atol=1e-6)
    np.testing.assert_allclose(like["omegaP"], -unlike["omegaP"], atol=1e-6)
    assert np.all(like["F1"] >= 0) and 0.022 < like["F1"].max() < 0.028


def test_pulley_radii_set_the_motion_ratio_eq_3():
    """d(thetaA)/d(thetaP) = -r1P/r1A (unlike): a larger passive pulley turns the passive joint less."""
    r = bs.simulate(paper("string_tube_unlike"), parameters={"r1P": 0.015, "r2P": 0.015}, points=401)
    rise_A = r["thetaA"] - r["thetaA"][0]
    rise_P = r["thetaP"] - r["thetaP"][0]
    np.testing.assert_allclose(rise_P, -(0.01 / 0.015) * rise_A, atol=2e-4)


# --------------------------------------------------------------------------------------------
# Rigid strings: derivative causality, reflected inertia


def test_rigid_model_matches_the_reflected_inertia_closed_form():
    r = bs.simulate(paper("string_tube_unlike_rigid"), rtol=1e-10, atol=1e-12, points=401)
    w, dw, rise = rigid_closed_form(r.t)
    tol = 300 * 1e-10 * np.max(np.abs(w))
    assert np.max(np.abs(r["omegaA"] - w)) < tol
    assert np.max(np.abs(r["omegaP"] + w)) < tol
    assert np.max(np.abs(r["thetaA"] - (THETA_A0 + rise))) < 300 * 1e-10 * 3
    assert np.max(np.abs(r["thetaP"] - (THETA_P0 - rise))) < 300 * 1e-10 * 3
    # the single rigid string carries the torque the passive link needs; it may push (no clipping)
    tension = (TAU0 * np.sin(np.pi * r.t) - RJ * w - JA * dw) / R
    np.testing.assert_allclose(r["F"], tension, atol=1e-6 * np.max(np.abs(tension)))
    assert r["F"].min() < -0.02 and r["F"].max() > 0.02
    # the passive inertia has no state, but its momentum and energy are in the result
    np.testing.assert_allclose(r["JP.E"], JP * w**2 / 2, rtol=1e-6, atol=1e-7 * np.max(JP * w**2 / 2))
    assert "JP.p" not in r.columns


def test_rigid_model_with_a_pulley_ratio():
    r = bs.simulate(paper("string_tube_unlike_rigid"), parameters={"r1A": 0.02}, rtol=1e-10, atol=1e-12, points=201)
    w, _, _ = rigid_closed_form(r.t, n=2.0)
    assert np.max(np.abs(r["omegaA"] - w)) < 300 * 1e-10 * np.max(np.abs(w))
    np.testing.assert_allclose(r["omegaP"], -2.0 * r["omegaA"], rtol=1e-12)


def test_compliant_model_converges_to_the_rigid_one_as_ks_grows():
    w, _, rise = rigid_closed_form(np.linspace(0.0, 2.0, 401))
    errors = []
    for ks in (1e3, 1e4, 1e5, 1e6):
        r = bs.simulate(
            paper("string_tube_unlike"), parameters={"Ks1": ks, "Ks2": ks}, rtol=1e-10, atol=1e-14, points=401
        )
        errors.append(np.max(np.abs(r["omegaA"] - w)))
        assert np.max(np.abs(r["thetaA"] - (THETA_A0 + rise))) < 2 * errors[-1]
    assert all(b < 0.2 * a for a, b in zip(errors, errors[1:])), errors
    assert errors[-1] < 1e-5 * np.max(np.abs(w))
