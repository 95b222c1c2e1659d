"""The string-tube models' passive joint stop (issue #15): the passive joint stands for the thumb's
IP joint T3, stopped at its anatomical range (AAOS 1965: 80 degrees of flexion, 20 degrees of
hyperextension) placed on thetaP so that the paper's motion stays inside it.

Inside the range the stop's law is 0 and its relations never flip, so the paper's series are the
model's without the stop. The tau0 slider's top (2 mN m) swung thetaP to -235 degrees without it;
now the thumb is stopped: the first contact is where the unstopped motion crosses the limit, and
once the impact has died out the joint rests on the stop where its spring balances the torque
passed on by the strings. With the string ratio r1P/r1A = 1 and both joints nearly still, that
torque is the finger's own, so Kstop (thetaP_min - thetaP) = tau0 sin(pi t) (the static
deflection), to within the small inertial and damping torques of the slow drive.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest

import bondstudio as bs

MODELS = Path(__file__).resolve().parents[2] / "models"
STOPPED = [
    "string_tube_unlike",
    "string_tube_unlike_pretensioned",
    "string_tube_like",
    "string_tube_unlike_rigid",
    "string_tube_unlike_coulomb",
]
STRONG = {"tau0": 0.002}  # N m, the tau0 slider's top


def data(name: str) -> dict:
    return json.loads((MODELS / f"{name}.json").read_text())


def without_stop(d: dict) -> dict:
    """The same model with the stop's element, bond and outputs taken out."""
    d = copy.deepcopy(d)
    d["elements"] = [e for e in d["elements"] if e["id"] != "stopP"]
    d["bonds"] = [b for b in d["bonds"] if b["from"] != "stopP"]
    d["outputs"] = {k: v for k, v in d["outputs"].items() if k not in ("tau_stop", "P_stop")}
    return d


def values(d: dict) -> dict[str, float]:
    return {k: v["value"] for k, v in d["parameters"].items()}


@pytest.mark.parametrize("name", STOPPED)
def test_the_stop_is_t3s_anatomical_range_with_its_source(name):
    d = data(name)
    p = values(d)
    like = name == "string_tube_like"
    lo, hi = math.degrees(p["thetaP_min"]), math.degrees(p["thetaP_max"])
    # AAOS 1965, thumb IP: 80 degrees of flexion to 20 of hyperextension, a span of 100 degrees
    assert hi - lo == pytest.approx(100.0)
    # unlike: flexion thetaP - 45 degrees; like: 135 degrees - thetaP
    assert (lo, hi) == pytest.approx((55.0, 155.0) if like else (25.0, 125.0))
    assert "Joint Motion: Method of Measuring and Recording" in d["description"]
    for k, unit in (("thetaP_min", "rad"), ("thetaP_max", "rad"), ("Kstop", "N m/rad"), ("Rstop", "N m s/rad")):
        assert d["parameters"][k]["unit"] == unit and d["parameters"][k]["description"]
    (stop,) = [e for e in d["elements"] if e["id"] == "stopP"]
    assert stop["type"] == "Se" and "where(" in stop["parameters"]["effort"]
    assert {"from": "stopP", "to": "wP"}.items() <= next(b for b in d["bonds"] if b["from"] == "stopP").items()
    assert "stopP" in d["layout"]["elements"]


def test_the_grasp_model_s_passive_joint_t1_gets_no_t3_stop():
    d = data("grasp_like_I2_T1")
    assert "stopP" not in {e["id"] for e in d["elements"]} and "thetaP_min" not in d["parameters"]


@pytest.mark.parametrize("name", ["string_tube_unlike", "string_tube_like", "string_tube_unlike_rigid"])
def test_the_paper_motion_stays_inside_the_range_and_its_series_are_unchanged(name):
    d = data(name)
    r = bs.simulate(bs.parse_document(d))
    r0 = bs.simulate(bs.parse_document(without_stop(d)))
    p = values(d)
    assert p["thetaP_min"] < np.min(r["thetaP"]) and np.max(r["thetaP"]) < p["thetaP_max"]
    assert np.all(r["tau_stop"] == 0.0)
    assert [e for e in r.stats.get("events", []) if e["element"] == "stopP"] == []
    for k in ("thetaA", "thetaP", "omegaA", "omegaP", "P_in"):
        np.testing.assert_allclose(r[k], r0[k], rtol=1e-9, atol=1e-12, err_msg=k)


@pytest.mark.parametrize(("name", "side"), [("string_tube_unlike", "min"), ("string_tube_like", "max")])
def test_a_large_tau0_stops_the_thumb_at_its_limit(name, side):
    d = data(name)
    p = values(d)
    limit = p[f"thetaP_{side}"]
    k, c = p["Kstop"], p["Rstop"]
    r = bs.simulate(bs.parse_document(d), parameters=STRONG, points=2001)
    free = bs.simulate(bs.parse_document(without_stop(d)), parameters=STRONG, points=2001)
    t, th = r.t, r["thetaP"]
    sense = 1.0 if side == "min" else -1.0  # the stop pushes thetaP up from min, down from max
    # without the stop the thumb swings far past its range (to -235 degrees unlike)
    assert sense * (limit - (np.min(free["thetaP"]) if side == "min" else np.max(free["thetaP"]))) > math.radians(200)

    # the events: the first contact is listed under stopP, where the free motion crosses the limit
    hits = [e for e in r.stats["events"] if e["element"] == "stopP" and e["now"]]
    assert hits, r.stats["events"]
    first = hits[0]
    assert first["relation"] == ("thetaP < thetaP_min" if side == "min" else "thetaP > thetaP_max")
    g = sense * (free["thetaP"] - limit)  # > 0 inside the range
    i = int(np.argmax(g < 0))
    crossing = t[i - 1] + (t[i] - t[i - 1]) * g[i - 1] / (g[i - 1] - g[i])
    assert abs(first["t"] - crossing) < 1e-4
    before = t < first["t"]
    np.testing.assert_allclose(th[before], free["thetaP"][before], rtol=1e-7, atol=1e-9)

    # the stop's torque is its law: Kstop (limit - thetaP) - Rstop omegaP beyond a limit, 0 inside
    # (the drive turning back at t = 1 s swings the thumb onto its other stop later on)
    beyond = sense * (limit - th) > 0
    other = p["thetaP_max" if side == "min" else "thetaP_min"]
    past = beyond | (sense * (th - other) > 0)
    nearest = np.where(beyond, limit, other)
    np.testing.assert_allclose(r["tau_stop"][past], k * (nearest - th)[past] - c * r["omegaP"][past], atol=1e-12)
    assert np.all(r["tau_stop"][~past] == 0.0)

    # resting on the stop (impact over) until the drive turns back at t = 1 s: the static
    # deflection Kstop |thetaP - limit| = tau0 sin(pi t), the torque the strings pass on
    rest = (t > 0.6) & (t < 0.95)
    assert np.all(beyond[rest])
    torque = STRONG["tau0"] * np.sin(math.pi * t[rest])
    # the thumb is still but for a creep of under 1 mrad/s as the drive eases, whose damping
    # torque Rstop omegaP (under 1e-5 N m) the spring carries too
    creep = 1e-3
    assert np.max(np.abs(r["omegaP"][rest])) < creep
    np.testing.assert_allclose(k * sense * (limit - th[rest]), torque, rtol=0.005, atol=c * creep)
    # so the thumb is held within a fraction of a degree of the limit the whole time
    assert np.max(sense * (limit - th)) < 0.02  # rad: the impact's deepest press, k x^2/2 <= its energy
