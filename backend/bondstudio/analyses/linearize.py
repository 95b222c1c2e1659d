"""Linearisation: a model about an operating point -> A, B, C, D, modes, transfer functions, Bode.

The operating point is the state at a time ``t`` of a run (simulated to ``t`` with the project's
solver) or an equilibrium (the sources held at their value at ``t``, ``f(x) = 0`` solved with
``scipy.optimize.root``). The inputs are sources: each chosen source's law is given an added
parameter ``u`` (0 at the point), so ``B`` and ``D`` are derivatives by ``u`` and the system the
compiler builds for that document is the one linearised, derivative causality and algebraic
loops included (the reduced system the integrator sees).

The Jacobian is exact: the assignment trees (``core.expressions``) are evaluated in the
compiler's order carrying, beside each value, its derivative by every state and input (forward
mode; a torn loop's tears by the implicit function theorem). Piecewise laws are differentiated on
the branch they are on, and every piecewise choice made, and every one sitting on its kink, is
reported in ``notes``. Central finite differences of the compiled right-hand side are the
fallback (``method="finite-differences"``), used when the exact pass meets a value it cannot
differentiate (a domain edge) and kept to check the exact one.

Everything else is numbers of ``A`` .. ``D``: eigenvalues and modes (natural frequency, damping
ratio, shape, participation factors), per input/output pair the poles, the invariant zeros and the
gain, the frequency response on a log grid, and the time scales (``1/|Re|`` of a real eigenvalue,
the period of an oscillatory one).
"""

from __future__ import annotations

import math
import threading
from collections import OrderedDict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
import scipy.linalg
from scipy.optimize import root

from bondstudio.core import expressions as ex
from bondstudio.core.budget import checkpoint
from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.core.expressions import Node, Num, Op, Var
from bondstudio.model.document import ModelDocument
from bondstudio.model.load import parse_document
from bondstudio.pipeline.analysis import analyze, flattened
from bondstudio.pipeline.compiler import CompiledSystem, LoopSolveError
from bondstudio.pipeline.equations import EquationSystem, Loop
from bondstudio.solving.result import Result
from bondstudio.solving.simulate import parameter_values, simulate

#: The most frequencies one response may have.
MAX_FREQUENCIES = 2000
#: The most input/output pairs (transfer functions) one linearisation answers.
MAX_PAIRS = 400
#: Frequencies of the default grid.
DEFAULT_COUNT = 200
#: The laws of these functions have branches: their choices and kinks are reported.
PIECEWISE = frozenset({"min", "max", "abs", "sign", "step", "ramp", "clip", "where", "pulse", "%"})
#: A branch point this close (relative) to the operating point is a kink.
KINK_BAND = 1e-9
#: An eigenvalue this small against the largest (or against 1) is zero: a pure integrator.
ZERO_EIGENVALUE = 1e-10
_SOURCE_LAWS = {"Se": "effort", "Sf": "flow"}


@dataclass(frozen=True)
class OperatingPoint:
    """Where to linearise: the state at time ``t`` of a run, or the equilibrium with the sources
    held at their value at ``t``."""

    t: float = 0.0
    equilibrium: bool = False


@dataclass(frozen=True)
class FrequencyGrid:
    """A log grid of angular frequencies in rad/s (start and stop default from the eigenvalues)."""

    start: float | None = None
    stop: float | None = None
    count: int = DEFAULT_COUNT


@dataclass(frozen=True)
class Spectrum:
    """The eigenvalues of A, its right eigenvectors (columns) and, when A is diagonalisable with
    a well-conditioned basis, their inverse (the left eigenvectors as rows)."""

    values: np.ndarray
    vectors: np.ndarray
    left: np.ndarray | None


def spectrum(a: np.ndarray) -> Spectrum:
    """The eigen-decomposition of ``a``, once for the modes, the responses and the time scales."""
    if a.size == 0:
        return Spectrum(np.zeros(0, dtype=complex), np.zeros((0, 0), dtype=complex), None)
    values, vectors = np.linalg.eig(a)
    try:
        left = np.linalg.inv(vectors)
    except np.linalg.LinAlgError:
        return Spectrum(values, vectors, None)
    condition = np.linalg.norm(vectors, 1) * np.linalg.norm(left, 1)
    return Spectrum(values, vectors, left if condition < 1e8 else None)


