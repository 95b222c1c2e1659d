"""The teaching integrators (solving/teaching.py, issue #15) against closed forms: convergence
orders, exact landing and dense output, function counts, energy under symplectic and explicit
Euler, stability thresholds of the fixed step, the warning, and the model's A at the start."""

from __future__ import annotations

import math

import numpy as np
import pytest
from engine_helpers import dc_motor, oscillator
from scipy.integrate import solve_ivp

from bondstudio.pipeline.analysis import analyze
from bondstudio.solving.simulate import parameter_values
from bondstudio.solving.teaching import (
    ClassicalRK4,
    ExplicitEuler,
    SymplecticEuler,
    amplification,
    jacobian_at_start,
    largest_stable_step,
    stability_warning,
)

METHODS = [(ExplicitEuler, {}, 1), (SymplecticEuler, {"kinds": ["p", "q"]}, 1), (ClassicalRK4, {}, 4)]


def mass_spring(m: float = 2.0, k: float = 8.0):
    """dp/dt = -k q, dq/dt = p/m (the bond graph's I and C states) and its closed form from p=0, q=1."""
    w = math.sqrt(k / m)

    def rhs(t, y):
        return np.array([-k * y[1], y[0] / m])

    def exact(t):
        t = np.asarray(t, dtype=float)
        return np.array([-m * w * np.sin(w * t), np.cos(w * t)])

    return rhs, exact, w


def _solve(method, options, rhs, y0, t_end, h, t_eval=None):
    return solve_ivp(rhs, (0.0, t_end), y0, method=method, max_step=h, t_eval=t_eval, **options)


# -- convergence -----------------------------------------------------------------------------


@pytest.mark.parametrize(("method", "options", "order"), METHODS)
def test_halving_the_step_divides_the_error_by_two_to_the_order_on_a_decay(method, options, order):
    kinds = {"kinds": ["q"]} if options else {}  # a decay has no momentum: symplectic Euler is Euler there
    errors = [
        abs(_solve(method, kinds, lambda t, y: -y, [1.0], 2.0, h).y[0, -1] - math.exp(-2.0)) for h in (0.02, 0.01)
    ]
    assert errors[0] / errors[1] == pytest.approx(2.0**order, rel=0.03)


@pytest.mark.parametrize(("method", "options", "order"), METHODS)
def test_halving_the_step_divides_the_error_by_two_to_the_order_on_a_mass_spring(method, options, order):
    rhs, exact, w = mass_spring()
    t_end = 3.0
    errors = [
        np.max(np.abs(_solve(method, options, rhs, [0.0, 1.0], t_end, h).y[:, -1] - exact(t_end)))
        for h in (0.004, 0.002)
    ]
    assert errors[0] / errors[1] == pytest.approx(2.0**order, rel=0.05)


# -- stepping, dense output, counts ------------------------------------------------------------


@pytest.mark.parametrize(("method", "options", "order"), METHODS)
def test_the_last_step_lands_on_t_bound_and_output_comes_between_steps(method, options, order):
    rhs, exact, _ = mass_spring()
    solver = method(rhs, 0.0, np.array([0.0, 1.0]), 1.0, max_step=0.3, **options)
    ends = []
    while solver.status == "running":
        solver.step()
        ends.append(solver.t)
    assert ends == pytest.approx([0.3, 0.6, 0.9, 1.0], abs=1e-15)
    assert ends[-1] == 1.0  # exactly, not 0.3 * 3 + 0.1 in rounding
    assert solver.status == "finished"
    # t_eval off the step ends comes from the dense output: it converges at the method's order and
    # is as accurate as the steps themselves (its interpolation error is of higher order)
    t_eval = np.array([0.0537, 0.3712, 0.8123, 1.0])
    errors = []
    for h in (0.01, 0.005):
        sol = _solve(method, options, rhs, [0.0, 1.0], 1.0, h, t_eval=t_eval)
        assert sol.success and np.array_equal(sol.t, t_eval)
        errors.append(np.abs(sol.y[:, :-1] - exact(t_eval[:-1])).max(axis=0))
        ends = h * np.arange(round(1 / h) + 1)
        on_steps = _solve(method, options, rhs, [0.0, 1.0], 1.0, h, t_eval=ends)
        assert errors[-1].max() <= 1.5 * np.abs(on_steps.y - exact(ends)).max()
    assert errors[0] / errors[1] == pytest.approx(np.full(3, 2.0**order), rel=0.2)


