"""A mode of a linearised model played in the 3D view (issue #14): a synthetic result.

The 3D view plays a result's frames (``bondstudio.viewer.service``); a mode is shown the same
way, through the same path that turns series into link poses (``kinematics.motion``). The
result is built from the mode: every state in the mode's shape follows

    x(t) = x0 + s * Re(v * exp(i * 2 pi t))        (t in periods: one period per second)

about the operating point ``x0``, with ``v`` the shape scaled so its largest entry is 1 and
``s`` chosen so that the largest turn of any link away from its pose at ``x0`` is
``amplitude`` radians (when the mode turns no link, ``s = amplitude``). A state the shape does
not name (an observer's integral, say) is integrated from its derivative along the motion, so
the joint angles an observer carries swing with the mode too. Every other series the scene reads
(outputs, bond efforts and flows) is the compiled system's value at those states, as in a run.

Pure numpy on an analysis; :func:`mode_result` is what the route calls.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from scipy.integrate import cumulative_trapezoid

from bondstudio.core import expressions as ex
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.document import ModelDocument
from bondstudio.model.scene import Scene
from bondstudio.pipeline.analysis import Analysis, analyze, flattened
from bondstudio.solving.result import build_result
from bondstudio.solving.simulate import parameter_values, simulate
from bondstudio.viewer.kinematics import motion

#: Frames per period of a played mode.
FRAMES_PER_PERIOD = 48
#: Periods a played mode lasts (it loops).
DEFAULT_PERIODS = 3
#: The largest amplitude asked for, in radians of link turn.
MAX_AMPLITUDE = 1.0
#: The first, small scale of the shape, whose link turn sets the scale (turns are linear there).
PROBE = 1e-6


def _error(code: str, message: str, field: str, hint: str | None = None) -> ModelError:
    return ModelError([Diagnostic(code, message, field=field, hint=hint)])


def shape_vector(states: Sequence[str], shape: Mapping[str, Sequence[float]]) -> np.ndarray:
    """The shape as a complex vector over ``states`` (0 where it names none), largest entry 1.

    Raises ModelError naming ``shape.NAME`` for a state the model does not have, and ``shape``
    when every entry is zero."""
    known = set(states)
    for name in shape:
        if name not in known:
            raise _error(
                "unknown-state",
                f"shape.{name[:64]}: the model has no state {name[:64]!r}",
                f"shape.{name[:64]}",
                hint=f"use the states of the linearisation: {', '.join(states)}",
            )
    v = np.array([complex(*shape[s]) if s in shape else 0j for s in states], dtype=complex)
    top = float(np.max(np.abs(v))) if len(v) else 0.0
    if not top > 0 or not math.isfinite(top):
        raise _error("empty-shape", "the mode's shape is zero: nothing moves", "shape", hint="play another mode")
    return v / top


def mode_times(periods: int = DEFAULT_PERIODS) -> np.ndarray:
    """The played times: ``periods`` periods of one second, FRAMES_PER_PERIOD frames each."""
    return np.linspace(0.0, float(periods), periods * FRAMES_PER_PERIOD + 1)


def mode_states(
    x0: np.ndarray, v: np.ndarray, t: np.ndarray, scale: float, moving: np.ndarray | None = None
) -> np.ndarray:
    """``x0 + scale * Re(v exp(2 pi i t))`` for the states marked ``moving`` (all by default);
    the others stay at ``x0``. One row per state, one column per time."""
    phase = np.exp(2j * math.pi * t)
    y = x0[:, None] + scale * np.real(v[:, None] * phase[None, :])
    if moving is not None:
        y[~moving] = x0[~moving, None]
    return y


def _integrate_free(
    analysis: Analysis, p: tuple[float, ...], t_played: np.ndarray, y: np.ndarray, free: np.ndarray, omega: float
) -> None:
    """Integrate, in place, the states not in the shape (``free``) from their derivative along
    the motion; the motion's real time is ``t_played / (omega / 2 pi)``."""
    if not free.any():
        return
    _, _, compiled = analysis.simulable()
    rhs, _ = compiled.make(p)
    seconds = t_played * (2 * math.pi / omega)
    dx = np.array([rhs(float(ts), y[:, i]) for i, ts in enumerate(seconds)], dtype=float).T
    for i in np.flatnonzero(free):
        y[i] = y[i, 0] + cumulative_trapezoid(dx[i], seconds, initial=0.0)


