"""Vector bond graphs (paper Section IV.B): multibonds, matrix parameters, the RigidBody and
CompliantJoint modules, the free body of Fig. 5 and the two-link finger of Figs. 6-7, checked by
physics: conservation laws, an orthonormal R, and a hand-written rigid two-link model."""

import copy
import json
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import bondstudio as bs
from bondstudio.core.diagnostics import ModelError

MODELS = Path(__file__).resolve().parents[2] / "models"


def finger_data():
    return json.loads((MODELS / "two_link_finger.json").read_text())


def test_free_body_conserves_momentum_angular_momentum_and_energy():
    doc = bs.load_document(MODELS / "rigid_body.json")
    r = bs.simulate(doc)
    for name in ("KE", "Lx", "Ly", "Lz", "link__px", "link__py", "link__pz"):
        x = r[name]
        assert np.max(np.abs(x - x[0])) <= 1e-6 * np.max(np.abs(x)), name
    # the body really tumbles: its angular velocity in frame 0 changes
    assert np.ptp(r["link__bJx.f"]) > 0.1
    assert np.max(r["R_error"]) < 1e-9


def test_vector_bond_causality_is_reported_per_multibond():
    analysis = bs.analyze(bs.load_document(MODELS / "two_link_finger.json"))
    assert analysis.ok
    assert set(analysis.causal.storage.values()) == {"integral"}
    for bond in ("g1", "c1", "c3", "c5", "c7"):
        assert analysis.causality[bond] in ("from", "to")
        parts = analysis.flattening.vector_bonds[bond]
        assert parts == [f"{bond}_x", f"{bond}_y", f"{bond}_z"]
        assert {analysis.causality[p] for p in parts} == {analysis.causality[bond]}


def test_finger_conserves_energy_without_damping_or_torques():
    data = finger_data()
    data["parameters"]["D"]["value"] = 0.0
    data["parameters"]["b"]["value"] = 0.0
    data["parameters"]["tau1_0"]["value"] = 0.0
    data["parameters"]["tau2_0"]["value"] = 0.0
    link2 = next(e for e in data["elements"] if e["id"] == "link2")
    link2["parameters"]["angular_velocity"] = [0, 0, 4.0]  # thrown: the joints stretch and swing
    doc = bs.parse_document(data)
    # no damping at all: a conservative, oscillatory system, where an explicit high-order method is best
    r = bs.simulate(doc, t_end=0.5, points=201, rtol=1e-10, atol=1e-14, method="DOP853")
    springs = sum(r[f"{j}__K_{a}.E"] for j in ("j1", "j2") for a in "xyz")
    total = r["KE"] + springs
    assert np.max(springs) > 1e-3 * total[0]  # the joints do store energy on the way
    assert np.max(np.abs(total - total[0])) <= 1e-6 * total[0]


def rigid_two_link(p, t):
    """The same finger with rigid joints, from its Lagrangian (written by hand)."""
    L1, L2, m1, m2, r1, r2, b = (p[k] for k in ("L1", "L2", "m1", "m2", "r1", "r2", "b"))
    a1, a2 = L1 / 2, L2 / 2
    I1 = m1 * (3 * r1**2 + L1**2) / 12
    I2 = m2 * (3 * r2**2 + L2**2) / 12

    def rhs(time, y):
        q1, q2, w1, w2 = y
        c, s = np.cos(q2), np.sin(q2)
        M = np.array(
            [
                [I1 + I2 + m1 * a1**2 + m2 * (L1**2 + a2**2 + 2 * L1 * a2 * c), I2 + m2 * (a2**2 + L1 * a2 * c)],
                [I2 + m2 * (a2**2 + L1 * a2 * c), I2 + m2 * a2**2],
            ]
        )
        h = m2 * L1 * a2 * s
        coriolis = np.array([-h * (2 * w1 * w2 + w2**2), h * w1**2])
        torque = np.array([p["tau1_0"] * np.sin(np.pi * time) - b * w1, p["tau2_0"] * np.sin(np.pi * time) - b * w2])
        return [w1, w2, *np.linalg.solve(M, torque - coriolis)]

    sol = solve_ivp(rhs, (0, t[-1]), [p["q1_0"], p["q2_0"], 0, 0], t_eval=t, rtol=1e-11, atol=1e-13, method="DOP853")
    return sol.y[0], sol.y[1]


def test_joint_angles_converge_to_the_rigid_two_link_model_as_the_stiffness_grows():
    data = finger_data()
    values = {k: v["value"] for k, v in data["parameters"].items()}
    doc = bs.parse_document(data)
    errors = []
    for k in (2e3, 2e4, 2e5):
        r = bs.simulate(doc, parameters={"K": k}, t_end=1.0, points=101, rtol=1e-9, atol=1e-13)
        q1, q2 = rigid_two_link(values, r.t)
        errors.append(max(np.max(np.abs(r["q1"] - q1)), np.max(np.abs(r["q2"] - q2))))
    assert np.ptp(q1) > 0.1  # the finger really moves
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 1e-3
    assert errors[0] / errors[2] > 20  # about 1/K


def test_joint_angle_from_the_relative_rotation_matches_the_integrated_one():
    r = bs.simulate(bs.load_document(MODELS / "two_link_finger.json"), points=101)
    np.testing.assert_allclose(r["q1_R"], r["q1"], atol=1e-6)
    np.testing.assert_allclose(r["q2_R"], r["q2"], atol=1e-6)