def test_a_span_of_whole_steps_takes_no_extra_sliver_of_a_step():
    sol = _solve(ExplicitEuler, {}, lambda t, y: -y, [1.0], 1.0, 0.1)  # 0.1 * 10 is 1 only to rounding
    assert sol.nfev == 10
    assert sol.y[0, -1] == pytest.approx(0.9**10, rel=1e-13)


def test_rk4_dense_output_is_the_cubic_hermite_of_the_step():
    rhs = lambda t, y: np.array([3 * t**2])  # noqa: E731  y = t^3: a cubic, so the interpolant is exact
    solver = ClassicalRK4(rhs, 0.0, np.array([0.0]), 1.0, max_step=0.5)
    solver.step()
    dense = solver.dense_output()
    t = np.array([0.1, 0.25, 0.4])
    assert dense(t)[0] == pytest.approx(t**3, abs=1e-15)
    assert dense(0.25) == pytest.approx([0.25**3], abs=1e-15)


@pytest.mark.parametrize(
    ("method", "options", "calls"), [(ExplicitEuler, {}, 1), (SymplecticEuler, {"kinds": ["p", "q"]}, 2)]
)
def test_function_counts_of_the_euler_methods(method, options, calls):
    rhs, _, _ = mass_spring()
    counted = [0]

    def fun(t, y):
        counted[0] += 1
        return rhs(t, y)

    sol = _solve(method, options, fun, [0.0, 1.0], 1.0, 0.01, t_eval=np.linspace(0, 1, 7))
    assert sol.nfev == counted[0] == calls * 100
    assert sol.njev == sol.nlu == 0


def test_rk4_takes_four_rates_a_step_and_one_at_the_start():
    rhs, _, _ = mass_spring()
    counted = [0]

    def fun(t, y):
        counted[0] += 1
        return rhs(t, y)

    sol = _solve(ClassicalRK4, {}, fun, [0.0, 1.0], 1.0, 0.01, t_eval=np.linspace(0, 1, 7))
    assert sol.nfev == counted[0] == 4 * 100 + 1
    assert sol.njev == sol.nlu == 0


@pytest.mark.parametrize("max_step", [np.inf, 0.0, -0.1, float("nan"), "0.1", None])
def test_a_step_that_is_not_a_finite_positive_number_is_refused_naming_max_step(max_step):
    with pytest.raises(ValueError, match="max_step"):
        ExplicitEuler(lambda t, y: -y, 0.0, np.array([1.0]), 1.0, max_step=max_step)
    with pytest.raises(ValueError, match="max_step"):
        solve_ivp(
            lambda t, y: -y,
            (0, 1),
            [1.0],
            method=ClassicalRK4,
            **({} if max_step is np.inf else {"max_step": max_step}),
        )


def test_backwards_or_endless_spans_are_refused():
    for t_bound in (-1.0, math.inf):
        with pytest.raises(ValueError, match="forward to a finite end"):
            ClassicalRK4(lambda t, y: -y, 0.0, np.array([1.0]), t_bound, max_step=0.1)


def test_symplectic_euler_needs_one_kind_a_state():
    with pytest.raises(ValueError, match="kinds"):
        SymplecticEuler(lambda t, y: -y, 0.0, np.array([1.0, 2.0]), 1.0, max_step=0.1)
    with pytest.raises(ValueError, match="kinds: 1 kinds for 2 states"):
        SymplecticEuler(lambda t, y: -y, 0.0, np.array([1.0, 2.0]), 1.0, max_step=0.1, kinds=["p"])