@dataclass
class Linearization:
    """A model linearised about a point: ``dx = A dx + B du``, ``dy = C dx + D du``."""

    states: list[str]
    inputs: list[str]
    outputs: list[str]
    t: float
    x: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    method: str
    notes: list[Diagnostic] = field(default_factory=list)
    frequencies: FrequencyGrid = field(default_factory=FrequencyGrid)

    @cached_property
    def spectrum(self) -> Spectrum:
        return spectrum(self.A)

    @property
    def eigenvalues(self) -> np.ndarray:
        return self.spectrum.values

    def to_dict(self) -> dict[str, Any]:
        """JSON data for the API and the CLI."""
        eig = self.eigenvalues
        omega = frequency_grid(self.frequencies, eig)
        return {
            "states": self.states,
            "inputs": self.inputs,
            "outputs": self.outputs,
            "at": {"t": self.t, "state": dict(zip(self.states, self.x.tolist()))},
            "A": self.A.tolist(),
            "B": self.B.tolist(),
            "C": self.C.tolist(),
            "D": self.D.tolist(),
            "jacobian": self.method,
            "eigenvalues": [[float(v.real), float(v.imag)] for v in _sorted(eig)],
            "modes": modes(self.spectrum, self.states),
            "frequency": omega.tolist(),
            "responses": responses(self, omega),
            "time_scales": time_scales(eig),
            "notes": [d.to_dict() for d in self.notes],
        }


# -- the input document -------------------------------------------------------------------------


def _unused_name(doc: ModelDocument, stem: str) -> str:
    name = stem
    while name in doc.parameters:
        name = "_" + name
    return name


def _input_document(flat: ModelDocument, inputs: Sequence[str]) -> tuple[ModelDocument, list[str]]:
    """The flattened document with each input source's law plus a parameter of its own (0)."""
    data = flat.to_json_dict()
    names = [_unused_name(flat, f"lin_u{i}") for i in range(len(inputs))]
    by_id = {e["id"]: e for e in data["elements"]}
    for name, source in zip(names, inputs):
        element = by_id[source]
        law = _SOURCE_LAWS[element["type"]]
        given = element.get("parameters", {}).get(law, 0.0)
        text = repr(float(given)) if isinstance(given, (int, float)) else f"({given})"
        element.setdefault("parameters", {})[law] = f"{text} + {name}"
        data["parameters"][name] = {"value": 0.0}
    return parse_document(data), names


_WITH_INPUTS: OrderedDict[tuple[str, tuple[str, ...]], tuple[EquationSystem, CompiledSystem, list[str]]] = OrderedDict()
_WITH_INPUTS_SIZE = 64
_LOCK = threading.Lock()


def _with_inputs(
    flat: ModelDocument, topology: str, inputs: Sequence[str]
) -> tuple[EquationSystem, CompiledSystem, list[str]]:
    """The equations and compiled system of the flattened document with its inputs, and the
    inputs' parameters; cached by the model's topology and the inputs, so a slider pull parses
    no document."""
    key = (topology, tuple(inputs))
    with _LOCK:
        hit = _WITH_INPUTS.get(key)
        if hit is not None:
            _WITH_INPUTS.move_to_end(key)
            return hit
    with_inputs, u_names = _input_document(flat, inputs)
    _, system, compiled = analyze(with_inputs).simulable()
    with _LOCK:
        _WITH_INPUTS[key] = (system, compiled, u_names)
        while len(_WITH_INPUTS) > _WITH_INPUTS_SIZE:
            _WITH_INPUTS.popitem(last=False)
    return system, compiled, u_names


def _check_inputs(flat: ModelDocument, inputs: Sequence[str]) -> None:
    types = {e.id: e.type for e in flat.elements}
    problems = []
    for i, source in enumerate(inputs):
        where = f"inputs[{i}]"
        if source not in types:
            problems.append(_problem("unknown-input", f"{where}: the model has no element {source!r}", where))
        elif types[source] not in _SOURCE_LAWS:
            problems.append(
                _problem(
                    "not-a-source",
                    f"{where}: {source} is of type {types[source]}, not a source (Se or Sf)",
                    where,
                    elements=(source,),
                    hint="choose an Se or Sf element as an input",
                )
            )
        elif source in inputs[:i]:
            problems.append(_problem("duplicate-input", f"{where}: {source} is given twice", where, elements=(source,)))
    if problems:
        raise ModelError(problems)


def _problem(code: str, message: str, where: str | None = None, **more: Any) -> Diagnostic:
    hint = more.pop("hint", None)
    return Diagnostic(code, message, field=where, hint=hint, **more)


# -- outputs ----------------------------------------------------------------------------------


def output_keys(system: EquationSystem, outputs: Sequence[str]) -> list[str]:
    """The variable key of each output series (a state, a named output, ``BOND.e``, ``BOND.f``)."""
    by_name = {st.name: st.key for st in system.states}
    bonds = set(system.causal.graph.bonds)
    keys, problems = [], []
    for i, name in enumerate(outputs):
        owner, _, attr = name.rpartition(".")
        if name in by_name:
            keys.append(by_name[name])
        elif name in system.outputs:
            keys.append(system.key_of(system.outputs[name]))
        elif attr in ("e", "f") and owner in bonds:
            keys.append(system.key_of(f"{attr}:{owner}"))
        else:
            known = ", ".join([*by_name, *system.outputs][:30])
            problems.append(
                _problem(
                    "unknown-output",
                    f"outputs[{i}]: the model has no series {name!r}",
                    f"outputs[{i}]",
                    hint=f"name a state, an output or BOND.e / BOND.f; e.g. {known}",
                )
            )
    if problems:
        raise ModelError(problems)
    return keys


