"""The power view (Fig. 11 for any model) and parameter studies on the real process pool and Dask."""

from pathlib import Path

import numpy as np
import pytest

import bondstudio as bs
from bondstudio.analyses.power import power_view
from bondstudio.analyses.study import Axis, Measure, SerialExecutor, Study, dask_executor, run_study
from bondstudio.core.diagnostics import ModelError

MODELS = Path(__file__).resolve().parent.parent / "models"
LIBRARY = sorted(p.stem for p in MODELS.glob("*.json"))


@pytest.mark.parametrize("name", LIBRARY)
def test_energy_balance_of_every_library_model_is_within_1e_6_of_the_input(name):
    doc = bs.load_document(MODELS / f"{name}.json")
    result = bs.simulate(doc, energy=True)
    view = power_view(result)
    if not any(category == "source" for category, _ in result.ports.values()):
        # nothing drives it (a free body): what it stores stays what it had
        stored = [row for row in view["table"] if row["role"] == "stored"]
        scale = sum(abs(row["energy_start"]) for row in stored)
        assert scale > 0
        assert abs(view["totals"]["stored"]) < 1e-6 * scale
        return
    assert view["totals"]["supplied"] > 0
    assert view["totals"]["relative_error"] < 1e-6
    residual = np.abs(view["series"]["residual"])
    assert residual.max() < 1e-9 * np.abs(view["series"]["input"]).max()


def test_power_view_of_the_paper_model_shows_fig_11():
    doc = bs.load_document(MODELS / "string_tube_unlike.json")
    view = power_view(bs.simulate(doc, energy=True))
    table = {row["element"]: row for row in view["table"]}
    assert set(table) >= {"tauA", "JA", "JP", "RjA", "RjP", "Ks1", "Rs1"}
    assert table["tauA"]["role"] == "input"
    assert table["tauA"]["peak_power"] == pytest.approx(1.15e-3, rel=0.05)
    assert table["RjA"]["role"] == "dissipated" and table["RjA"]["energy"] > 0
    # the bearings take almost all the input energy; the links end nearly where they started
    bearings = table["RjA"]["energy"] + table["RjP"]["energy"]
    assert bearings == pytest.approx(view["totals"]["input"], rel=0.05)


def stiffness_study(values, measure=Measure("peak", "F1")):
    doc = bs.load_document(MODELS / "string_tube_unlike.json")
    return Study(doc, [Axis("Ks1", tuple(values))], measure, {"points": 201})


def test_study_on_the_process_pool_matches_single_runs():
    study = stiffness_study([2e4, 1e5, 5e5])
    seen = []
    result = run_study(study, progress=lambda done, total: seen.append((done, total)))
    # as each worker's batch comes back (the default pool's workers claim the runs one at a time)
    assert seen[-1] == (3, 3) and [d for d, _ in seen] == sorted(d for d, _ in seen)
    doc = study.document
    for value, ks in zip(result.values, [2e4, 1e5, 5e5]):
        single = bs.simulate(doc, parameters={"Ks1": ks}, points=201)
        assert value == pytest.approx(single["F1"].max(), rel=1e-9)


def test_two_parameter_study_gives_a_grid_and_tracking_error_falls_with_KP():
    doc = bs.load_document(MODELS / "active_prosthesis.json")
    study = Study(
        doc,
        [Axis("KP", (2.0, 8.0, 32.0)), Axis("KD", (0.005, 0.02))],
        Measure("max_abs_difference", "thetaA", "thetaP"),
        {"points": 101},
    )
    result = run_study(study, SerialExecutor())
    assert result.values.shape == (3, 2)
    assert np.all(np.diff(result.values, axis=0) < 0)
    assert result.to_dict()["shape"] == [3, 2]


def test_energy_lost_measure_and_a_failed_run_is_reported_not_fatal():
    study = stiffness_study([1e5], Measure("energy_dissipated"))
    value = run_study(study, SerialExecutor()).values[0]
    view = power_view(bs.simulate(study.document, energy=True, points=201))
    assert value == pytest.approx(view["totals"]["dissipated"], rel=1e-9)
    bad = Study(study.document, [Axis("JA", (1e-5, 0.0))], Measure("peak", "F1"), {"points": 51})
    result = run_study(bad, SerialExecutor())
    assert np.isfinite(result.values[0]) and not np.isfinite(result.values[1])
    assert result.failures and result.failures[0]["parameters"] == {"JA": 0.0}


def test_bad_studies_name_the_field():
    with pytest.raises(ModelError) as info:
        run_study(Study(stiffness_study([1]).document, [Axis("nope", (1.0,))], Measure("peak", "F1")), SerialExecutor())
    assert info.value.diagnostics[0].field == "axes[0].parameter"
    with pytest.raises(ModelError) as info:
        run_study(stiffness_study([1e5], Measure("max_abs_difference", "thetaA")), SerialExecutor())
    assert info.value.diagnostics[0].field == "measure.other"


def test_study_runs_on_a_local_dask_cluster():
    executor = dask_executor()
    try:
        result = run_study(stiffness_study([5e4, 2e5]), executor)
    finally:
        executor._client.close()
    single = run_study(stiffness_study([5e4, 2e5]), SerialExecutor())
    np.testing.assert_allclose(result.values, single.values, rtol=1e-12)