def test_symplectic_euler_moves_the_momentum_first_then_the_rest_with_it():
    rhs, _, _ = mass_spring(m=2.0, k=8.0)
    h = 0.1
    solver = SymplecticEuler(rhs, 0.0, np.array([0.5, 1.0]), 1.0, max_step=h, kinds=["p", "q"])
    solver.step()
    p1 = 0.5 + h * (-8.0 * 1.0)
    q1 = 1.0 + h * p1 / 2.0
    assert solver.y == pytest.approx([p1, q1], rel=1e-15)
    # the order of the states does not matter, the kinds do
    swapped = SymplecticEuler(
        lambda t, y: rhs(t, y[::-1])[::-1], 0.0, np.array([1.0, 0.5]), 1.0, max_step=h, kinds=["q", "p"]
    )
    swapped.step()
    assert swapped.y == pytest.approx([q1, p1], rel=1e-15)


# -- energy ------------------------------------------------------------------------------------


def test_symplectic_euler_keeps_the_energy_bounded_where_explicit_euler_grows_it():
    m, k = 2.0, 8.0
    rhs, _, w = mass_spring(m, k)
    h, n = 0.01, 10_000

    def energy(y):
        return y[0] ** 2 / (2 * m) + k * y[1] ** 2 / 2

    t_eval = h * np.arange(n + 1)
    symplectic = _solve(SymplecticEuler, {"kinds": ["p", "q"]}, rhs, [0.0, 1.0], n * h, h, t_eval=t_eval)
    e = energy(symplectic.y)
    # its modified energy H - (h k / 2m) p q is kept exactly, so H stays within (1 -+ h w / 2)
    modified = e - h * k / (2 * m) * symplectic.y[0] * symplectic.y[1]
    assert np.max(np.abs(modified / modified[0] - 1)) < 1e-10
    assert np.all(e <= modified[0] / (1 - h * w / 2)) and np.all(e >= modified[0] / (1 + h * w / 2))
    assert np.max(np.abs(e / e[0] - 1)) > 0.1 * h * w  # (it does move: the bound is not vacuous)

    euler = _solve(ExplicitEuler, {}, rhs, [0.0, 1.0], n * h, h, t_eval=t_eval)
    growth = energy(euler.y[:, -1]) / energy(euler.y[:, 0])
    assert growth == pytest.approx((1 + h**2 * w**2) ** n, rel=1e-9)  # |1 + i h w|^2 a step
    assert growth > 50


# -- stability of the step ---------------------------------------------------------------------


@pytest.mark.parametrize("a", [0.3, 1.0, 250.0])
def test_explicit_euler_on_a_decay_is_stable_up_to_two_over_the_rate(a):
    assert largest_stable_step("Euler", [[-a]], ["q"]) == pytest.approx(2 / a, rel=1e-12)
    spectral = [max(abs(np.linalg.eigvals(amplification("Euler", [[-a]], ["q"], h)))) for h in (1.99 / a, 2.01 / a)]
    assert spectral[0] <= 1 < spectral[1]


@pytest.mark.parametrize("a", [0.5, 40.0])
def test_rk4_on_a_decay_is_stable_up_to_2_7853_over_the_rate(a):
    # R(-x) = 1 - x + x^2/2 - x^3/6 + x^4/24 comes back up to 1 at the real root of x^3 - 4x^2 + 12x - 24
    x = next(r.real for r in np.roots([1, -4, 12, -24]) if abs(r.imag) < 1e-12)
    assert x == pytest.approx(2.7853, abs=1e-4)
    assert largest_stable_step("RK4", [[-a]], ["q"]) == pytest.approx(x / a, rel=1e-8)


@pytest.mark.parametrize("w", [1.0, 30.0])
def test_rk4_on_an_undamped_oscillation_is_stable_up_to_two_root_two_over_w(w):
    a = np.array([[0.0, -w], [w, 0.0]])  # eigenvalues +-i w
    assert largest_stable_step("RK4", a, ["p", "q"]) == pytest.approx(2 * math.sqrt(2) / w, rel=1e-8)
    m = amplification("RK4", a, ["p", "q"], 2.8 / w)
    assert max(abs(np.linalg.eigvals(m))) <= 1