def test_without_compliance_the_translational_inertias_take_derivative_causality():
    data = finger_data()
    data["elements"] = [e for e in data["elements"] if e["id"] not in ("j1", "j2", "ground_w")]
    data["bonds"] = [
        {"id": "g1", "from": "ground_v", "to": "link1", "to_port": "O1", "dimension": 3},
        {"id": "c3", "from": "link1", "from_port": "O2", "to": "link2", "to_port": "O2", "dimension": 3},
        {"id": "c7", "from": "tip", "to": "link2", "to_port": "O3", "dimension": 3},
    ]
    data["outputs"] = {}
    analysis = bs.analyze(bs.parse_document(data))
    derivative = sorted(k for k, v in analysis.causal.storage.items() if v == "derivative")
    assert derivative == [f"link{i}__M_{a}" for i in (1, 2) for a in "xyz"]
    assert {d.code for d in analysis.diagnostics} == {"derivative-causality"}


def vector_mass_spring(stiffness, inertance="1"):
    return {
        "format": "bondstudio-model",
        "version": 2,
        "name": "vector mass on a spring",
        "elements": [
            {"id": "v", "type": "1"},
            {"id": "M", "type": "I", "parameters": {"inertance": inertance}, "initial": [1.0, 0.0, 0.5]},
            {"id": "K", "type": "C", "parameters": {"stiffness": stiffness}},
        ],
        "bonds": [
            {"id": "b1", "from": "v", "to": "M", "dimension": 3},
            {"id": "b2", "from": "v", "to": "K", "dimension": 3},
        ],
    }


def test_matrix_stiffness_couples_the_components_like_the_matrix_ode():
    K = [[4.0, 1.0, 0.0], [1.0, 3.0, 0.5], [0.0, 0.5, 2.0]]
    M = [[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.5]]
    doc = bs.parse_document(vector_mass_spring(K, M))
    r = bs.simulate(doc, t_end=3, points=61, rtol=1e-10, atol=1e-12)
    # hand-written: dp/dt = -K q, dq/dt = M^-1 p
    Km, Mi = np.array(K), np.linalg.inv(np.array(M))
    sol = solve_ivp(
        lambda t, y: [*(-Km @ y[3:]), *(Mi @ y[:3])],
        (0, 3),
        [1.0, 0.0, 0.5, 0, 0, 0],
        t_eval=r.t,
        rtol=1e-11,
        atol=1e-13,
    )
    for i, a in enumerate("xyz"):
        np.testing.assert_allclose(r[f"M_{a}.p"], sol.y[i], atol=1e-7)
        np.testing.assert_allclose(r[f"K_{a}.q"], sol.y[3 + i], atol=1e-7)


def test_full_inertia_matrix_is_inverted_symbolically():
    M = [[2.0, 0.3, 0.0], [0.3, 1.0, 0.1], [0.0, 0.1, 0.5]]
    doc = bs.parse_document(vector_mass_spring(5.0, M))
    r = bs.simulate(doc, t_end=1, points=11)
    p = np.array([r[f"M_{a}.p"] for a in "xyz"])
    v = np.array([r[f"b1_{a}.f"] for a in "xyz"])
    np.testing.assert_allclose(np.linalg.inv(np.array(M)) @ p, v, atol=1e-12)


def test_bad_vector_documents_name_the_culprit():
    data = vector_mass_spring([[1.0, 0.0], [0.0, 1.0]])
    with pytest.raises(ModelError) as info:
        bs.analyze(bs.parse_document(data)).raise_for_errors()
    assert "K" in str(info.value) and "3x3" in str(info.value)
    data = copy.deepcopy(finger_data())
    data["bonds"][0]["dimension"] = 1
    analysis = bs.analyze(bs.parse_document(data))
    assert not analysis.ok
    assert any("g1" in d.bonds and "dimension" in d.message for d in analysis.diagnostics)
    data = copy.deepcopy(finger_data())
    data["bonds"][0]["to_port"] = "nope"
    analysis = bs.analyze(bs.parse_document(data))
    assert any(d.code == "bad-port" and "j1" in d.elements for d in analysis.diagnostics)


def test_user_submodel_is_used_by_reference_with_its_own_parameters():
    spring_mass = {
        "parameters": {"m": {"value": 1.0}, "k": {"value": 4.0}},
        "elements": [
            {"id": "v", "type": "1"},
            {"id": "M", "type": "I", "parameters": {"inertance": "m"}},
            {"id": "K", "type": "C", "parameters": {"stiffness": "k"}, "initial": 0.1},
        ],
        "bonds": [{"id": "b1", "from": "v", "to": "M"}, {"id": "b2", "from": "v", "to": "K"}],
        "outputs": {"x": {"expression": "K.q"}},
        "ports": {},
    }
    doc = bs.parse_document(
        {
            "format": "bondstudio-model",
            "version": 2,
            "name": "two oscillators",
            "parameters": {"k2": {"value": 16.0}},
            "modules": {"oscillator": spring_mass},
            "elements": [
                {"id": "a", "type": "module", "module": "oscillator"},
                {"id": "b", "type": "module", "module": "oscillator", "parameters": {"k": "k2"}},
            ],
            "bonds": [],
        }
    )
    r = bs.simulate(doc, t_end=1, points=11, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r["a__x"], 0.1 * np.cos(2 * r.t), atol=1e-7)
    np.testing.assert_allclose(r["b__x"], 0.1 * np.cos(4 * r.t), atol=1e-7)
    # the instance's parameter follows the outer one
    r = bs.simulate(doc, parameters={"k2": 1.0}, t_end=1, points=11, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r["b__x"], 0.1 * np.cos(r.t), atol=1e-7)
