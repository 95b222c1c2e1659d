"""Fitting parameters to measured data (issue #16): known parameters recovered from synthetic noisy
data within their standard errors, the standard errors against an independent reference (the
mass-spring-damper's sensitivity equations integrated by scipy alone), unidentifiable
parameters named in words, log scale, the window, the output grid, the checks and cancelling."""

from __future__ import annotations

import copy
import threading
import time

import numpy as np
import pytest
from engine_helpers import MODELS
from scipy.integrate import solve_ivp

from bondstudio.analyses.fitting import (
    Data,
    Fit,
    FitParameter,
    FitStopped,
    Match,
    data_of_dataset,
    fit,
    plan,
    validate,
)
from bondstudio.api.schemas import EXAMPLE_MODEL
from bondstudio.core.diagnostics import ModelError
from bondstudio.model import load_document, parse_document
from bondstudio.solving.simulate import simulate

M, K, B = 1.0, 100.0, 2.0
SIGMA = 1e-4  # m of noise on a displacement of about 0.01 m (the drive is off resonance)
T = np.linspace(0.01, 4.0, 400)


def msd(extra: dict | None = None):
    """The driven mass-spring-damper (m x'' + b x' + k x = sin(10 t), at rest at t = 0)."""
    d = copy.deepcopy(EXAMPLE_MODEL)
    d["parameters"].update(extra or {})
    return parse_document(d)


def reference(t: np.ndarray, k: float = K, b: float = B) -> tuple[np.ndarray, np.ndarray]:
    """x(t) and its sensitivities dx/dk, dx/db from the ODE and its sensitivity equations, by
    scipy alone (no BondStudio): s_k'' = (-k s_k - b s_k' - x) / m, s_b'' = (-k s_b - b s_b' - v) / m."""

    def rhs(t, y):
        x, v, sk, vk, sb, vb = y
        a = (np.sin(10 * t) - k * x - b * v) / M
        return [v, a, vk, (-k * sk - b * vk - x) / M, vb, (-k * sb - b * vb - v) / M]

    sol = solve_ivp(rhs, (0, t[-1]), np.zeros(6), t_eval=t, rtol=1e-11, atol=1e-14, method="DOP853")
    return sol.y[0], np.column_stack([sol.y[2], sol.y[4]])


def noisy(x: np.ndarray, sigma: float, seed: int) -> np.ndarray:
    return x + sigma * np.random.default_rng(seed).standard_normal(x.size)


def msd_fit(seed: int = 1, **kwargs) -> Fit:
    x, _ = reference(T)
    parameters = kwargs.pop("parameters", [FitParameter("k", 10, 1000, 50), FitParameter("b", 0.1, 10, 1.0)])
    return Fit(
        kwargs.pop("document", msd()),
        parameters,
        [Match("K.q", "x")],
        Data(tuple(T), {"x": tuple(noisy(x, SIGMA, seed))}),
        **kwargs,
    )


def test_mass_spring_damper_k_and_b_within_their_standard_errors_which_match_the_reference():
    res = fit(msd_fit())
    assert res.success
    for name, truth in (("k", K), ("b", B)):
        std = res.std[name]
        assert std is not None and std > 0
        assert abs(res.parameters[name] - truth) < 3 * std, (name, res.parameters[name], std)
    # the reference: cov = sigma^2 (S^T S)^-1 with the exact sensitivities at the true values
    _, s = reference(T)
    cov = SIGMA**2 * np.linalg.inv(s.T @ s)
    std_ref = np.sqrt(np.diag(cov))
    # (the fit estimates sigma from 400 residuals: about 3.5 % of sampling error)
    assert res.std["k"] == pytest.approx(std_ref[0], rel=0.12)
    assert res.std["b"] == pytest.approx(std_ref[1], rel=0.12)
    corr_ref = cov[0, 1] / (std_ref[0] * std_ref[1])
    assert res.correlation[0][1] == pytest.approx(corr_ref, abs=0.05)
    assert res.correlation[0][0] == pytest.approx(1.0)
    # the residual RMS is the noise, the cost half the sum of squares
    assert res.rms["K.q=x"] == pytest.approx(SIGMA, rel=0.15)
    assert res.cost == pytest.approx(0.5 * 400 * res.rms["K.q=x"] ** 2, rel=1e-9)
    assert res.identifiability == []
    # the fitted curve is the model at the fitted values, at the measured times
    x_fit, _ = reference(T, res.parameters["k"], res.parameters["b"])
    assert np.max(np.abs(np.array(res.curves["series"]["K.q"]) - x_fit)) < 1e-7
    assert res.curves["t"] == pytest.approx(T.tolist())


