"""Monte Carlo: parameters drawn from distributions, the band of outputs they give.

A designer knows a string's stiffness to ±10 % and a joint's damping to within a factor: which
spread of the thumb's angle follows? Each varied parameter gets a distribution (normal, given a
mean and a standard deviation; uniform, given its ends; log-uniform for one known to a factor),
``samples`` points are drawn with a seeded generator (the same request gives the same band), the
model is run at each and every output series is summarised at each output time: the mean, the
standard deviation and the 5, 50 and 95 % points of the runs (``numpy.percentile``'s linear
estimate), so the editor can draw the band behind the nominal curve.

Runs are independent, so they go to the study's executors (a process pool or a Dask cluster)
in batches (:mod:`bondstudio.analyses.batches`, each run a :class:`SampleRun`), with the same
contract as a study's grid: the document parsed once per worker, the samples' parameter vectors
sent, each batch's output series sent back as one array, progress as each batch arrives. A run that fails is listed and left out of the band; a
normal draw that lands where the parameter cannot be (a negative mass) is such a failure rather
than silently clipped, unless the distribution is truncated to ``min``/``max``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import Executor
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from bondstudio.analyses.batches import run_batches
from bondstudio.analyses.study import SerialExecutor
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.document import ModelDocument
from bondstudio.pipeline.analysis import Analysis
from bondstudio.solving.simulate import parameter_values, simulate

Kind = Literal["normal", "uniform", "loguniform"]
#: Samples of one Monte Carlo study at most, and the outputs it may summarise.
MAX_SAMPLES = 2000
MAX_OUTPUTS = 8
#: The values kept while the runs come in (samples x points x outputs), at most.
MAX_VALUES = 8_000_000
#: Sample curves returned as they are (for a spaghetti plot behind the band).
KEPT_CURVES = 20
QUANTILES = (5.0, 50.0, 95.0)


@dataclass(frozen=True)
class Distribution:
    """How one parameter is drawn: ``normal`` (``mean``, default the parameter's value, and
    ``std``, truncated to ``[min, max]`` when they are given), ``uniform`` or ``loguniform``
    (between ``min`` and ``max``)."""

    parameter: str
    kind: Kind
    mean: float | None = None
    std: float | None = None
    min: float | None = None
    max: float | None = None


@dataclass
class MonteCarlo:
    document: ModelDocument
    distributions: list[Distribution]
    outputs: list[str]
    samples: int
    seed: int = 0
    #: Other parameters to override in every run.
    parameters: dict[str, float] = field(default_factory=dict)
    settings: dict[str, Any] = field(default_factory=dict)  # t_end, points, method, rtol, atol

    def points(self) -> list[dict[str, float]]:
        """The drawn parameter sets, the same for the same seed."""
        return draw(self)


@dataclass
class Band:
    """The runs' summary over time, per output."""

    t: np.ndarray
    mean: dict[str, np.ndarray]
    std: dict[str, np.ndarray]
    quantiles: dict[str, dict[str, np.ndarray]]
    curves: dict[str, list[np.ndarray]]
    samples: list[dict[str, float]]
    failures: list[dict[str, Any]]
    runs: int

    def to_dict(self) -> dict[str, Any]:
        def floats(a: np.ndarray) -> list[float | None]:
            return [float(v) if math.isfinite(v) else None for v in a]

        return {
            "t": self.t.tolist(),
            "mean": {k: floats(v) for k, v in self.mean.items()},
            "std": {k: floats(v) for k, v in self.std.items()},
            "quantiles": {k: {q: floats(v) for q, v in qs.items()} for k, qs in self.quantiles.items()},
            "curves": {k: [floats(c) for c in cs] for k, cs in self.curves.items()},
            "samples": self.samples,
            "failures": self.failures,
            "runs": self.runs,
        }


def validate(mc: MonteCarlo) -> None:
    """Refuse a Monte Carlo study that cannot run, naming the field at fault."""
    problems: list[Diagnostic] = []

    def bad(where: str, text: str, code: str = "bad-montecarlo") -> None:
        problems.append(Diagnostic(code, f"{where}: {text}", field=where))

    if not 1 <= mc.samples <= MAX_SAMPLES:
        bad("samples", f"give 1 to {MAX_SAMPLES} samples, not {mc.samples}")
    if not mc.distributions:
        bad("distributions", "name one or more parameters to draw")
    if not 1 <= len(mc.outputs) <= MAX_OUTPUTS:
        bad("outputs", f"name 1 to {MAX_OUTPUTS} result series")
    points = int(mc.settings.get("points") or mc.document.simulation.points)
    if mc.samples * points * max(1, len(mc.outputs)) > MAX_VALUES:
        bad(
            "samples",
            f"{mc.samples} samples of {len(mc.outputs)} outputs at {points} points are too many values "
            f"(at most {MAX_VALUES:,}); use fewer samples or output points",
        )
    seen: set[str] = set()
    for i, d in enumerate(mc.distributions):
        where = f"distributions[{i}]"
        if d.parameter not in mc.document.parameters:
            bad(f"{where}.parameter", f"the model has no parameter {d.parameter!r}", "unknown-parameter")
        elif d.parameter in seen:
            bad(f"{where}.parameter", f"{d.parameter!r} is drawn twice")
        seen.add(d.parameter)
        numbers = [v for v in (d.mean, d.std, d.min, d.max) if v is not None]
        if not all(math.isfinite(v) for v in numbers):
            bad(where, "every number must be finite")
            continue
        if d.kind == "normal":
            if d.std is None or d.std <= 0:
                bad(f"{where}.std", "a normal distribution needs a standard deviation above 0")
        elif d.min is None or d.max is None:
            bad(where, f"a {d.kind} distribution needs min and max")
        elif d.kind == "loguniform" and d.min <= 0:
            bad(f"{where}.min", "a log-uniform distribution needs min above 0")
        if d.min is not None and d.max is not None and d.min >= d.max:
            bad(f"{where}.max", f"max {d.max:g} is not above min {d.min:g}")
    if problems:
        raise ModelError(problems)


