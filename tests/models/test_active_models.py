"""The active prosthesis (Fig. 13), several active joints on one passive joint, the grasp ratio
(eq. 3) and Coulomb bearing friction (eq. 14), checked against the physics they claim."""

from pathlib import Path

import numpy as np
import pytest

import bondstudio as bs

MODELS = Path(__file__).resolve().parents[2] / "models"


def load(name):
    return bs.load_document(MODELS / f"{name}.json")


@pytest.fixture(scope="module")
def active():
    return load("active_prosthesis")


def test_active_prosthesis_is_integrally_causal_and_has_the_named_outputs(active):
    analysis = bs.analyze(active)
    assert analysis.ok and not analysis.diagnostics
    assert set(analysis.causal.storage.values()) == {"integral"}
    result = bs.simulate(active)
    for name in ("thetaA", "thetaP", "tauP", "tau_ref"):
        assert name in result.series


def test_passive_joint_tracks_the_active_one_better_as_KP_grows(active):
    errors = []
    for kp in (2.0, 8.0, 32.0):
        r = bs.simulate(active, parameters={"KP": kp})
        errors.append(np.max(np.abs((r["thetaA"] - r["thetaA"][0]) - (r["thetaP"] - r["thetaP"][0]))))
    assert errors[0] > errors[1] > errors[2]
    # the PD coupling is a spring: the error falls about as 1/KP
    assert errors[0] / errors[2] == pytest.approx(16, rel=0.25)


@pytest.mark.parametrize("alpha", [0.2, 0.5, 1.0])
def test_the_active_joint_feels_alpha_times_the_passive_effort(active, alpha):
    r = bs.simulate(active, parameters={"alpha": alpha})
    assert np.max(np.abs(r["tauP"])) > 1e-5
    np.testing.assert_allclose(r["tau_ref"], alpha * r["tauP"], rtol=1e-12, atol=1e-18)


def test_with_alpha_one_the_device_is_passive_and_the_balance_closes(active):
    r = bs.simulate(active, parameters={"alpha": 1.0}, energy=True)
    assert np.max(np.abs(r["P_ext"])) < 1e-12 * np.max(np.abs(r["P_in"]))
    eb = bs.energy_balance(r)
    assert np.max(np.abs(eb["error"])) < 1e-6 * np.max(np.abs(eb["supplied"]))


def test_with_alpha_below_one_the_external_source_supplies_the_difference(active):
    r = bs.simulate(active, parameters={"alpha": 0.2}, energy=True)
    power = bs.power_balance(r)
    # what the NCTF draws from outside is what its two ports differ by
    np.testing.assert_allclose(power["external"], r["P_ext"], rtol=1e-9, atol=1e-15)
    assert np.max(np.abs(r["P_ext"])) > 0.1 * np.max(np.abs(r["P_in"]))
    # and with it the energy balance still closes: finger + external = stored + dissipated
    eb = bs.energy_balance(r)
    assert np.max(np.abs(eb["error"])) < 1e-6 * np.max(np.abs(eb["supplied"]))
    # the finger pays only alpha of the power that the device passes on to the passive side
    np.testing.assert_allclose(r["A_b4.P"], 0.2 * r["A_b5.P"], rtol=1e-9, atol=1e-18)
    assert np.max(r["A_b5.P"]) > 1e-5


def test_three_active_joints_drive_one_passive_joint_with_the_sum_of_efforts():
    doc = load("multi_active_one_passive")
    r = bs.simulate(doc)
    total = r["tauPI3"] + r["tauPM3"] + r["tauPR3"]
    np.testing.assert_allclose(r["tauP"], total, rtol=1e-12, atol=1e-18)
    # the passive 1-junction sums the efforts: JP dwP/dt = sum - RjointP wP
    jp = doc.parameters["JP"].value
    rp = doc.parameters["RjointP"].value
    wp = r["JP.p"] / jp
    np.testing.assert_allclose(r["bP1.e"], total - rp * wp, rtol=1e-9, atol=1e-15)
    # T1 moves with the resultant: it follows the mean of the active angles
    mean_active = (r["thetaI3"] + r["thetaM3"] + r["thetaR3"]) / 3
    span = np.ptp(mean_active)
    assert span > 0.2
    assert np.max(np.abs(r["thetaT1"] - mean_active)) < 0.05 * span