def test_the_standard_errors_match_the_spread_of_fits_to_fresh_noise():
    """Monte Carlo: the standard deviation of k over 24 fits to independent noise is the reported
    standard error (24 samples estimate a spread to about 15 %)."""
    ks = [fit(msd_fit(seed)).parameters["k"] for seed in range(100, 124)]
    reported = fit(msd_fit(7)).std["k"]
    assert np.std(ks, ddof=1) == pytest.approx(reported, rel=0.4)
    assert abs(np.mean(ks) - K) < 3 * reported / np.sqrt(len(ks))


def test_string_tube_ks1_and_rjointa_from_a_noisy_thetap_within_their_standard_errors():
    doc = load_document(MODELS / "string_tube_like.json")
    truth = simulate(doc)
    t, theta = truth.t[1:], truth["thetaP"][1:]  # 400 points
    spec = Fit(
        doc,
        [FitParameter("Ks1", 1e3, 1e6, 3e4), FitParameter("RjointA", 1e-5, 1e-3, 3e-4)],
        [Match("thetaP", "thetaP measured")],
        Data(tuple(t), {"thetaP measured": tuple(noisy(theta, 1e-5, 3))}),
    )
    res = fit(spec)
    assert res.scales == {"Ks1": "log", "RjointA": "log"}  # both bounds span 1000x
    for name, value in (("Ks1", 1e5), ("RjointA", 1e-4)):
        std = res.std[name]
        assert std is not None and 0 < std < 0.5 * value
        assert abs(res.parameters[name] - value) < 3 * std, (name, res.parameters[name], std)
    assert res.rms["thetaP=thetaP measured"] == pytest.approx(1e-5, rel=0.15)


def test_a_parameter_that_does_not_change_the_matched_series_is_named_unidentifiable():
    spec = msd_fit(
        document=msd({"c": {"value": 1.0, "unit": "N"}}),
        parameters=[FitParameter("k", 10, 1000, 50), FitParameter("b", 0.1, 10, 1.0), FitParameter("c", 0.5, 2.0)],
    )
    res = fit(spec)
    assert res.std["c"] is None
    assert res.correlation[2] == [None, None, None]
    assert [n["parameters"] for n in res.identifiability] == [["c"]]
    assert res.identifiability[0]["message"] == "c does not change K.q: it cannot be fitted from these data"
    # the others are still fitted, with the same standard errors as without c
    alone = fit(msd_fit())
    assert res.parameters["k"] == pytest.approx(alone.parameters["k"], rel=1e-5)
    assert res.std["k"] == pytest.approx(alone.std["k"], rel=1e-2)


def test_two_parameters_that_act_only_together_are_named_correlated():
    """The mass m = m1 + m2 in two parts: the data fix their sum only."""
    d = copy.deepcopy(EXAMPLE_MODEL)
    d["parameters"].update({"m1": {"value": 0.5}, "m2": {"value": 0.5}})
    d["parameters"]["m"] = {"value": "m1 + m2"}
    spec = msd_fit(
        document=parse_document(d),
        parameters=[FitParameter("m1", 0.1, 0.9, 0.3), FitParameter("m2", 0.1, 0.9, 0.6), FitParameter("k", 10, 1000)],
    )
    res = fit(spec)
    assert res.parameters["m1"] + res.parameters["m2"] == pytest.approx(M, rel=1e-3)
    kinds = {n["kind"]: n for n in res.identifiability}
    assert kinds["correlated"]["parameters"] == ["m1", "m2"]
    assert "fix only a combination" in kinds["correlated"]["message"]


