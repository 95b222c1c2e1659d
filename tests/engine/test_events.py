"""Switching laws located as events, checked against closed forms and hand-written references.

Every relation in a law (``where``, ``step``, ``max``, a comparison ...) is held while the
integrator steps and its crossing is located: a time event lands on its instant, a bouncing
ball's contacts start and end where the piecewise closed form says, a diode switches where a
hand-written scipy reference (its own event location) switches, and a law that flips faster than
anything can follow is reported as chattering, naming its element.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import bondstudio as bs
from bondstudio.pipeline.analysis import analyze
from bondstudio.pipeline.switching import find_switching
from tests.engine.engine_helpers import bond, el, model

METHODS = sorted(n for n, i in bs.INTEGRATORS.items() if not i.fixed_step)
#: The fixed-step teaching methods, with a step and the error their order gives at it.
FIXED = {"Euler": (1e-4, 2e-4), "SymplecticEuler": (1e-4, 2e-4), "RK4": (1e-3, 1e-9)}
TIGHT = {"rtol": 1e-10, "atol": 1e-12}


def rc_step(drive: str, t_end: float = 1.0, points: int = 101, **parameters: float):
    """An RC circuit driven by ``drive``: Se -> 1 -> (R, C), the charge starting at 0."""
    return model(
        [
            el("E", "Se", effort=drive),
            el("J", "1"),
            el("R", "R", resistance="R0"),
            el("C", "C", compliance="C0", initial=0.0),
        ],
        [bond("b1", "E", "J"), bond("b2", "J", "R"), bond("b3", "J", "C")],
        parameters={"R0": 0.5, "C0": 0.2, "V": 2.0, **parameters},
        simulation={"t_end": t_end, "points": points},
    )


def rc_charge(t: np.ndarray, t_on: float, V: float = 2.0, R: float = 0.5, C: float = 0.2) -> np.ndarray:
    return np.where(t >= t_on, C * V * (1.0 - np.exp(-(t - t_on) / (R * C))), 0.0)


# -- which laws switch ---------------------------------------------------------------------------


def test_the_relations_of_the_laws_are_found_and_shared():
    doc = rc_step("V*step(t - 0.3) + 0*abs(t - 0.3) + max(t, 0.5) - max(t, 0.5)")
    switching = find_switching(analyze(doc).system)
    assert switching is not None
    ops = sorted((r.op, r.element) for r in switching.relations)
    # step(t - 0.3) and abs(t - 0.3) both hold "t - 0.3 >= 0": one relation; max(t, 0.5) another
    assert ops == [(">=", "E"), (">=", "E")]


def test_smooth_laws_and_relations_of_parameters_are_not_held():
    assert find_switching(analyze(rc_step("V*sin(3*t)")).system) is None
    # a relation of parameters alone cannot flip during a run
    assert find_switching(analyze(rc_step("where(V > 1, V, 0)")).system) is None


# -- time events ---------------------------------------------------------------------------------


@pytest.mark.parametrize("method", METHODS)
def test_a_step_in_time_is_hit_exactly(method):
    t_on = 0.31372549  # between two output times
    r = bs.simulate(rc_step(f"V*step(t - {t_on})"), method=method, **TIGHT)
    assert r.stats["event_count"] == 1
    (event,) = r.stats["events"]
    assert event["t"] == pytest.approx(t_on, abs=1e-12)
    assert event["element"] == "E" and event["now"] is True
    np.testing.assert_allclose(r["C.q"], rc_charge(r.t, t_on), atol=2e-8)


@pytest.mark.parametrize("method", sorted(FIXED))
def test_a_fixed_step_method_lands_on_the_time_event_too(method):
    """A teaching method steps by its fixed step, but still stops at the switch and restarts
    there: the step's error is its order's, the event's time is exact."""
    step, error = FIXED[method]
    t_on = 0.31372549
    r = bs.simulate(rc_step(f"V*step(t - {t_on})"), method=method, max_step=step)
    (event,) = r.stats["events"]
    assert event["t"] == pytest.approx(t_on, abs=1e-12)
    np.testing.assert_allclose(r["C.q"], rc_charge(r.t, t_on), atol=error * 10)


def test_a_pulse_switches_on_and_off_at_its_edges():
    r = bs.simulate(rc_step("V*pulse(t - 0.2, 0.25)"), **TIGHT)
    assert [round(e["t"], 12) for e in r.stats["events"]] == [0.2, 0.45]
    assert [e["now"] for e in r.stats["events"]] == [True, False]
    # after the pulse the capacitor discharges through R from its charge at 0.45
    q_end = rc_charge(np.array([0.45]), 0.2)[0]
    late = r.t > 0.45
    np.testing.assert_allclose(r["C.q"][late], q_end * np.exp(-(r.t[late] - 0.45) / 0.1), atol=2e-8)