def test_grasp_motion_ratio_is_the_pulley_ratio_of_eq_3():
    doc = load("grasp_like_I2_T1")
    r = bs.simulate(doc)
    dA = r["thetaA"] - r["thetaA"][0]
    dP = r["thetaP"] - r["thetaP"][0]
    moving = np.abs(dP) > 0.05
    assert moving.sum() > 100
    expected = doc.parameters["r1P"].value / doc.parameters["r1A"].value
    assert expected == 1.5
    np.testing.assert_allclose(dA[moving] / dP[moving], expected, rtol=2e-3)
    # like configuration: same sense of rotation
    assert np.all(np.sign(dA[moving]) == np.sign(dP[moving]))


def test_coulomb_friction_stops_the_joint_and_it_sticks():
    """A joint spun up to w0 with no torque: Coulomb friction Tc stops it at t = J w0 / Tc after
    turning J w0^2 / (2 Tc), and it stays there; a torque below Tc does not move it."""
    doc = bs.parse_document(
        {
            "name": "coasting joint",
            "parameters": {
                "J": {"value": 1e-5},
                "Tc": {"value": 1e-4},
                "w_s": {"value": 1e-4},
                "w0": {"value": 2.0},
                "tau": {"value": 0.0},
            },
            "elements": [
                {"id": "T", "type": "Se", "parameters": {"effort": "tau"}},
                {"id": "w", "type": "1"},
                {"id": "J", "type": "I", "parameters": {"inertance": "J"}, "initial": "J*w0"},
                {"id": "B", "type": "R", "parameters": {"effort_law": "Tc*tanh(f/w_s)"}},
            ],
            "bonds": [
                {"id": "b1", "from": "T", "to": "w"},
                {"id": "b2", "from": "w", "to": "J"},
                {"id": "b3", "from": "w", "to": "B"},
            ],
            "observers": [{"name": "theta", "integrand": "w.f"}],
            "outputs": {"omega": {"expression": "w.f"}},
        }
    )
    r = bs.simulate(doc, t_end=0.5, points=1001, rtol=1e-8, atol=1e-12)
    t_stop = 1e-5 * 2.0 / 1e-4  # 0.2 s
    angle = 1e-5 * 2.0**2 / (2 * 1e-4)  # 0.2 rad
    stopped = r.t > t_stop + 0.01
    assert np.max(np.abs(r["omega"][stopped])) < 1e-3
    assert r["theta"][-1] == pytest.approx(angle, rel=1e-2)
    assert np.ptp(r["theta"][stopped]) < 1e-4  # it sticks
    moving = r.t < t_stop - 0.01
    np.testing.assert_allclose(r["omega"][moving], 2.0 - 1e-4 / 1e-5 * r.t[moving], atol=1e-3)
    # a torque below the friction level: the joint at rest stays (almost) at rest
    r = bs.simulate(doc, parameters={"w0": 0.0, "tau": 0.5e-4}, t_end=0.5)
    assert np.max(np.abs(r["theta"])) < 1e-4


def test_coulomb_bearing_variant_of_the_paper_model_moves_less():
    viscous = bs.simulate(load("string_tube_unlike"))
    coulomb = bs.simulate(load("string_tube_unlike_coulomb"))
    assert np.ptp(coulomb["thetaA"]) < np.ptp(viscous["thetaA"])
    assert np.ptp(coulomb["thetaA"]) > 0.2 * np.ptp(viscous["thetaA"])