@pytest.mark.parametrize(("m", "k"), [(1.0, 1.0), (2.0, 8.0), (1e-3, 1e5)])
def test_symplectic_euler_on_an_oscillation_is_stable_below_two_over_w(m, k):
    w = math.sqrt(k / m)
    a = np.array([[0.0, -k], [1 / m, 0.0]])  # dp/dt = -k q, dq/dt = p/m
    limit = largest_stable_step("SymplecticEuler", a, ["p", "q"])
    assert limit == pytest.approx(2 / w, rel=1e-8)
    for h, stable in ((1.999 / w, True), (2.001 / w, False)):
        radius = max(abs(np.linalg.eigvals(amplification("SymplecticEuler", a, ["p", "q"], h))))
        assert bool(radius <= 1 + 1e-9) == stable
    # the amplification is the momentum step, then the displacement step with the new momentum
    h = 0.3 / w
    assert amplification("SymplecticEuler", a, ["p", "q"], h) == pytest.approx(
        np.array([[1.0, -h * k], [h / m, 1.0 - h * h * k / m]]), rel=1e-14
    )


@pytest.mark.parametrize(("m", "k", "b"), [(1.0, 4.0, 0.5), (2.0, 50.0, 3.0), (1e-3, 1e3, 1e-4)])
def test_symplectic_euler_on_a_damped_oscillation_against_the_jury_criterion(m, k, b):
    # M = [[1 - h b/m, -h k], [h/m (1 - h b/m), 1 - h^2 k/m]]: det 1 - h b/m, trace 2 - h b/m - h^2 k/m;
    # both eigenvalues in the unit circle while trace >= -(1 + det), up to h = (sqrt(c^2 + 4w^2) - c) / w^2
    c, w2 = b / m, k / m
    a = np.array([[-c, -k], [1 / m, 0.0]])
    expected = (math.sqrt(c * c + 4 * w2) - c) / w2
    assert largest_stable_step("SymplecticEuler", a, ["p", "q"]) == pytest.approx(expected, rel=1e-7)


def test_an_observer_state_changes_no_limit_of_symplectic_euler():
    # a two-mass chain (lossless: the closed form 2 / w_max) with an observer reading a
    # displacement (its rate depends on a q, so the scan and bisection decide)
    k, m = 10.0, 1.0
    a = np.zeros((5, 5))  # p1, p2, q1 (spring 1 to ground), q2 (between the masses), observer
    a[0, 2], a[0, 3], a[1, 3] = -k, k, -k
    a[2, 0], a[3, 0], a[3, 1] = 1 / m, -1 / m, 1 / m
    w_max = max(abs(np.linalg.eigvals(a[:4, :4])))
    kinds = ["p", "p", "q", "q", "observer"]
    assert largest_stable_step("SymplecticEuler", a, kinds) == pytest.approx(2 / w_max, rel=1e-12)
    a[4, 2] = 3.0
    assert largest_stable_step("SymplecticEuler", a, kinds) == pytest.approx(2 / w_max, rel=1e-7)


def test_explicit_euler_on_an_undamped_oscillation_has_no_stable_step():
    for w in (1.0, 1e3):
        a = np.array([[0.0, -w], [w, 0.0]])
        assert largest_stable_step("Euler", a, ["p", "q"]) is None
    # and without a momentum symplectic Euler is explicit Euler
    assert largest_stable_step("SymplecticEuler", np.array([[0.0, -1.0], [1.0, 0.0]]), ["q", "q"]) is None


def test_a_damped_oscillation_under_euler_against_its_closed_form():
    # lambda = -z w +- i w sqrt(1 - z^2): |1 + h lambda| <= 1 for h <= 2 z / w
    w, z = 10.0, 0.1
    a = np.array([[0.0, 1.0], [-(w**2), -2 * z * w]])
    assert largest_stable_step("Euler", a, ["q", "p"]) == pytest.approx(2 * z / w, rel=1e-9)