# -- the exact Jacobian: forward mode along the assignments ----------------------------------------


class _Forward:
    """Values and derivatives (by the states, then the inputs) of every variable at one point."""

    def __init__(self, system: EquationSystem, seeds: dict[str, int], values: dict[str, float], names: Callable):
        self.system = system
        self.seeds = seeds
        self.values = values
        self.width = len(seeds) + max((len(loop.tears) for loop in system.loops), default=0)
        self.tangent: dict[str, np.ndarray | None] = {}
        self.notes: list[Diagnostic] = []
        self._units: dict[str, np.ndarray] = {}
        self._names = names
        self._origin = ""

    def run(self) -> None:
        for block in self.system.order:
            checkpoint()
            if isinstance(block, str):
                self._origin = self.system.origins.get(block, block)
                self.tangent[block] = self._eval(self.system.assignments[block])[1]
            else:
                self._loop(block)

    def derivative(self, key: str) -> np.ndarray:
        """d(key)/d(states, inputs)."""
        n = len(self.seeds)
        if key in self.tangent:
            return _dense(self.tangent[key], self.width)[:n]
        out = np.zeros(n)
        if key in self.seeds:
            out[self.seeds[key]] = 1.0
        return out

    def _var(self, key: str) -> tuple[float, np.ndarray | None]:
        if key in self.tangent:
            return self.values[key], self.tangent[key]
        if key in self.seeds:
            d = self._units.get(key)
            if d is None:  # (tangents are never changed in place: one unit vector serves every read)
                d = self._units[key] = np.zeros(self.width)
                d[self.seeds[key]] = 1.0
            return self.values[key], d
        return self.values[key], None

    def _loop(self, loop: Loop) -> None:
        """Members of a torn loop: their derivatives through the tears, whose own derivatives
        follow from the residuals (implicit function theorem)."""
        n, k = len(self.seeds), len(loop.tears)
        for i, tear in enumerate(loop.tears):
            d = np.zeros(self.width)
            d[n + i] = 1.0
            self.tangent[tear] = d
        for key in loop.order:
            self._origin = self.system.origins.get(key, key)
            self.tangent[key] = _dense(self._eval(self.system.assignments[key])[1], self.width)
        residual = np.array([_dense(self._eval(self.system.assignments[t])[1], self.width) for t in loop.tears])
        residual[:, n : n + k] -= np.eye(k)
        try:
            dz = -np.linalg.solve(residual[:, n : n + k], residual[:, :n])
        except np.linalg.LinAlgError:
            raise ArithmeticError("singular algebraic loop at the operating point") from None
        for key in loop.order + loop.tears:
            d = _dense(self.tangent[key], self.width)
            full = np.zeros(self.width)
            full[:n] = d[:n] + d[n : n + k] @ dz
            self.tangent[key] = full

    def _eval(self, node: Node) -> tuple[float, np.ndarray | None]:
        if isinstance(node, Num):
            return node.value, None
        if isinstance(node, Var):
            return self._var(node.key)
        assert isinstance(node, Op)
        if node.op == "where":
            c = self._eval(node.args[0])[0]
            self._branch(node, 1 if c else 2, abs(self._condition_gap(node.args[0])))
            return self._eval(node.args[1] if c else node.args[2])
        args = [self._eval(a) for a in node.args]
        return _rule(self, node, [a[0] for a in args], [a[1] for a in args])

    def _condition_gap(self, cond: Node) -> float:
        if isinstance(cond, Op) and cond.op in ex.COMPARE:
            a, b = (self._eval(x)[0] for x in cond.args)
            return _relative_gap(a, b)
        return math.inf

    def _branch(self, node: Op, chosen: int, gap: float) -> None:
        """Note the branch a piecewise function takes here, as a kink when it is at the switch."""
        law = self._names(node)
        branch = self._names(node.args[chosen]) if chosen < len(node.args) else ""
        element = self._origin
        elements = (element,) if element in self.system.causal.graph.elements else ()
        if gap <= KINK_BAND:
            self.notes.append(
                Diagnostic(
                    "kink",
                    f"{element}: {law} is at its switch at this point: the linearisation takes the "
                    f"branch {branch or 'chosen'}, but the other side behaves otherwise",
                    severity="warning",
                    elements=elements,
                    hint="linearise a little away from the switch (another t, a pretension) for a model that holds on both sides",
                )
            )
        else:
            self.notes.append(
                Diagnostic(
                    "branch",
                    f"{element}: {law} follows its branch {branch} at this point; the linear model holds while it does",
                    severity="info",
                    elements=elements,
                )
            )


def _dense(d: np.ndarray | None, width: int) -> np.ndarray:
    return np.zeros(width) if d is None else d