# -- the diode: where it switches ----------------------------------------------------------------


def diode_switch_times(t_end: float) -> list[float]:
    """The rectifier of tests/security/test_switching_laws.py by hand: the instants its diode
    effort 2 sin 3t - q crosses 0, located by scipy's own event finder, piece by piece."""
    r_on = 4.0

    def effort(t, q):
        return 2.0 * math.sin(3.0 * t) - q[0]

    effort.terminal = True
    t, q, on, times = 0.0, 0.05, effort(0.0, [0.05]) > 0, []
    while True:
        effort.direction = -1.0 if on else 1.0
        sol = solve_ivp(
            (lambda t, q: [effort(t, q) / r_on]) if on else (lambda t, q: [0.0]),
            (t, t_end),
            [q],
            method="DOP853",
            rtol=1e-12,
            atol=1e-14,
            events=effort,
            max_step=1e-3,
        )
        if sol.status != 1:
            return times
        t, q, on = float(sol.t_events[0][0]), float(sol.y_events[0][0][0]), not on
        times.append(t)
        t += 1e-12


@pytest.mark.parametrize("method", METHODS + sorted(FIXED))
def test_the_diode_switches_where_the_reference_does(method):
    doc = model(
        [
            el("V", "Se", effort="2*sin(3*t)"),
            el("J", "1"),
            el("D", "R", flow_law="e/R_on if e > 0 else 0"),
            el("Cap", "C", compliance=1.0, initial=0.05),
        ],
        [bond("b1", "V", "J"), bond("b2", "J", "D"), bond("b3", "J", "Cap")],
        parameters={"R_on": 4.0},
        simulation={"t_end": 4.0, "points": 201},
    )
    step, error = FIXED.get(method, (None, 1e-7))
    r = bs.simulate(doc, method=method, max_step=step, **TIGHT)
    expected = diode_switch_times(4.0)
    assert len(expected) >= 3
    times = [e["t"] for e in r.stats["events"]]
    np.testing.assert_allclose(times, expected, atol=max(error, 1e-7) * 10)
    assert all(e["element"] == "D" and e["relation"] == "b2.e > 0" for e in r.stats["events"])
    assert [e["now"] for e in r.stats["events"]] == [i % 2 == 0 for i in range(len(times))]


# -- a bouncing ball on a stiff, damped contact --------------------------------------------------

M, G, K, CD, H0 = 1.0, 9.81, 1e5, 20.0, 1.0


def ball(t_end: float = 2.5, points: int = 2501):
    """Gravity (Se) on a mass (I) at a 1-junction whose flow is the ball's upward velocity; the
    floor is a C whose displacement is the height: while it is below 0 a spring and damper push
    back (a where-law), above it nothing."""
    return model(
        [
            el("g", "Se", effort="-m*g0"),
            el("v", "1"),
            el("ball", "I", inertance="m", initial=0.0),
            el("floor", "C", effort_law="where(q < 0, k*q + c*f, 0)", initial="h0"),
        ],
        [bond("b1", "g", "v"), bond("b2", "v", "ball"), bond("b3", "v", "floor")],
        parameters={"m": M, "g0": G, "k": K, "c": CD, "h0": H0},
        simulation={"t_end": t_end, "points": points},
    )