def test_log_scale_by_default_where_the_bounds_span_decades():
    spec = msd_fit(parameters=[FitParameter("k", 1, 1e4, 10), FitParameter("b", 1.0, 5.0, 3.0)])
    assert [p.in_log() for p in spec.parameters] == [True, False]
    assert not FitParameter("k", 1, 99).in_log() and FitParameter("k", 1, 100).in_log()
    assert not FitParameter("k", -1, 1000).in_log() and FitParameter("k", 1, 2, log=True).in_log()
    res = fit(spec)  # k from a start a decade below, in log scale
    assert res.scales == {"k": "log", "b": "linear"}
    assert abs(res.parameters["k"] - K) < 3 * (res.std["k"] or 0)
    assert abs(res.parameters["b"] - B) < 3 * (res.std["b"] or 0)


def test_only_the_window_counts():
    x, _ = reference(T)
    y = noisy(x, SIGMA, 5)
    y[T > 3.0] += 1.0  # a sensor gone bad after 3 s
    spec = Fit(
        msd(),
        [FitParameter("k", 10, 1000, 50), FitParameter("b", 0.1, 10, 1.0)],
        [Match("K.q", "x")],
        Data(tuple(T), {"x": tuple(y)}),
        window=(0.5, 3.0),
    )
    res = fit(spec)
    assert min(res.curves["t"]) >= 0.5 and max(res.curves["t"]) <= 3.0
    assert abs(res.parameters["k"] - K) < 3 * (res.std["k"] or 0)
    assert res.rms["K.q=x"] == pytest.approx(SIGMA, rel=0.2)


def test_the_output_grid_holds_evenly_spaced_times_and_reads_others_by_spline():
    grid = plan(T)
    assert (grid.t_end, grid.points) == (4.0, 401)
    assert grid.index is not None and np.allclose(np.linspace(0, 4, 401)[grid.index], T, rtol=0, atol=1e-12)
    grid = plan(np.array([0.0, 0.25, 0.5, 1.0]))
    assert grid.points == 5 and grid.index is not None and grid.index.tolist() == [0, 1, 2, 4]
    uneven = np.sort(np.random.default_rng(2).uniform(0.01, 4.0, 300))
    assert plan(uneven).index is None
    x, _ = reference(uneven)
    spec = Fit(
        msd(),
        [FitParameter("k", 10, 1000, 50), FitParameter("b", 0.1, 10, 1.0)],
        [Match("K.q", "x")],
        Data(tuple(uneven), {"x": tuple(noisy(x, SIGMA, 9))}),
    )
    res = fit(spec)
    assert abs(res.parameters["k"] - K) < 3 * (res.std["k"] or 0)
    x_fit, _ = reference(uneven, res.parameters["k"], res.parameters["b"])
    assert np.max(np.abs(np.array(res.curves["series"]["K.q"]) - x_fit)) < 1e-7


def test_progress_reports_a_falling_cost_and_the_evaluations():
    seen: list[tuple[int, float, int]] = []
    res = fit(msd_fit(), progress=lambda i, c, n: seen.append((i, c, n)))
    assert [s[0] for s in seen] == list(range(1, len(seen) + 1))
    assert seen[-1][1] <= seen[0][1] / 100  # from a start far off
    assert all(a[1] >= b[1] for a, b in zip(seen, seen[1:]))  # trf accepts only falling costs
    assert seen[-1][2] <= res.evaluations


def test_a_cancelled_fit_stops_within_one_run_with_its_best_values():
    cancel = threading.Event()
    stopped_at: list[float] = []

    def progress(i: int, cost: float, n: int) -> None:
        if i == 3:
            cancel.set()
            stopped_at.append(time.perf_counter())

    with pytest.raises(FitStopped) as info:
        fit(msd_fit(), progress=progress, cancel=cancel)
    assert info.value.code == "cancelled"
    assert info.value.best is not None and set(info.value.best) == {"k", "b"}
    assert time.perf_counter() - stopped_at[0] < 1.0