def _relative_gap(a: float, b: float) -> float:
    scale = abs(a) + abs(b)
    return abs(a - b) / scale if scale > 0 else 0.0


def _scaled(d: np.ndarray | None, s: float) -> np.ndarray | None:
    return None if d is None or s == 0.0 else d * s


def _plus(*terms: np.ndarray | None) -> np.ndarray | None:
    out = None
    for t in terms:
        if t is not None:
            out = t.copy() if out is None else out + t
    return out


_CHAIN: dict[str, Callable[[float], float]] = {
    "sin": math.cos,
    "cos": lambda x: -math.sin(x),
    "tan": lambda x: 1.0 / math.cos(x) ** 2,
    "exp": math.exp,
    "log": lambda x: 1.0 / x,
    "log10": lambda x: 1.0 / (math.log(10.0) * x),
    "sqrt": lambda x: 0.5 / math.sqrt(x),
    "sinh": math.cosh,
    "cosh": math.sinh,
    "tanh": lambda x: 1.0 - math.tanh(x) ** 2,
    "asin": lambda x: 1.0 / math.sqrt(1.0 - x * x),
    "acos": lambda x: -1.0 / math.sqrt(1.0 - x * x),
    "atan": lambda x: 1.0 / (1.0 + x * x),
}


def _rule(fw: _Forward, node: Op, v: list[float], d: list[np.ndarray | None]) -> tuple[float, np.ndarray | None]:
    """The value of one operator and its derivative, from its arguments' (mirrors ``ex.diff``)."""
    op = node.op
    value = ex.evaluate(Op(op, tuple(Num(x) for x in v)), lambda _: 0.0)
    if op == "sum":
        return value, _plus(*d)
    if op == "neg":
        return value, _scaled(d[0], -1.0)
    if op == "*":
        return value, _plus(_scaled(d[0], v[1]), _scaled(d[1], v[0]))
    if op == "/":
        return value, _plus(_scaled(d[0], 1.0 / v[1]), _scaled(d[1], -v[0] / v[1] ** 2))
    if op == "**":
        base, expo = v
        dbase = _scaled(d[0], expo * math.pow(base, expo - 1.0)) if d[0] is not None else None
        dexpo = _scaled(d[1], value * math.log(base)) if d[1] is not None else None
        return value, _plus(dbase, dexpo)
    if op in _CHAIN:
        return value, _scaled(d[0], _CHAIN[op](v[0]))
    if op == "atan2":
        y, x = v
        r2 = x * x + y * y
        return value, _plus(_scaled(d[0], x / r2), _scaled(d[1], -y / r2))
    if op == "%":
        return value, d[0]
    if op in ("min", "max"):
        pick = max if op == "max" else min
        chosen = v.index(pick(v))
        others = [x for i, x in enumerate(v) if i != chosen]
        fw._branch(node, chosen, min((_relative_gap(v[chosen], x) for x in others), default=math.inf))
        return value, d[chosen]
    if op in ("abs", "ramp"):
        if v[0] == 0.0:
            fw._branch(node, 0, 0.0)
        slope = (1.0 if v[0] >= 0 else -1.0) if op == "abs" else (1.0 if v[0] >= 0 else 0.0)
        return value, _scaled(d[0], slope)
    if op == "clip":
        x, lo, hi = v
        chosen = 1 if x < lo else 2 if x > hi else 0
        fw._branch(node, chosen, min(_relative_gap(x, lo), _relative_gap(x, hi)))
        return value, d[chosen]
    return value, None  # sign, step, pulse, comparisons, logic: flat almost everywhere


def exact_jacobian(
    system: EquationSystem,
    values: dict[str, float],
    seeds: dict[str, int],
    keys: Sequence[str],
    names: Callable[[Node], str],
) -> tuple[np.ndarray, list[Diagnostic]]:
    """d(keys)/d(seeds) at the point whose every variable ``values`` holds, and the notes on the
    piecewise laws met."""
    fw = _Forward(system, seeds, values, names)
    with np.errstate(all="raise"):
        fw.run()
    rows = np.array([fw.derivative(k) for k in keys]).reshape(len(keys), len(seeds))
    return rows, _unique(fw.notes)


def _unique(notes: list[Diagnostic]) -> list[Diagnostic]:
    seen: dict[str, Diagnostic] = {}
    for d in notes:
        seen.setdefault(d.message, d)
    return list(seen.values())


# -- the model at a point -----------------------------------------------------------------------