def _nominal(mc: MonteCarlo, name: str) -> float:
    return parameter_values(mc.document, [name], mc.parameters)[name]


def draw(mc: MonteCarlo) -> list[dict[str, float]]:
    """``samples`` parameter sets drawn with ``numpy.random.default_rng(seed)``, parameter by
    parameter in the order given (a truncated normal by rejection: its draws beyond ``[min, max]``
    are drawn again)."""
    validate(mc)
    rng = np.random.default_rng(mc.seed)
    columns: dict[str, np.ndarray] = {}
    for d in mc.distributions:
        n = mc.samples
        if d.kind == "uniform":
            columns[d.parameter] = rng.uniform(d.min, d.max, n)  # type: ignore[arg-type]
        elif d.kind == "loguniform":
            columns[d.parameter] = np.exp(rng.uniform(math.log(d.min), math.log(d.max), n))  # type: ignore[arg-type]
        else:
            mean = d.mean if d.mean is not None else _nominal(mc, d.parameter)
            columns[d.parameter] = _normal(rng, mean, float(d.std or 0.0), d.min, d.max, n, d.parameter)
    return [{**mc.parameters, **{k: float(v[i]) for k, v in columns.items()}} for i in range(mc.samples)]


def _normal(rng, mean: float, std: float, lo: float | None, hi: float | None, n: int, name: str) -> np.ndarray:
    lo_, hi_ = -math.inf if lo is None else lo, math.inf if hi is None else hi
    out = rng.normal(mean, std, n)
    for _ in range(100):
        outside = (out < lo_) | (out > hi_)
        if not outside.any():
            return out
        out[outside] = rng.normal(mean, std, int(outside.sum()))
    raise ModelError(
        [
            Diagnostic(
                "bad-montecarlo",
                f"the normal distribution of {name} hardly ever falls within [{lo_:g}, {hi_:g}]",
                field="distributions",
                hint="widen min/max or move the mean inside them",
            )
        ]
    )


@dataclass(frozen=True)
class SampleRun:
    """Each run of a Monte Carlo batch: its output series (one row per output) and times."""

    outputs: tuple[str, ...]
    settings: dict[str, Any]
    energy: bool = False

    def run(
        self, doc: ModelDocument, analysis: Analysis | None, parameters: dict[str, float]
    ) -> tuple[np.ndarray, np.ndarray]:
        result = simulate(doc, parameters=parameters, analysis=analysis, **self.settings)
        if result.stats.get("partial"):
            raise ModelError([Diagnostic("stopped", "the run was stopped before its end")])
        return np.array([np.asarray(result[y], dtype=float) for y in self.outputs]), result.t

    def problem(self, exc: Exception) -> list[dict[str, Any]]:
        if isinstance(exc, ModelError):
            return [d.to_dict() for d in exc.diagnostics]
        if isinstance(exc, KeyError):  # an output the result has not: every run fails alike
            message = str(exc.args[0]) if exc.args else "unknown output"
            return [{"code": "unknown-series", "message": message}]
        return [{"code": "run-failed", "message": str(exc)}]  # a run that failed in another way


def run_montecarlo(
    mc: MonteCarlo, executor: Executor | None = None, progress: Callable[[int, int], None] | None = None
) -> Band:
    """Run every sample on the executor (in this process without one); ``progress(done, total)``
    as each batch of runs comes back."""
    samples = draw(mc)
    executor = executor or SerialExecutor()
    kind = SampleRun(tuple(mc.outputs), mc.settings)
    collected = run_batches(kind, mc.document.to_json_dict(), samples, executor, progress)
    got = {i: {y: rows[k] for k, y in enumerate(mc.outputs)} for i, rows in collected.values.items()}
    failures = [{"parameters": samples[i], "diagnostics": collected.failures[i]} for i in sorted(collected.failures)]
    return summarise(mc, samples, got, collected.t, failures)


def summarise(
    mc: MonteCarlo,
    samples: list[dict[str, float]],
    got: dict[int, dict[str, np.ndarray]],
    t: np.ndarray | None,
    failures: list[dict[str, Any]],
) -> Band:
    """The band of the runs that finished (all NaN where none did)."""
    order = sorted(got)
    t = t if t is not None else np.zeros(0)
    mean, std, quantiles, curves = {}, {}, {}, {}
    for y in mc.outputs:
        if order:
            stack = np.vstack([got[i][y] for i in order])
            mean[y] = stack.mean(axis=0)
            std[y] = stack.std(axis=0, ddof=1) if len(order) > 1 else np.zeros_like(t)
            qs = np.percentile(stack, QUANTILES, axis=0)
            quantiles[y] = {f"p{int(q)}": qs[k] for k, q in enumerate(QUANTILES)}
            curves[y] = [got[i][y] for i in order[:KEPT_CURVES]]
        else:
            mean[y] = std[y] = np.full_like(t, np.nan)
            quantiles[y] = {f"p{int(q)}": np.full_like(t, np.nan) for q in QUANTILES}
            curves[y] = []
    return Band(t, mean, std, quantiles, curves, samples, failures, len(order))


__all__ = ["Band", "Distribution", "MonteCarlo", "draw", "run_montecarlo", "SampleRun", "validate"]
