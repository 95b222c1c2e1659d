"""Parameter studies: a design aid that runs a model over a grid of one or two parameters.

A study names the parameters and their values (the axes), a measure of each run (peak tension,
tracking error, energy lost, ...) and the simulation settings. Runs are independent, so they go
to an executor: a process pool over this machine's cores by default, or a Dask cluster when one
machine is not enough. Every executor has the same contract: the points go to it in batches
(:mod:`bondstudio.analyses.batches`: the document once per batch, parsed and analysed once per
worker, then only parameter vectors; each batch sends back its runs' measures as one array),
progress is reported as each batch arrives (for a progress bar), and the values are placed by
index, the same to the float whichever executor ran them.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable
from concurrent.futures import Executor
from dataclasses import dataclass, field
from typing import Any, Literal, get_args

import numpy as np

from bondstudio.analyses.batches import WorkerPool, run_batches
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.document import ModelDocument
from bondstudio.pipeline.analysis import Analysis
from bondstudio.solving.result import Result

MeasureKind = Literal[
    "peak",
    "min",
    "peak_abs",
    "final",
    "mean",
    "max_abs_difference",
    "rms_difference",
    "energy_dissipated",
    "energy_supplied",
]
#: A measure's field that names a series: ``signal``, and ``other`` for a difference.
SeriesField = Literal["signal", "other"]


@dataclass(frozen=True)
class Measure:
    kind: str
    signal: str | None = None
    other: str | None = None


@dataclass(frozen=True)
class MeasureSpec:
    """A kind of measure: what it measures, the fields of ``Measure`` it needs, and how it is
    computed from a result (``energy``: the runs also integrate the energy of each element)."""

    kind: MeasureKind
    description: str
    compute: Callable[[Result, Measure], float]
    needs: tuple[SeriesField, ...] = ("signal",)
    energy: bool = False


def _span(result: Result) -> float:
    return result.t[-1] - result.t[0]


def _series(result: Result, name: str | None) -> np.ndarray:
    """The series a measure's field names (``validate`` sees that its kind's fields are given)."""
    if name is None:
        raise KeyError("the measure names no series for this field")
    return result[name]


def _difference(result: Result, measure: Measure) -> np.ndarray:
    return _series(result, measure.signal) - _series(result, measure.other)


def _total(name: str) -> Callable[[Result, Measure], float]:
    def compute(result: Result, measure: Measure) -> float:
        from bondstudio.analyses.power import power_view

        return float(power_view(result)["totals"][name])

    return compute


_DIFFERENCE: tuple[SeriesField, ...] = ("signal", "other")

MEASURES: dict[str, MeasureSpec] = {
    m.kind: m
    for m in [
        MeasureSpec(
            "peak", "largest value of the signal over the run", lambda r, m: float(np.max(_series(r, m.signal)))
        ),
        MeasureSpec(
            "min", "smallest value of the signal over the run", lambda r, m: float(np.min(_series(r, m.signal)))
        ),
        MeasureSpec(
            "peak_abs",
            "largest magnitude of the signal over the run",
            lambda r, m: float(np.max(np.abs(_series(r, m.signal)))),
        ),
        MeasureSpec("final", "value of the signal at t_end", lambda r, m: float(_series(r, m.signal)[-1])),
        MeasureSpec(
            "mean", "time average of the signal", lambda r, m: float(np.trapezoid(_series(r, m.signal), r.t) / _span(r))
        ),
        MeasureSpec(
            "max_abs_difference",
            "largest |signal - other| over the run (e.g. tracking error thetaA - thetaP)",
            lambda r, m: float(np.max(np.abs(_difference(r, m)))),
            _DIFFERENCE,
        ),
        MeasureSpec(
            "rms_difference",
            "root mean square of signal - other",
            lambda r, m: float(np.sqrt(np.trapezoid(_difference(r, m) ** 2, r.t) / _span(r))),
            _DIFFERENCE,
        ),
        MeasureSpec(
            "energy_dissipated", "energy taken by all resistors over the run", _total("dissipated"), (), energy=True
        ),
        MeasureSpec(
            "energy_supplied",
            "energy delivered by the sources and external supplies over the run",
            _total("supplied"),
            (),
            energy=True,
        ),
    ]
}
if tuple(MEASURES) != get_args(MeasureKind):  # (the API's schema lists the kinds from MeasureKind)
    raise ImportError(f"the measures {tuple(MEASURES)} differ from MeasureKind {get_args(MeasureKind)}")
MAX_POINTS = 2500


@dataclass(frozen=True)
class Axis:
    parameter: str
    values: tuple[float, ...]


@dataclass
class Study:
    document: ModelDocument
    axes: list[Axis]
    measure: Measure
    settings: dict[str, Any] = field(default_factory=dict)  # t_end, points, method, rtol, atol

    def points(self) -> list[dict[str, float]]:
        grids = [[(a.parameter, v) for v in a.values] for a in self.axes]
        return [dict(combo) for combo in itertools.product(*grids)]


@dataclass
class StudyResult:
    axes: list[Axis]
    measure: Measure
    #: Values on the grid: shape (len(axis 1),) or (len(axis 1), len(axis 2)); NaN where a run failed.
    values: np.ndarray
    failures: list[dict[str, Any]]

    def to_dict(self) -> dict[str, Any]:
        return {
            "axes": [{"parameter": a.parameter, "values": list(a.values)} for a in self.axes],
            "measure": {"kind": self.measure.kind, "signal": self.measure.signal, "other": self.measure.other},
            "values": [None if not np.isfinite(v) else float(v) for v in self.values.ravel()],
            "shape": list(self.values.shape),
            "failures": self.failures,
        }


def validate(study: Study) -> None:
    """Refuse a study that cannot run, naming the field at fault."""
    problems = []
    if not 1 <= len(study.axes) <= 2:
        problems.append(Diagnostic("bad-study", "a study has one or two axes", field="axes"))
    n = 1
    for i, axis in enumerate(study.axes):
        if axis.parameter not in study.document.parameters:
            problems.append(
                Diagnostic(
                    "unknown-parameter",
                    f"axes[{i}].parameter: the model has no parameter {axis.parameter!r}",
                    field=f"axes[{i}].parameter",
                )
            )
        if not axis.values or not all(np.isfinite(axis.values)):
            problems.append(
                Diagnostic("bad-study", f"axes[{i}].values: give one or more finite numbers", field=f"axes[{i}].values")
            )
        n *= max(1, len(axis.values))
    if n > MAX_POINTS:
        problems.append(Diagnostic("bad-study", f"the grid has {n} points; at most {MAX_POINTS}", field="axes"))
    m = study.measure
    if m.kind not in MEASURES:
        problems.append(
            Diagnostic(
                "bad-study",
                f"measure.kind: unknown measure {m.kind!r}; use one of {', '.join(MEASURES)}",
                field="measure.kind",
            )
        )
    else:
        problems += _missing_fields(m)
    if problems:
        raise ModelError(problems)


def _missing_fields(measure: Measure) -> list[Diagnostic]:
    """The first field the measure's kind needs that is not given, as a problem naming it."""
    for name in MEASURES[measure.kind].needs:
        if not getattr(measure, name):
            what = "a signal" if name == "signal" else "a second signal"
            text = f"measure.{name}: the measure {measure.kind} needs {what}"
            return [Diagnostic("bad-study", text, field=f"measure.{name}")]
    return []