@dataclass
class _Point:
    """The compiled system with its inputs, bound to parameter values."""

    system: EquationSystem
    compiled: CompiledSystem
    names: list[str]  # parameters of the system, in order
    values: dict[str, float]  # parameter values
    inputs: list[str]  # the input parameters

    def parameters(self, u: np.ndarray | None = None) -> tuple[float, ...]:
        given = dict(self.values)
        if u is not None:
            given.update(zip(self.inputs, u.tolist()))
        return tuple(given[n] for n in self.names)

    def rates(self, t: float, x: np.ndarray, u: np.ndarray | None = None) -> np.ndarray:
        rhs, _ = self.compiled.make(self.parameters(u))
        return np.asarray(rhs(t, x), dtype=float)

    def variables(self, t: float, x: np.ndarray, u: np.ndarray | None = None) -> dict[str, float]:
        """Every variable's value: assignments, states, parameters and t."""
        _, point = self.compiled.make(self.parameters(u))
        out = dict(zip(self.compiled.value_keys, point(t, x)))
        out.update({"par:" + n: v for n, v in zip(self.names, self.parameters(u))})
        out.update({st.key: float(v) for st, v in zip(self.system.states, x)})
        out.update({key: 0.0 for key in self.compiled.inputs})  # (end stops free: a limit is an event)
        # a measured column is a known signal at the operating point (its value at t), not an input
        out.update({key: table.scalar()(t) for key, table in self.system.tables.items()})
        out["t"] = t
        return out


def _key_value(values: dict[str, float], key: str) -> float:
    return values[key]


def finite_difference_jacobian(point: _Point, t: float, x: np.ndarray, out_keys: Sequence[str]) -> np.ndarray:
    """[[A, B], [C, D]] by central differences of the compiled right-hand side and outputs."""
    n, m = len(x), len(point.inputs)
    z0 = np.concatenate([x, np.zeros(m)])

    def f(z: np.ndarray) -> np.ndarray:
        xs, u = z[:n], z[n:]
        values = point.variables(t, xs, u)
        return np.concatenate([point.rates(t, xs, u), [_key_value(values, k) for k in out_keys]])

    columns = []
    for j in range(n + m):
        checkpoint()
        h = 1e-6 * max(1.0, abs(z0[j])) if j >= n else 1e-6 * max(1e-3, abs(z0[j]))
        up, down = z0.copy(), z0.copy()
        up[j] += h
        down[j] -= h
        columns.append((f(up) - f(down)) / (2 * h))
    return np.array(columns).T.reshape(n + len(out_keys), n + m)


def _namer(system: EquationSystem) -> Callable[[Node], str]:
    """Expression text of a resolved tree, in the model's own words (``Ks1.e``, ``Rs1``)."""
    graph = system.causal.graph
    owner: dict[str, str] = {}
    for el in graph.elements.values():
        if not el.spec.is_junction:
            for a in el.attachments:
                owner.setdefault(a.bond, el.id)
    junction = system.display_junctions  # a junction's common variable: ds1.f
    states = {st.key: st.name for st in system.states}

    def word(key: str) -> str:
        kind, _, rest = key.partition(":")
        if key in states:
            return states[key]
        if kind in ("e", "f"):
            return f"{owner.get(rest) or junction.get(key) or rest}.{kind}"
        if kind in ("par", "out", "obs"):
            return rest
        return key

    def name(node: Node) -> str:
        return ex.to_python(node, word, functions="")

    return name


# -- linearise ----------------------------------------------------------------------------------


def _finite(name: str, matrix: np.ndarray, rows: Sequence[str], columns: Sequence[str]) -> None:
    bad = np.argwhere(~np.isfinite(matrix))
    if bad.size:
        i, j = bad[0]
        raise ModelError(
            [
                Diagnostic(
                    "not-finite",
                    f"{name}[{i}][{j}] (d {rows[i]} / d {columns[j]}) is {matrix[i, j]!r} at the operating point",
                    hint="linearise at another point, away from a division by zero or a domain edge",
                )
            ]
        )


def _initial_state(system: EquationSystem, values: dict[str, float]) -> np.ndarray:
    try:
        return np.array([ex.evaluate(st.initial, lambda k: values[k[4:]]) for st in system.states], dtype=float)
    except (ArithmeticError, ValueError) as exc:
        raise ModelError([Diagnostic("bad-initial", f"initial value: {exc}")]) from None