def ball_closed_form(t_end: float) -> tuple[list[float], callable]:
    """The switching instants and the height, phase by phase: free flight is a parabola; in
    contact m x'' = -m g - k x - c x' is a damped oscillation about -m g / k, left where x
    returns to 0 (the root of the closed form, by Brent's method)."""
    w = math.sqrt(K / M)
    zeta = CD / (2 * math.sqrt(K * M))
    wd = w * math.sqrt(1 - zeta**2)
    xs = -M * G / K
    phases = []  # (start, kind, x0, v0)
    t, x, v, times = 0.0, H0, 0.0, []
    while t < t_end:
        # flight: x + v s - g s^2 / 2 = 0 at the next contact
        s = (v + math.sqrt(v * v + 2 * G * x)) / G
        phases.append((t, "flight", x, v))
        t, v = t + s, v - G * s
        times.append(t)
        a, b = -xs, (v + zeta * w * (-xs)) / wd

        def height(s, a=a, b=b):
            return xs + math.exp(-zeta * w * s) * (a * math.cos(wd * s) + b * math.sin(wd * s))

        def speed(s, a=a, b=b):
            e = math.exp(-zeta * w * s)
            return e * ((-zeta * w * a + wd * b) * math.cos(wd * s) + (-zeta * w * b - wd * a) * math.sin(wd * s))

        phases.append((t, "contact", a, b))
        s = brentq(height, 0.5 * math.pi / wd, 1.5 * math.pi / wd, xtol=1e-15)
        t, x, v = t + s, 0.0, speed(s)
        times.append(t)

    def at(ti: float) -> float:
        start, kind, p0, p1 = next(p for p in reversed(phases) if p[0] <= ti)
        s = ti - start
        if kind == "flight":
            return p0 + p1 * s - G * s * s / 2
        return xs + math.exp(-zeta * w * s) * (p0 * math.cos(wd * s) + p1 * math.sin(wd * s))

    return [x for x in times if x <= t_end], at


def test_the_ball_bounces_where_the_closed_form_says():
    t_end = 2.5
    r = bs.simulate(ball(t_end), **TIGHT)
    times, height = ball_closed_form(t_end)
    assert len(times) == 6  # three contacts, each entered and left
    np.testing.assert_allclose([e["t"] for e in r.stats["events"]], times, atol=1e-6)
    assert [e["now"] for e in r.stats["events"]] == [True, False] * 3
    expected = np.array([height(ti) for ti in r.t])
    np.testing.assert_allclose(r["floor.q"], expected, atol=1e-5)
    # each bounce returns a fraction of the height: e^2, with e = exp(-zeta pi / sqrt(1 - zeta^2))
    apex = [r["floor.q"][(r.t > a) & (r.t < b)].max() for a, b in zip(times[1::2], times[2::2])]
    zeta = CD / (2 * math.sqrt(K * M))
    e = math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    assert apex[0] == pytest.approx(H0 * e**2, rel=2e-3)  # (gravity in contact shifts it slightly)


# -- chattering: Coulomb friction sticks ---------------------------------------------------------


def rubbing_mass(force: str, initial: float, t_end: float, points: int, **parameters: float):
    """A mass (I) pushed by ``force`` (Se) against ideal Coulomb friction ``Fc*sign(f)`` (R)."""
    return model(
        [
            el("F", "Se", effort=force),
            el("v", "1"),
            el("mass", "I", inertance=1.0, initial=initial),
            el("rub", "R", effort_law="Fc*sign(f)"),
        ],
        [bond("b1", "F", "v"), bond("b2", "v", "mass"), bond("b3", "v", "rub")],
        parameters={"Fc": 1.0, **parameters},
        simulation={"t_end": t_end, "points": points},
    )


def test_friction_that_chatters_holds_the_mass_stuck_and_says_so():
    """A coasting mass under a force below the friction stops at 1 / 0.8 = 1.25 s; from there
    ``sign(f)`` flips at every step. The state slides on v = 0 (Filippov: the friction takes the
    value that keeps the velocity 0) instead of grinding, and the run says so, naming the element."""
    r = bs.simulate(rubbing_mass("F0", 1.0, 3.0, 301, F0=0.2), time_budget=20)
    (note,) = [w for w in r.stats["warnings"] if w["code"] == "sliding"]
    assert note["elements"] == ["rub"] and note["severity"] == "info"
    first = r.stats["events"][0]
    assert first["t"] == pytest.approx(1.25, abs=1e-9) and first["element"] == "rub"
    slides = [e for e in r.stats["events"] if e["kind"] == "slide"]
    assert len(slides) == 1 and slides[0]["t"] == pytest.approx(1.25, abs=1e-9)
    moving = r.t < 1.25
    np.testing.assert_allclose(r["mass.p"][moving], 1.0 - 0.8 * r.t[moving], atol=1e-9)
    assert np.max(np.abs(r["mass.p"][r.t > 1.25])) < 1e-12  # held, not dithering
    assert r.stats["nfev"] < 5000