def test_every_step_is_stable_without_dynamics_and_a_growing_mode_sets_no_limit():
    assert largest_stable_step("Euler", np.zeros((2, 2)), ["p", "q"]) == math.inf
    assert largest_stable_step("RK4", np.zeros((0, 0)), []) == math.inf
    assert largest_stable_step("SymplecticEuler", np.zeros((2, 2)), ["p", "q"]) == math.inf
    # an inverted pendulum's +-3 beside a decay of rate 100: the decay alone sets the limit
    a = np.diag([3.0, -3.0, -100.0])
    assert largest_stable_step("Euler", a, ["p", "q", "q"]) == pytest.approx(0.02, rel=1e-12)
    assert largest_stable_step("SymplecticEuler", a, ["p", "q", "q"]) == pytest.approx(0.02, rel=1e-6)


def test_bad_method_kinds_or_matrix_are_value_errors():
    with pytest.raises(ValueError, match="not a teaching method"):
        largest_stable_step("RK45", [[-1.0]], ["q"])
    with pytest.raises(ValueError, match="kinds"):
        amplification("SymplecticEuler", np.eye(2), ["p"], 0.1)
    with pytest.raises(ValueError, match="square"):
        largest_stable_step("Euler", [[1.0, 2.0]], ["q"])
    with pytest.raises(ValueError, match="not finite"):
        largest_stable_step("Euler", [[float("nan")]], ["q"])


# -- the warning -------------------------------------------------------------------------------


def test_the_warning_names_the_fastest_eigenvalue_the_step_and_the_stable_step():
    m, k = 1e-3, 1e3  # w = 1000 rad/s, a period of 6.28 ms
    a = np.array([[-1e-3 * 1.0 / m, -k], [1 / m, 0.0]])  # a little damping: dp/dt = -k q - (b/m) p
    limit = largest_stable_step("SymplecticEuler", a, ["p", "q"])
    assert limit is not None and limit == pytest.approx(2 / 1000, rel=2e-3)
    d = stability_warning("SymplecticEuler", a, ["p", "q"], 0.005, ["M.p", "K.q"])
    assert d is not None
    assert (d.code, d.severity, d.field) == ("unstable-step", "warning", "max_step")
    assert "|lambda| = 1000 rad/s" in d.message and "period of 0.00628 s" in d.message
    assert "max_step = 0.005 s" in d.message
    shown = float(d.message.split("needs a step below ")[1].split(" s")[0])
    assert shown <= limit and shown == pytest.approx(limit, rel=1e-2)
    assert d.hint is not None and f"below {shown:.3g} s" in d.hint and "LSODA or Radau" in d.hint
    assert "M.p" in d.message and "K.q" in d.message
    assert stability_warning("SymplecticEuler", a, ["p", "q"], 0.0019, ["M.p", "K.q"]) is None


def test_euler_on_an_undamped_oscillation_is_pointed_to_rk4_or_symplectic_euler():
    a = np.array([[0.0, -4.0], [1.0, 0.0]])  # w = 2
    d = stability_warning("Euler", a, ["p", "q"], 1e-4, ["M.p", "K.q"])
    assert d is not None
    assert "lambda = ±2i" in d.message and "no step of explicit Euler is stable" in d.message
    assert d.hint is not None and "RK4 or symplectic Euler" in d.hint
    # RK4 is stable there below 2 sqrt(2) / w
    assert stability_warning("RK4", a, ["p", "q"], 1.4, ["M.p", "K.q"]) is None
    assert stability_warning("RK4", a, ["p", "q"], 1.42, ["M.p", "K.q"]) is not None