def linearize(
    doc: ModelDocument,
    parameters: dict[str, float] | None = None,
    inputs: Sequence[str] = (),
    outputs: Sequence[str] = (),
    at: OperatingPoint | None = None,
    frequencies: FrequencyGrid | None = None,
    run: Callable[[float], Result] | None = None,
    method: str = "exact",
) -> Linearization:
    """Linearise ``doc`` about ``at`` for the source ``inputs`` and the series ``outputs``.

    ``run(t)`` simulates the model to ``t`` (default: :func:`simulate` with the model's own
    settings, the given parameters); the API passes one within its limits. Raises ModelError for
    a model that cannot run, an unknown input or output, or a point with no equilibrium.
    """
    if method not in ("exact", "finite-differences"):
        raise ValueError(f"method must be 'exact' or 'finite-differences', not {method!r}")
    at = at or OperatingPoint()
    _check_point(at)
    analysis = analyze(doc)
    analysis.simulable()
    flat = flattened(doc).document
    _check_inputs(flat, inputs)
    system, compiled, u_names = _with_inputs(flat, analysis.topology, inputs)
    if not system.states:
        raise ModelError(
            [Diagnostic("no-states", "the model has no states: there is nothing to linearise", hint="add an I or C")]
        )
    out_keys = output_keys(system, outputs)
    if len(inputs) * len(outputs) > MAX_PAIRS:
        raise ModelError(
            [
                _problem(
                    "too-many-pairs",
                    f"outputs: {len(inputs)} inputs and {len(outputs)} outputs make {len(inputs) * len(outputs)} "
                    f"transfer functions, more than the {MAX_PAIRS} one linearisation answers",
                    "outputs",
                    hint="ask for fewer inputs or outputs at a time",
                )
            ]
        )
    own = [n for n in system.parameters if n not in u_names]
    values = {**parameter_values(flat, own, parameters), **dict.fromkeys(u_names, 0.0)}
    point = _Point(system, compiled, list(system.parameters), values, u_names)
    seeds = {st.key: i for i, st in enumerate(system.states)}
    seeds.update({"par:" + u: len(system.states) + j for j, u in enumerate(u_names)})
    names = _namer(system)
    x0 = _initial_state(system, values)
    notes: list[Diagnostic] = []

    def jacobian(x: np.ndarray) -> tuple[np.ndarray, list[Diagnostic], str]:
        keys = [system.key_of(st.rate) for st in system.states] + out_keys
        if method == "exact":
            try:
                jac, found = exact_jacobian(system, point.variables(at.t, x), seeds, keys, names)
                return jac, found, "exact"
            except (ArithmeticError, ValueError):
                pass  # a domain edge of a law: differences of the compiled code instead
        _, found = _safe_notes(system, point, at.t, x, seeds, keys, names)
        return finite_difference_jacobian(point, at.t, x, out_keys), found, "finite-differences"

    try:
        if at.equilibrium:
            x, notes = _equilibrium(point, at.t, x0, lambda x: jacobian(x)[0][: len(x0), : len(x0)])
        elif at.t == 0.0:
            x = x0
        else:
            x = _state_at(system, (run or _simulator(doc, parameters))(at.t))
        jac, found, used = jacobian(x)
    except LoopSolveError as exc:
        raise ModelError([Diagnostic("loop-failed", f"algebraic loop at the operating point: {exc}")]) from None
    except (OverflowError, ZeroDivisionError, ValueError) as exc:
        raise ModelError(
            [
                Diagnostic(
                    "no-derivative",
                    f"a law has no derivative at the operating point ({exc})",
                    hint="linearise at another time or point, away from a law's edge (sqrt or log of 0, a division by zero)",
                )
            ]
        ) from None
    n = len(system.states)
    states = [st.name for st in system.states]
    _finite("A", jac[:n, :n], states, states)
    _finite("B", jac[:n, n:], states, list(inputs))
    _finite("C", jac[n:, :n], list(outputs), states)
    _finite("D", jac[n:, n:], list(outputs), list(inputs))
    grid = frequencies or FrequencyGrid()
    return Linearization(
        states,
        list(inputs),
        list(outputs),
        float(at.t),
        x,
        jac[:n, :n],
        jac[:n, n:],
        jac[n:, :n],
        jac[n:, n:],
        used,
        notes + found,
        grid,
    )


def _safe_notes(system, point, t, x, seeds, keys, names) -> tuple[np.ndarray | None, list[Diagnostic]]:
    """The piecewise notes of the exact pass even when its derivatives failed (values still hold)."""
    try:
        with np.errstate(all="ignore"):
            fw = _Forward(system, seeds, point.variables(t, x), names)
            fw.run()
        return None, _unique(fw.notes)
    except (ArithmeticError, ValueError):
        return None, []


def _check_point(at: OperatingPoint) -> None:
    t = at.t
    if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t) or t < 0:
        raise ModelError(
            [Diagnostic("bad-setting", f"at.t: must be a finite number of seconds, 0 or more, got {t!r}", field="at.t")]
        )


def _simulator(doc: ModelDocument, parameters: dict[str, float] | None) -> Callable[[float], Result]:
    def run(t: float) -> Result:
        return simulate(doc, parameters=parameters, t_end=t)

    return run


def _state_at(system: EquationSystem, result: Result) -> np.ndarray:
    return np.array([float(result.series[st.name][-1]) for st in system.states], dtype=float)