def measure_result(result: Result, measure: Measure) -> float:
    """The measure of one simulated result."""
    return MEASURES[measure.kind].compute(result, measure)


def run_point(
    doc_json: dict[str, Any], parameters: dict[str, float], measure: Measure, settings: dict[str, Any]
) -> float:
    """One run of a study on its own (studies themselves run in batches: :class:`StudyRun`)."""
    from bondstudio.model import parse_document

    doc = parse_document(doc_json)
    value, _ = StudyRun(measure, settings).run(doc, None, parameters)
    return float(value)


@dataclass(frozen=True)
class StudyRun:
    """Each run of a study in a batch: simulate at the point's parameters, take the measure."""

    measure: Measure
    settings: dict[str, Any]

    @property
    def energy(self) -> bool:
        return MEASURES[self.measure.kind].energy

    def run(
        self, doc: ModelDocument, analysis: Analysis | None, parameters: dict[str, float]
    ) -> tuple[np.ndarray, None]:
        from bondstudio.solving.simulate import simulate

        result = simulate(doc, parameters=parameters, energy=self.energy, analysis=analysis, **self.settings)
        return np.asarray(measure_result(result, self.measure)), None

    def problem(self, exc: Exception) -> list[dict[str, Any]]:
        if isinstance(exc, ModelError):
            return [d.to_dict() for d in exc.diagnostics]
        return [{"code": "run-failed", "message": str(exc)}]  # a run that failed in another way


class SerialExecutor(Executor):
    """Runs each task at once in this process (for small studies and tests)."""

    def submit(self, fn, /, *args, **kwargs):
        from concurrent.futures import Future

        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # the failure belongs to the run, reported by run_study
            future.set_exception(exc)
        return future


def default_executor(workers: int | None = None) -> Executor:
    """A process pool over this machine's cores."""
    return WorkerPool(workers or os.cpu_count() or 1)


def dask_executor(address: str | None = None) -> Executor:
    """The executor of a Dask cluster (``dask[distributed]`` extra); a local cluster without address."""
    from distributed import Client, LocalCluster

    client = Client(address) if address else Client(LocalCluster(n_workers=2, threads_per_worker=1, processes=True))
    return client.get_executor()


def run_study(
    study: Study, executor: Executor | None = None, progress: Callable[[int, int], None] | None = None
) -> StudyResult:
    """Run every point of the grid on the executor; ``progress(done, total)`` as each batch of
    runs comes back. A failed run is NaN with its problem in ``failures``; a run that never ran
    (the study was stopped) is NaN and not a failure."""
    validate(study)
    own = executor is None
    executor = executor or default_executor()
    points = study.points()
    shape = tuple(len(a.values) for a in study.axes)
    values = np.full(len(points), np.nan)
    try:
        got = run_batches(
            StudyRun(study.measure, study.settings), study.document.to_json_dict(), points, executor, progress
        )
    finally:
        if own:
            executor.shutdown(wait=True)
    for i, value in got.values.items():
        values[i] = float(value)
    failures = [{"parameters": points[i], "diagnostics": got.failures[i]} for i in sorted(got.failures)]
    return StudyResult(study.axes, study.measure, values.reshape(shape), failures)