def stick_slip_closed_form(f0: float, w: float, fc: float, t_end: float) -> list[tuple[float, float]]:
    """The stuck intervals of a unit mass at rest under ``f0 sin(w t)`` against Coulomb friction
    ``fc``: stuck while |F| <= fc; slipping in direction s, p(t) = (f0/w)(cos w ta - cos w t) -
    s fc (t - ta) until p returns to 0 (roots bracketed on a fine grid, then Brent's method)."""

    def force(t):
        return f0 * math.sin(w * t)

    def first_root(g, start):
        grid = np.linspace(start, t_end, 200_001)
        values = np.array([g(x) for x in grid[1:]])
        ahead = np.nonzero(np.sign(values) != np.sign(values[0]))[0]
        if not len(ahead):
            return None
        i = ahead[0] + 1
        return brentq(g, grid[i - 1], grid[i], xtol=1e-15)

    intervals, t = [], 0.0
    while t < t_end:
        release = first_root(lambda x: abs(force(x)) - fc, t + 1e-9)
        intervals.append((t, min(release or t_end, t_end)))
        if release is None:
            break
        s = 1.0 if force(release) > 0 else -1.0
        ta = release
        while True:  # slipping; where p returns to 0 under a force beyond fc it slips back

            def p(x, ta=ta, s=s):
                return (f0 / w) * (math.cos(w * ta) - math.cos(w * x)) - s * fc * (x - ta)

            stop = first_root(lambda x, p=p, ta=ta, s=s: s * p(x) if x > ta + 1e-6 else 1.0, ta + 1e-6)
            if stop is None or abs(force(stop)) < fc:
                break
            ta, s = stop, -s
        if stop is None:
            break
        t = stop
    return intervals


def test_stick_slip_under_a_slow_sine_sticks_where_the_force_is_below_the_friction():
    f0, w, t_end = 1.5, math.pi, 4.0
    r = bs.simulate(rubbing_mass("F0*sin(w*t)", 0.0, t_end, 4001, F0=f0, w=w), time_budget=30, **TIGHT)
    expected = stick_slip_closed_form(f0, w, 1.0, t_end)
    assert len(expected) >= 3
    starts = [e["t"] for e in r.stats["events"] if e["kind"] == "slide"]
    ends = [e["t"] for e in r.stats["events"] if e["kind"] == "leave"]
    got = list(zip(starts, [*ends, t_end][: len(starts)]))
    assert len(got) == len(expected)
    np.testing.assert_allclose(np.array(got)[1:], np.array(expected)[1:], atol=1e-6)
    assert got[0][0] < 1e-9 and got[0][1] == pytest.approx(expected[0][1], abs=1e-6)
    for a, b in got:  # stuck: the momentum is held at its value at the start of the interval
        inside = (r.t > a + 1e-6) & (r.t < b - 1e-6)
        assert np.max(np.abs(r["mass.p"][inside])) < 1e-8


def test_a_branch_undefined_past_its_switch_is_integrated_as_written_and_said():
    """``where(q > 0, sqrt(q), 0)`` held past q = 0 takes a square root of a negative number."""
    doc = model(
        [
            el("z", "0"),
            el("tank", "C", compliance=1.0, initial=1.0),
            el("out", "R", flow_law="where(e > 0, sqrt(e), 0)"),
        ],
        [bond("b1", "z", "tank"), bond("b2", "z", "out")],
        simulation={"t_end": 3.0, "points": 301},
    )
    r = bs.simulate(doc, **TIGHT)
    # dq/dt = -sqrt(q): q = (1 - t/2)^2 until it empties at t = 2
    t = r.t
    np.testing.assert_allclose(r["tank.q"][t < 1.9], (1 - t[t < 1.9] / 2) ** 2, atol=1e-6)
    codes = [w["code"] for w in r.stats["warnings"]]
    assert codes in ([], ["switching-not-held"])  # held if the step never crosses q = 0 with the square root
    assert np.all(r["tank.q"] >= -1e-9)


def test_a_switch_that_flips_too_fast_and_holds_nothing_is_given_up_naming_the_element(monkeypatch):
    """A square-wave drive flipping every half millisecond, with the chattering window widened
    to a fifth of the run (so the test is short): twelve flips within it are chattering; the drive's
    own rate does not depend on its branch, so there is no slide, and the relation is evaluated
    as written from there, with a warning naming the source."""
    import bondstudio.solving.events as events

    monkeypatch.setattr(events, "CHATTER_WINDOW", 0.2)
    r = bs.simulate(rc_step("V*(sin(w*t) > 0)", t_end=0.05, points=51, w=2 * math.pi * 1000), max_step=1e-4)
    (warning,) = [w for w in r.stats["warnings"] if w["code"] == "chattering"]
    assert warning["elements"] == ["E"] and warning["severity"] == "warning"
    assert r.stats["event_count"] == events.CHATTER_EVENTS  # none after it was given up
    assert np.all(np.isfinite(r["C.q"])) and r["C.q"][-1] > 0