def _equilibrium(
    point: _Point, t: float, guess: np.ndarray, jac: Callable[[np.ndarray], np.ndarray]
) -> tuple[np.ndarray, list[Diagnostic]]:
    """The state where every rate is zero, the sources held at their value at ``t``."""

    def residual(x: np.ndarray) -> np.ndarray:
        checkpoint()
        return point.rates(t, x)

    with np.errstate(all="ignore"):
        try:
            sol = root(residual, guess, jac=jac, method="hybr", options={"maxfev": 200 * (len(guess) + 1)})
        except (ArithmeticError, ValueError, ModelError):
            sol = None
    a = jac(guess) if sol is None or not np.all(np.isfinite(sol.x)) else jac(sol.x)
    singular = _singular_states(a, point)
    rate_scale = 1e-9 * (1.0 + float(np.max(np.abs(point.rates(t, guess))))) if sol is not None else 0.0
    if sol is None or not np.all(np.isfinite(sol.x)) or np.max(np.abs(sol.fun)) > rate_scale:
        why = (
            f"A is singular along {', '.join(singular)} (a free body or a pure integrator): "
            "with its inputs held, it keeps moving"
            if singular
            else "the solver found no state where every rate is zero"
        )
        raise ModelError(
            [
                Diagnostic(
                    "no-equilibrium",
                    f"at: the model has no equilibrium with its sources held at their value at t = {t:g}: {why}",
                    field="at",
                    hint="linearise about the state at a time of a run instead (at: {t: ...})",
                )
            ]
        )
    notes = []
    if singular:
        notes.append(
            Diagnostic(
                "not-isolated",
                f"the equilibrium is not isolated: A is singular along {', '.join(singular)} "
                "(a free body or a pure integrator); those states keep their starting values",
                severity="warning",
            )
        )
    return np.asarray(sol.x, dtype=float), notes


def _singular_states(a: np.ndarray, point: _Point) -> list[str]:
    """The states in the null space of ``a`` (empty when it is regular)."""
    if a.size == 0 or not np.all(np.isfinite(a)):
        return []
    u, s, vt = np.linalg.svd(a)
    tol = max(a.shape) * np.finfo(float).eps * (s[0] if s.size and s[0] > 0 else 1.0)
    null = vt[s <= tol * 1e3]
    if not null.size:
        return []
    weight = np.max(np.abs(null), axis=0)
    return [st.name for st, w in zip(point.system.states, weight) if w > 1e-6]


# -- the numbers of A, B, C, D ----------------------------------------------------------------------


def _sorted(eig: np.ndarray) -> np.ndarray:
    return eig[np.lexsort((np.imag(eig), np.abs(eig)))] if eig.size else eig


def modes(spec: Spectrum, states: Sequence[str]) -> list[dict[str, Any]]:
    """One mode per real eigenvalue and per conjugate pair (Im >= 0), slowest first: natural
    frequency |lambda| (rad/s), damping ratio -Re/|lambda|, its shape (the eigenvector scaled so its
    largest entry is 1) and each state's participation (|v_k w_k|, summing to 1)."""
    w, v = spec.values, spec.vectors
    participation = np.abs(v * spec.left.T) if spec.left is not None else np.abs(v) ** 2
    out = []
    for i in np.lexsort((np.imag(w), np.abs(w))):
        checkpoint()
        lam = complex(w[i])
        if lam.imag < -1e-12 * max(1.0, abs(lam)):
            continue
        vec = v[:, i]
        top = vec[np.argmax(np.abs(vec))]
        vec = vec / top if top != 0 else vec
        share = participation[:, i]
        share = share / share.sum() if share.sum() > 0 else share
        wn = float(abs(lam))
        out.append(
            {
                "eigenvalue": [lam.real, lam.imag],
                "frequency": wn,
                "damped_frequency": abs(lam.imag),
                "damping": -lam.real / wn if wn > 0 else None,
                "shape": dict(zip(states, np.column_stack([np.real(vec), np.imag(vec)]).tolist())),
                "participation": dict(zip(states, share.tolist())),
            }
        )
    return out


def _nonzero(eig: np.ndarray) -> np.ndarray:
    """The eigenvalues that are not zero to rounding (a pure integrator's 1e-13 is zero)."""
    if not eig.size:
        return eig
    return eig[np.abs(eig) > ZERO_EIGENVALUE * max(1.0, float(np.max(np.abs(eig))))]


def time_scales(eig: np.ndarray) -> dict[str, float | None]:
    """The slowest and fastest time scales in seconds: 1/|Re| of a real eigenvalue, the period
    2 pi/|Im| of an oscillatory one (eigenvalue 0, a pure integrator, has none)."""
    scales = []
    for lam in _nonzero(eig):
        if abs(lam.imag) > 1e-9 * abs(lam):
            scales.append(2 * math.pi / abs(lam.imag))
        else:
            scales.append(1.0 / abs(lam.real))
    return {"slowest": float(max(scales)) if scales else None, "fastest": float(min(scales)) if scales else None}


def frequency_grid(grid: FrequencyGrid, eig: np.ndarray) -> np.ndarray:
    """The log grid of angular frequencies: as given, or a decade beyond the eigenvalues."""
    mags = np.abs(_nonzero(eig))
    low = float(mags.min()) / 10 if mags.size else 0.1
    high = float(mags.max()) * 10 if mags.size else 100.0
    start = grid.start if grid.start is not None else low
    stop = grid.stop if grid.stop is not None else max(high, start * 10)
    _check_grid(start, stop, grid.count)
    return np.logspace(math.log10(start), math.log10(stop), int(grid.count))