def test_the_warning_says_when_a_slower_mode_sets_the_limit():
    # a fast decay (rate 100, limit 0.02 s) and a slow, lightly damped oscillation (limit 2 z / w = 0.002 s)
    w, z = 10.0, 0.01
    a = np.zeros((3, 3))
    a[:2, :2] = [[0.0, 1.0], [-(w**2), -2 * z * w]]
    a[2, 2] = -100.0
    d = stability_warning("Euler", a, ["q", "p", "q"], 0.01, ["K.q", "M.p", "C.q"])
    assert d is not None
    assert "lambda = -100 " in d.message and "in C.q" in d.message
    assert f"the limit is set by the slower lambda = -0.1 ± {w * math.sqrt(1 - z * z):.4g}i" in d.message
    assert "below 0.002 s" in d.message
    # undamped, the slow oscillation leaves explicit Euler no stable step at all, and is named
    a[1, 1] = 0.0
    d = stability_warning("Euler", a, ["q", "p", "q"], 1e-5, ["K.q", "M.p", "C.q"])
    assert d is not None and "needs a step" not in d.message
    assert "no step of explicit Euler is stable for lambda = ±10i" in d.message


def test_hostile_state_names_are_only_quoted_as_text():
    name = "<script>alert(1)</script>\u202e"
    d = stability_warning("Euler", [[-10.0]], ["q"], 1.0, [name])
    assert d is not None and name in d.message  # as given, for the editor to render as text


# -- A of a model at its start -------------------------------------------------------------------


def test_jacobian_at_start_of_a_mass_spring_damper_is_its_closed_form():  # (central differences)
    m, k, b = 2.0, 50.0, 3.0
    doc = oscillator(m=m, k=k, b=b, x0=0.1)
    analysis = analyze(doc)
    _, system, _ = analysis.simulable()
    values = parameter_values(doc, system.parameters)
    names = [st.name for st in system.states]
    rhs, _ = analysis.compiled.make(tuple(values[n] for n in system.parameters))
    a = jacobian_at_start(rhs, np.array([0.0, 0.1]))
    expected = {("M.p", "M.p"): -b / m, ("M.p", "K.q"): -k, ("K.q", "M.p"): 1 / m, ("K.q", "K.q"): 0.0}
    for (row, col), value in expected.items():
        assert a[names.index(row), names.index(col)] == pytest.approx(value, rel=1e-8, abs=1e-9)
    kinds = [st.kind for st in system.states]
    assert sorted(kinds) == ["p", "q"]
    # symplectic Euler on it: the closed form of a damped mass-spring (below)
    limit = largest_stable_step("SymplecticEuler", a, kinds)
    assert limit == pytest.approx((math.sqrt((b / m) ** 2 + 4 * k / m) - b / m) / (k / m), rel=1e-7)
    assert stability_warning("SymplecticEuler", a, kinds, 0.5, names) is not None


def test_jacobian_at_start_of_a_dc_motor_is_its_closed_form():
    Ra, La, K, J, B = 1.0, 0.5, 0.1, 0.01, 0.001
    doc = dc_motor(Ra=Ra, La=La, K=K, J=J, B=B)
    analysis = analyze(doc)
    _, system, _ = analysis.simulable()
    names = [st.name for st in system.states]
    values = parameter_values(doc, system.parameters)
    rhs, _ = analysis.compiled.make(tuple(values[n] for n in system.parameters))
    a = jacobian_at_start(rhs, np.zeros(2))
    i, j = names.index("La.p"), names.index("J.p")
    # dLa.p/dt = V - Ra/La La.p - K/J J.p ; dJ.p/dt = K/La La.p - B/J J.p
    assert a[i, i] == pytest.approx(-Ra / La) and a[i, j] == pytest.approx(-K / J)
    assert a[j, i] == pytest.approx(K / La) and a[j, j] == pytest.approx(-B / J)
    # RK4's limit on it, checked on the amplification matrix itself
    limit = largest_stable_step("RK4", a, ["p", "p"])
    assert limit is not None
    for h, stable in ((limit * (1 - 1e-6), True), (limit * (1 + 1e-4), False)):
        assert bool(max(abs(np.linalg.eigvals(amplification("RK4", a, ["p", "p"], h)))) <= 1 + 1e-9) == stable