def _largest_turn(
    scene: Scene, t: np.ndarray, series: Mapping[str, np.ndarray], parameters: Mapping[str, float]
) -> float:
    """The largest angle (rad) any link turns away from its pose in the first frame (read from
    ``|R(t) R(0)^T - I|``, exact for small turns too)."""
    m = motion(scene, t, series, parameters)
    turn = 0.0
    for rotation, _ in m.links.values():
        relative = np.einsum("nij,kj->nik", rotation, rotation[0]) - np.eye(3)
        chord = np.linalg.norm(relative, axis=(1, 2)) / (2 * math.sqrt(2))
        turn = max(turn, float(np.max(2 * np.arcsin(np.clip(chord, 0.0, 1.0)))))
    return turn


def _series(
    analysis: Analysis, p: tuple[float, ...], t: np.ndarray, y: np.ndarray, values: Mapping[str, float]
) -> dict[str, np.ndarray]:
    """Every series of a run (states, outputs, bonds' e and f) at the states ``y``."""
    _, _, compiled = analysis.simulable()
    with np.errstate(all="ignore"):
        at = compiled.evaluate(p, t, y)
    at.update({"par:" + n: np.full_like(t, v) for n, v in values.items()})
    return build_result(analysis, t, y, at, {}).series


def mode_result(
    doc: ModelDocument,
    parameters: Mapping[str, float] | None,
    x0: Mapping[str, float],
    eigenvalue: Sequence[float],
    shape: Mapping[str, Sequence[float]],
    amplitude: float,
    periods: int = DEFAULT_PERIODS,
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The synthetic result of one mode: times (in periods) and every series the scene may read.

    ``x0`` is the operating point, a value for every state by name; ``eigenvalue`` ``[re, im]``
    sets the motion's real time for the states integrated along it (one period is ``2 pi / |l|``
    seconds). Raises ModelError naming the field at fault."""
    if not (0 < amplitude <= MAX_AMPLITUDE):
        raise _error("out-of-range", f"amplitude {amplitude:g} must lie in (0, {MAX_AMPLITUDE:g}] rad", "amplitude")
    analysis = analyze(doc)
    _, system, _ = analysis.simulable()
    states = [st.name for st in system.states]
    missing = [s for s in states if s not in x0]
    if missing:
        raise _error("unknown-state", f"the operating point has no value for {missing[0]!r}", "state")
    values = parameter_values(flattened(doc).document, system.parameters, dict(parameters or {}))
    p = tuple(values[n] for n in system.parameters)
    v = shape_vector(states, shape)
    moving = np.array([s in shape for s in states])
    omega = math.hypot(float(eigenvalue[0]), float(eigenvalue[1])) or 1.0
    x = np.array([float(x0[s]) for s in states], dtype=float)
    t = mode_times(periods)

    def series_at(scale: float) -> dict[str, np.ndarray]:
        y = mode_states(x, v, t, scale, moving)
        _integrate_free(analysis, p, t, y, ~moving, omega)
        return _series(analysis, p, t, y, values)

    scale = amplitude
    if doc.scene is not None and doc.scene.links:
        probe = PROBE * max(1.0, float(np.max(np.abs(x))))
        for _ in range(2):  # a small probe (linear), then once more at the scale found
            turn = _largest_turn(doc.scene, t, series_at(probe), values)
            if not turn > 1e-12:
                break
            scale = probe = probe * amplitude / turn
    return t, series_at(scale)


def operating_state(
    doc: ModelDocument, parameters: Mapping[str, float] | None, t: float, time_budget: float | None = None
) -> dict[str, float]:
    """The state of a run at time ``t`` (its initial state at 0), by state name: the point a
    mode of ``{"t": t}`` swings about. Raises ModelError (or SimulationError) as a run does."""
    _, system, _ = analyze(doc).simulable()
    if t <= 0:
        values = parameter_values(flattened(doc).document, system.parameters, dict(parameters or {}))
        return {st.name: float(ex.evaluate(st.initial, lambda key: values[key[4:]])) for st in system.states}
    r = simulate(doc, parameters=dict(parameters or {}), t_end=float(t), points=2, time_budget=time_budget)
    return {st.name: float(r.series[st.name][-1]) for st in system.states}


__all__ = [
    "DEFAULT_PERIODS",
    "FRAMES_PER_PERIOD",
    "MAX_AMPLITUDE",
    "mode_result",
    "mode_states",
    "mode_times",
    "operating_state",
    "shape_vector",
]
