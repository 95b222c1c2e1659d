"""Monte Carlo bands against exact answers and an independent reference.

An RC charge is linear in its source's voltage, so with V drawn uniformly every percentile of the
charge is C (1 - exp(-t/RC)) times the same percentile of the drawn voltages, exactly; a
mass-spring-damper with a normally drawn stiffness is run sample by sample by a hand-written scipy
model with the same draws, and the band must agree with it. Draws are seeded (the same request
gives the same band), truncated normals stay within their bounds, and bad requests name the field.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bondstudio.analyses.montecarlo import Distribution, MonteCarlo, draw, run_montecarlo
from bondstudio.core.diagnostics import ModelError
from tests.engine.engine_helpers import bond, el, model

R, C = 2.0, 0.5


def rc():
    return model(
        [el("E", "Se", effort="V"), el("J", "1"), el("Rr", "R", resistance="R"), el("Cc", "C", compliance="C")],
        [bond("b1", "E", "J"), bond("b2", "J", "Rr"), bond("b3", "J", "Cc")],
        parameters={"V": 3.0, "R": R, "C": C},
        simulation={"t_end": 3.0, "points": 61, "rtol": 1e-10, "atol": 1e-12},
    )


def test_a_linear_response_has_the_percentiles_of_its_input():
    mc = MonteCarlo(rc(), [Distribution("V", "uniform", min=1.0, max=5.0)], ["Cc.q"], samples=200, seed=7)
    band = run_montecarlo(mc)
    v = np.array([s["V"] for s in band.samples])
    assert v.min() >= 1.0 and v.max() <= 5.0 and band.runs == 200 and not band.failures
    shape = C * (1 - np.exp(-band.t / (R * C)))
    for name, q in (("p5", 5), ("p50", 50), ("p95", 95)):
        np.testing.assert_allclose(band.quantiles["Cc.q"][name], shape * np.percentile(v, q), atol=1e-8)
    np.testing.assert_allclose(band.mean["Cc.q"], shape * v.mean(), atol=1e-8)
    np.testing.assert_allclose(band.std["Cc.q"], shape * v.std(ddof=1), atol=1e-8)
    assert len(band.curves["Cc.q"]) == 20


M, K, B = 1.0, 100.0, 2.0


def msd():
    return model(
        [
            el("F", "Se", effort="sin(8*t)"),
            el("J", "1"),
            el("m", "I", inertance="M"),
            el("k", "C", stiffness="K"),
            el("b", "R", resistance="B"),
        ],
        [bond("b1", "F", "J"), bond("b2", "J", "m"), bond("b3", "J", "k"), bond("b4", "J", "b")],
        parameters={"M": M, "K": K, "B": B},
        simulation={"t_end": 2.0, "points": 101, "rtol": 1e-10, "atol": 1e-12},
    )


def test_a_drawn_stiffness_gives_the_band_a_hand_written_model_gives():
    mc = MonteCarlo(msd(), [Distribution("K", "normal", std=15.0, min=40.0)], ["k.q"], samples=40, seed=3)
    band = run_montecarlo(mc)
    ks = [s["K"] for s in band.samples]
    assert np.mean(ks) == pytest.approx(K, abs=3 * 15 / math.sqrt(40)) and min(ks) >= 40.0
    runs = []
    for k in ks:  # m x'' = sin 8t - b x' - k x, integrated apart from the engine
        sol = solve_ivp(
            lambda s, z, k=k: [z[1], (math.sin(8 * s) - B * z[1] - k * z[0]) / M],
            (0, 2.0),
            [0.0, 0.0],
            t_eval=band.t,
            rtol=1e-11,
            atol=1e-13,
        )
        runs.append(sol.y[0])
    ref = np.array(runs)
    scale = np.abs(ref).max()
    np.testing.assert_allclose(band.mean["k.q"], ref.mean(axis=0), atol=1e-7 * scale)
    np.testing.assert_allclose(band.quantiles["k.q"]["p95"], np.percentile(ref, 95, axis=0), atol=1e-7 * scale)
    np.testing.assert_allclose(band.quantiles["k.q"]["p5"], np.percentile(ref, 5, axis=0), atol=1e-7 * scale)


def test_draws_are_seeded_and_log_uniform_spans_its_decades():
    doc = msd()
    one = draw(MonteCarlo(doc, [Distribution("B", "loguniform", min=0.01, max=10.0)], ["k.q"], 500, seed=1))
    two = draw(MonteCarlo(doc, [Distribution("B", "loguniform", min=0.01, max=10.0)], ["k.q"], 500, seed=1))
    three = draw(MonteCarlo(doc, [Distribution("B", "loguniform", min=0.01, max=10.0)], ["k.q"], 500, seed=2))
    assert one == two and one != three
    logs = np.log10([s["B"] for s in one])
    assert logs.min() >= -2 and logs.max() <= 1
    # a third of the draws in each decade, within sampling error
    counts = np.histogram(logs, bins=[-2, -1, 0, 1])[0]
    assert np.all(np.abs(counts - 500 / 3) < 4 * math.sqrt(500 / 3))


def test_a_failing_run_is_listed_and_left_out(monkeypatch):
    """A mass drawn as zero makes f = p / m a division by zero: that run fails, is listed with its
    parameters and its diagnostic, and the band is of the other runs."""
    from bondstudio.analyses import montecarlo

    mc = MonteCarlo(msd(), [Distribution("M", "uniform", min=0.5, max=2.0)], ["k.q"], samples=5, seed=0)
    samples = draw(mc)
    samples[2]["M"] = 0.0
    monkeypatch.setattr(montecarlo, "draw", lambda _mc: samples)
    band = run_montecarlo(mc)
    assert band.runs == 4 and len(band.failures) == 1
    assert band.failures[0]["parameters"]["M"] == 0.0 and band.failures[0]["diagnostics"][0]["message"]
    assert band.samples == samples and np.all(np.isfinite(band.mean["k.q"]))


@pytest.mark.parametrize(
    ("distributions", "samples", "outputs", "field"),
    [
        ([Distribution("nope", "uniform", min=0, max=1)], 10, ["k.q"], "distributions[0].parameter"),
        ([Distribution("K", "normal")], 10, ["k.q"], "distributions[0].std"),
        ([Distribution("K", "uniform", min=2, max=1)], 10, ["k.q"], "distributions[0].max"),
        ([Distribution("K", "loguniform", min=-1, max=1)], 10, ["k.q"], "distributions[0].min"),
        ([Distribution("K", "uniform", min=0, max=math.inf)], 10, ["k.q"], "distributions[0]"),
        (
            [Distribution("K", "normal", std=1), Distribution("K", "normal", std=2)],
            10,
            ["k.q"],
            "distributions[1].parameter",
        ),
        ([Distribution("K", "normal", std=1)], 0, ["k.q"], "samples"),
        ([Distribution("K", "normal", std=1)], 10, [], "outputs"),
        ([], 10, ["k.q"], "distributions"),
    ],
)
def test_bad_requests_name_the_field(distributions, samples, outputs, field):
    with pytest.raises(ModelError) as info:
        draw(MonteCarlo(msd(), distributions, outputs, samples))
    assert field in [d.field for d in info.value.diagnostics]