def _check_grid(start: float, stop: float, count: int) -> None:
    problems = []
    for name, v in (("start", start), ("stop", stop)):
        if not (math.isfinite(v) and v > 0):
            problems.append(
                _problem(
                    "bad-setting",
                    f"frequencies.{name}: must be a positive number of rad/s, got {v!r}",
                    f"frequencies.{name}",
                )
            )
    if not problems and stop <= start:
        problems.append(
            _problem("bad-setting", f"frequencies.stop ({stop:g}) must be above start ({start:g})", "frequencies.stop")
        )
    if not (isinstance(count, int) and 2 <= count <= MAX_FREQUENCIES):
        problems.append(
            _problem(
                "bad-setting",
                f"frequencies.count: must be a whole number from 2 to {MAX_FREQUENCIES}, got {count!r}",
                "frequencies.count",
            )
        )
    if problems:
        raise ModelError(problems)


def frequency_response(a, b, c, d, omega: np.ndarray, spec: Spectrum | None = None) -> np.ndarray:
    """G(j omega) = C (j omega I - A)^-1 B + D, shape (len(omega), outputs, inputs): through the
    eigenvectors when A is diagonalisable (O(n) a frequency), by a solve at each frequency otherwise."""
    spec = spec or spectrum(a)
    if spec.left is not None:
        cv, wb = c @ spec.vectors, spec.left @ b
        resolvent = 1.0 / (1j * omega[:, None] - spec.values[None, :])  # (f, n)
        return np.einsum("in,fn,nj->fij", cv, resolvent, wb) + d[None, :, :]
    n = a.shape[0]
    out = np.empty((len(omega), c.shape[0], b.shape[1]), dtype=complex)
    for k, om in enumerate(omega):
        checkpoint()
        out[k] = c @ np.linalg.solve(1j * om * np.eye(n) - a, b) + d
    return out


def _blind(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> bool:
    """True when the output never sees the input: every Markov parameter C A^k B (k < n) is zero
    to rounding (each A^k B scaled to length 1 so that none overflows)."""
    v = b[:, 0]
    scale = float(np.linalg.norm(c))
    for _ in range(a.shape[0]):
        size = float(np.linalg.norm(v))
        if size == 0 or not math.isfinite(size):
            return size == 0
        v = v / size
        if abs(float(c[0] @ v)) > 1e-12 * scale:
            return False
        v = a @ v
    return True


def zeros_and_gain(a, b, c, d) -> tuple[np.ndarray, float | None]:
    """The invariant zeros of one input/output pair (the finite generalised eigenvalues of the
    system matrix) and its gain k of G(s) = k prod(s - z) / prod(s - p) (the first non-zero
    Markov parameter; None when it overflows). A pair whose output does not see its input
    (G = 0) has no zeros and gain 0."""
    n = a.shape[0]
    if d[0, 0] == 0 and _blind(a, b, c):
        return np.zeros(0, dtype=complex), 0.0
    big = np.block([[a, b], [-c, -d]])
    mass = np.zeros((n + 1, n + 1))
    mass[:n, :n] = np.eye(n)
    with np.errstate(all="ignore"):
        gen = scipy.linalg.eigvals(big, mass)
    zeros = gen[np.isfinite(gen) & (np.abs(gen) < 1e12 * (1 + np.max(np.abs(a))))]
    if d[0, 0] != 0:
        return zeros, float(d[0, 0])
    markov = b
    with np.errstate(all="ignore"):
        for _ in range(n - len(zeros) - 1):
            markov = a @ markov
        gain = float((c @ markov)[0, 0])
    return zeros, gain if math.isfinite(gain) else None


def responses(lin: Linearization, omega: np.ndarray) -> list[dict[str, Any]]:
    """Per input/output pair: magnitude (absolute) and unwrapped phase (degrees) over ``omega``,
    poles, zeros and gain."""
    if not lin.inputs or not lin.outputs:
        return []
    g = frequency_response(lin.A, lin.B, lin.C, lin.D, omega, lin.spectrum)
    poles = [[float(p.real), float(p.imag)] for p in _sorted(lin.eigenvalues)]
    out = []
    for j, source in enumerate(lin.inputs):
        for i, series in enumerate(lin.outputs):
            checkpoint()
            h = g[:, i, j]
            zeros, gain = zeros_and_gain(lin.A, lin.B[:, j : j + 1], lin.C[i : i + 1, :], lin.D[i : i + 1, j : j + 1])
            out.append(
                {
                    "input": source,
                    "output": series,
                    "magnitude": np.abs(h).tolist(),
                    "phase": np.degrees(np.unwrap(np.angle(h))).tolist(),
                    "poles": poles,
                    "zeros": [[float(z.real), float(z.imag)] for z in _sorted(zeros)],
                    "gain": gain,
                }
            )
    return out