def test_the_evaluation_budget_ends_a_fit_unconverged_and_says_so():
    res = fit(msd_fit(max_evaluations=6))
    assert not res.success and "maximum number of function evaluations" in res.message
    assert res.evaluations <= 6 + 2 * 2 + 2  # (and the Jacobian and curves at the end)


def _fields(spec: Fit) -> list[str | None]:
    with pytest.raises(ModelError) as info:
        validate(spec, ["K.q", "M.p"])
    return [d.field for d in info.value.diagnostics]


def test_bad_fits_are_refused_naming_each_field():
    doc = msd()
    data = Data((0.1, 0.2, 0.3), {"x": (1.0, 2.0, 3.0)})
    ok = [FitParameter("k", 10, 1000)]
    match = [Match("K.q", "x")]
    assert _fields(Fit(doc, [], match, data)) == ["fit"]
    assert _fields(Fit(doc, [*ok, FitParameter("nope", 1, 2)], match, data)) == ["fit[1].parameter"]
    assert _fields(Fit(doc, [FitParameter("k", 5, 5)], match, data)) == ["fit[0].min"]
    assert _fields(Fit(doc, [FitParameter("k", 1, 5, 7)], match, data)) == ["fit[0].start"]
    assert _fields(Fit(doc, [FitParameter("k", -1, 5, log=True)], match, data)) == ["fit[0].log"]
    assert _fields(Fit(doc, [FitParameter("k", float("nan"), 5)], match, data)) == ["fit[0].min"]
    assert _fields(Fit(doc, ok, [Match("nope", "x")], data)) == ["match[0].series"]
    assert _fields(Fit(doc, ok, [Match("K.q", "y")], data)) == ["match[0].column"]
    assert _fields(Fit(doc, ok, [Match("K.q", "x", 0.0)], data)) == ["match[0].weight"]
    assert _fields(Fit(doc, ok, [], data)) == ["match"]
    assert _fields(Fit(doc, ok, match, Data((0.1, 0.2), {"x": (1.0, 2.0, 3.0)}))) == ["data.series.x"]
    assert _fields(Fit(doc, ok, match, Data((0.1, 0.2, 0.3), {"x": (1.0, float("inf"), 3.0)}))) == ["data.series.x"]
    assert _fields(Fit(doc, ok, match, Data((0.1, 0.3, 0.2), {"x": (1.0, 2.0, 3.0)}))) == ["data.t"]
    assert _fields(Fit(doc, ok, match, Data((float("nan"), 0.2, 0.3), {"x": (1.0, 2.0, 3.0)}))) == ["data.t"]
    many = tuple(np.linspace(0.001, 1, 20_001))
    assert _fields(Fit(doc, ok, match, Data(many, {"x": many}))) == ["data.t"]
    assert _fields(Fit(doc, ok, match, data, window=(0.3, 0.1))) == ["window.t0"]
    assert _fields(Fit(doc, ok, match, data, window=(5.0, 6.0))) == ["window"]
    three = [FitParameter("k", 10, 1000), FitParameter("b", 0.1, 10), FitParameter("m", 0.1, 10)]
    two_points = Data((0.1, 0.2), {"x": (1.0, 2.0)})
    assert _fields(Fit(doc, three, match, two_points)) == ["fit"]  # more parameters than data points


def test_an_unknown_series_is_refused_by_fit_itself():
    spec = msd_fit()
    spec.matches[0] = Match("K.nope", "x")
    with pytest.raises(ModelError) as info:
        fit(spec)
    assert [d.field for d in info.value.diagnostics] == ["match[0].series"]


def test_a_missing_data_set_is_refused_naming_it():
    with pytest.raises(ModelError) as info:
        data_of_dataset(msd(), "capture")
    assert [d.field for d in info.value.diagnostics] == ["data.dataset"]


def test_a_data_set_of_the_model_is_fit_data():
    d = copy.deepcopy(EXAMPLE_MODEL)
    d["datasets"] = {"capture": {"time": [0.1, 0.2], "columns": {"x": {"unit": "m", "values": [1.0, 2.0]}}}}
    data = data_of_dataset(parse_document(d), "capture")
    assert data == Data((0.1, 0.2), {"x": (1.0, 2.0)})
