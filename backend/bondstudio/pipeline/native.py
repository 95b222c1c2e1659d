"""The right-hand side compiled to machine code (numba), where it pays and where it can be.

The straight-line code of ``System.make`` and ``make_switched`` is printed once more, from
the same checked trees and slots, as a module of numba functions: ``rates(t, x, p, m, c)``
(the rates as a tuple; ``p`` the parameter values, ``m`` the held relations' modes, ``c[0]`` the
call count, incremented) and ``surfaces(t, x, p, m)``. Parameters and modes are arrays read at
every call, so a slider pull compiles nothing: the machine code is made once per topology (the
analysis cache keys by topology and keeps it with the compiled system) and kept on disk, keyed
by a hash of the printed source, so another process (a worker, the next server) loads it in
milliseconds instead of compiling it again (``BONDSTUDIO_NATIVE_CACHE``, default
``~/.cache/bondstudio/native``; no cache where that folder cannot be written).

LSODA stepped directly (``bondstudio.solving.lsoda``) calls ``rates`` itself with the arrays as
its extra arguments (``rhs.native``), so no Python runs between the routine and the laws; every
other caller goes through ``rhs(t, x)``, which checks the deadline and the array it is given
(numba reads a non-contiguous or integer array wrongly) as the Python code does. The stepping
loop still checks every relation after every step, with the compiled ``surfaces``.

The laws keep Python's semantics: a division by zero raises ZeroDivisionError, a domain error
(``sqrt(-1)``, ``log(0)``, ``sin(inf)``, ``(-1) ** 0.5``) ValueError and an overflow of ``exp``,
``sinh``, ``cosh`` or ``**`` OverflowError, as ``math`` does, so a run fails, or falls back to the
relations written as they are, exactly as with the Python code; ``min`` and ``max`` treat NaN as
Python's do.

What is not compiled runs as before, the Python code: a system with algebraic loops (Newton or
linear solves), measured columns, end stops, one large enough for the sparse form or for a long
compile (``MAX_ASSIGNMENTS``); a machine without numba; any failure to print, compile or load.
``ENABLED`` (``BONDSTUDIO_NATIVE_RHS=0``) turns it off. A topology is compiled on its third run
(``MIN_RUNS``: a slider being moved, not every edit), in a background thread (``BACKGROUND``),
the runs meanwhile using the Python code, so no run waits for the compile (about a second);
at most ``MAX_TOPOLOGIES`` per process, since numba never frees machine code. A result's stats say which ran
(``rhs``: ``native``, ``python`` or ``sparse``).
"""

from __future__ import annotations

import hashlib
import importlib.util
import math
import os
import re
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from bondstudio.core import expressions as ex
from bondstudio.pipeline.equations import EquationSystem


class System(Protocol):
    """What this module reads of a ``CompiledSystem`` (the compiler imports this module)."""

    system: EquationSystem

    @property
    def switching(self) -> Any: ...

    def native_source(self) -> str: ...


def _enabled_by_environment() -> bool:
    return os.environ.get("BONDSTUDIO_NATIVE_RHS", "1").strip().lower() not in ("0", "off", "false", "no")


#: Whether ``simulate`` may use the compiled right-hand side (``BONDSTUDIO_NATIVE_RHS=0``: never).
ENABLED = _enabled_by_environment()
#: Compile a topology's code in a background thread on its first use (False: at once, in the
#: caller: the tests and the benchmark).
BACKGROUND = True
#: A topology is compiled on its ``MIN_RUNS``-th run (a slider being moved), not on its first:
#: an edit makes a new topology, and most are run once or twice before the next.
MIN_RUNS = 3
#: Topologies compiled in one process at most: numba never frees machine code (about 6.5 MB of
#: memory each, measured on a small model, kept when the analysis cache lets the system go).
MAX_TOPOLOGIES = 32
#: Whether ``quiet`` (a step's flip test and output notes, for the stepping loop through scipy's
#: binding) is compiled with the rest. ``bondstudio.solving.lsoda`` turns it off where LSODA is
#: stepped from C, which tests and notes steps itself: ``quiet`` is then compiled only if used
#: (about half a second of LLVM less per topology).
EAGER_QUIET = True
#: Systems of more assignments than this keep the Python code (LLVM's time grows faster than
#: the code: minutes for thousands of lines; such systems mostly take the sparse form anyway).
MAX_ASSIGNMENTS = 1500

#: The helpers the printed code calls, with Python's ``math`` semantics (errors raised, not NaN).
_HELPERS = """
import math
from numba import carray, cfunc, njit, types

_INF = math.inf
_NAN = math.nan
_D = types.CPointer(types.float64)
# the C entry points (bondstudio.solving.clsoda): rates_c(t, x, dx/dt, p, m, calls, failed) and
# flipped_c(t, x, p, m), called through pointers by the loop that steps LSODA from C
_RATES_C = types.void(types.float64, _D, _D, _D, _D, types.CPointer(types.int64), types.CPointer(types.int32))
_FLIPPED_C = types.int32(types.float64, _D, _D, _D)


@njit(cache=_CACHE)
def _fn_sin(x):
    if math.isinf(x):
        raise ValueError("math domain error")
    return math.sin(x)


@njit(cache=_CACHE)
def _fn_cos(x):
    if math.isinf(x):
        raise ValueError("math domain error")
    return math.cos(x)


@njit(cache=_CACHE)
def _fn_tan(x):
    if math.isinf(x):
        raise ValueError("math domain error")
    return math.tan(x)


@njit(cache=_CACHE)
def _fn_asin(x):
    if abs(x) > 1.0:
        raise ValueError("math domain error")
    return math.asin(x)


@njit(cache=_CACHE)
def _fn_acos(x):
    if abs(x) > 1.0:
        raise ValueError("math domain error")
    return math.acos(x)


@njit(cache=_CACHE)
def _fn_atan(x):
    return math.atan(x)


@njit(cache=_CACHE)
def _fn_atan2(y, x):
    return math.atan2(y, x)


@njit(cache=_CACHE)
def _ranged(r, x):
    if math.isinf(r) and math.isfinite(x):
        raise OverflowError("math range error")
    return r


@njit(cache=_CACHE)
def _fn_sinh(x):
    return _ranged(math.sinh(x), x)


@njit(cache=_CACHE)
def _fn_cosh(x):
    return _ranged(math.cosh(x), x)


@njit(cache=_CACHE)
def _fn_tanh(x):
    return math.tanh(x)


@njit(cache=_CACHE)
def _fn_exp(x):
    return _ranged(math.exp(x), x)


@njit(cache=_CACHE)
def _fn_log(x):
    if x <= 0.0:
        raise ValueError("math domain error")
    return math.log(x)


@njit(cache=_CACHE)
def _fn_log10(x):
    if x <= 0.0:
        raise ValueError("math domain error")
    return math.log10(x)


@njit(cache=_CACHE)
def _fn_sqrt(x):
    if x < 0.0:
        raise ValueError("math domain error")
    return math.sqrt(x)


@njit(cache=_CACHE)
def _fn_pow(x, y):
    r = math.pow(x, y)
    if math.isfinite(x) and math.isfinite(y):
        if math.isnan(r):
            raise ValueError("math domain error")
        if math.isinf(r):
            if x == 0.0:
                raise ValueError("math domain error")
            raise OverflowError("math range error")
    return r


@njit(cache=_CACHE)
def _fn_abs(x):
    return abs(x)


@njit(cache=_CACHE)
def _fn_sign(x):
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


@njit(cache=_CACHE)
def _fn_min(*a):
    r = a[0]
    for i in range(1, len(a)):
        if a[i] < r:
            r = a[i]
    return r


@njit(cache=_CACHE)
def _fn_max(*a):
    r = a[0]
    for i in range(1, len(a)):
        if a[i] > r:
            r = a[i]
    return r


@njit(cache=_CACHE)
def _fn_step(x):
    return 1.0 if x >= 0.0 else 0.0


@njit(cache=_CACHE)
def _fn_ramp(x):
    return x if x > 0.0 else 0.0


@njit(cache=_CACHE)
def _fn_pulse(x, w):
    return 1.0 if 0.0 <= x < w else 0.0


@njit(cache=_CACHE)
def _fn_clip(x, lo, hi):
    return lo if x < lo else (hi if x > hi else x)


@njit(cache=_CACHE)
def _fn_where(c, a, b):
    return a if c else b


@njit(cache=_CACHE)
def _note(t, rwork, iwork, times, store, book):
    # a quiet step's output bookkeeping (bondstudio.solving.lsoda.Outputs): book holds the output
    # times reached, the rows of store used and the time reached; a step that passed output times
    # keeps its Nordsieck history (rwork's head) in the next row of store, with its time, the span
    # of output times and the orders used and to be used (iwork[13], iwork[14])
    book[2] = t
    reached = int(book[0])
    m = times.shape[0]
    if reached >= m or times[reached] > t:
        return 1
    row = int(book[1])
    if row >= store.shape[0]:
        return 2
    stop = reached + 1  # (bisect_right: the times before reached are passed already)
    while stop < m and times[stop] <= t:
        stop += 1
    store[row, 0] = t
    store[row, 1] = reached
    store[row, 2] = stop
    store[row, 3] = iwork[13]
    store[row, 4] = iwork[14]
    for i in range(store.shape[1] - 5):
        store[row, 5 + i] = rwork[i]
    book[0] = stop
    book[1] = row + 1
    return 1
"""

#: The function names the helpers define (every ``_fn_`` name the printer may emit must be one).
_FUNCTIONS = frozenset(set(ex.FUNCTIONS) | {"pow"})


class NotCompilable(Exception):
    """The system has something the native code does not do (the Python code runs instead)."""


class Modes(list):
    """The held relations' modes, as ``make_switched`` takes them (a list the stepping loop
    flips), mirrored in an array that the native code reads: every assignment, of an entry or a
    slice, goes to both (no other way of changing the list is used on modes)."""

    def __init__(self, values: Sequence[float]):
        super().__init__(float(v) for v in values)
        self.array = np.array(self, dtype=float)

    def __setitem__(self, index: Any, value: Any) -> None:
        super().__setitem__(index, value)
        self.array[index] = list.__getitem__(self, index)


@dataclass
class Native:
    """The machine code of one compiled system: its entry points (numba's compiled wrappers,
    called without numba's type dispatch) and what compiling it took."""

    rates: Callable[..., tuple[float, ...]]
    surfaces: Callable[..., tuple[float, ...]] | None
    flipped: Callable[..., bool] | None
    #: ``quiet(t, x, p, m, rwork, iwork, times, store, book)``: the flip test and the output
    #: bookkeeping of a step, in one call (``bondstudio.solving.lsoda.DirectLSODA.steps_noting``)
    quiet: Callable[..., int]
    #: The C entry points (numba cfuncs; ``.address`` is what the C loop calls) of the rates and,
    #: with held relations, of the flip test (``bondstudio.solving.clsoda``)
    rates_c: Any
    flipped_c: Any | None
    n_states: int
    n_relations: int
    #: Seconds spent printing, compiling (or loading from the disk cache) and first calling it.
    seconds: float
    #: Whether it was loaded from the disk cache (no LLVM compile).
    cached: bool
    source: str

    def make(
        self,
        parameters: tuple[float, ...],
        clock: Callable[[], float],
        deadline: Any,
        modes: Modes | None,
        exceeded: type[Exception],
    ) -> tuple[Callable[..., Any], Callable[..., Any] | None]:
        """``(rhs, surfaces)`` bound to the parameter values and ``modes`` (None: a system without
        held relations, or its plain code), as ``make_switched``'s are; ``rhs`` raises
        ``exceeded`` past the deadline."""
        p = np.array(parameters, dtype=float)
        m = modes.array if modes is not None else np.zeros(max(self.n_relations, 1))
        calls = np.zeros(1, dtype=np.int64)
        rates, n = self.rates, self.n_states
        shape = (n,)
        f64 = np.dtype(float)

        def state(x: Any) -> np.ndarray:
            # (numba's wrapper reads any array as contiguous float64 of the right size: make it one)
            if type(x) is not np.ndarray or x.dtype != f64 or x.shape != shape or not x.flags.c_contiguous:
                x = np.ascontiguousarray(x, dtype=float)
                if x.shape != shape:
                    raise ValueError(f"a state of {n} values was expected, got shape {x.shape}")
            return x

        def rhs(t: float, x: Any) -> tuple[float, ...]:
            if clock() > deadline:
                raise exceeded()
            return rates(float(t), state(x), p, m, calls)

        rhs.calls = calls  # pyright: ignore[reportFunctionMemberAccess]
        rhs.form = "native"  # pyright: ignore[reportFunctionMemberAccess] (what a result's stats say ran)
        #: what LSODA stepped directly calls instead of ``rhs``: (function, its extra arguments,
        #: the deadline check it makes after every step in place of the one in ``rhs``)
        # (no deadline, no cancel flag: nothing to check after each step)
        over = None if isinstance(deadline, float) and deadline == math.inf else lambda: clock() > deadline
        rhs.native = (rates, (p, m, calls), over)  # pyright: ignore[reportFunctionMemberAccess]
        #: the stepping loop's test of a step and its output bookkeeping, as ``(function, p, m)``
        rhs.quiet = (self.quiet, p, m)  # pyright: ignore[reportFunctionMemberAccess]
        #: what LSODA stepped from C calls (``bondstudio.solving.clsoda``): the addresses of the
        #: rates and of the flip test (0: none, no held relations to test), their arrays and the
        #: arrays' addresses
        flips = self.flipped_c.address if self.flipped_c is not None and modes is not None else 0
        arrays = (p.ctypes.data, m.ctypes.data, calls.ctypes.data)
        rhs.native_c = (self.rates_c.address, flips, p, m, calls, arrays)  # pyright: ignore[reportFunctionMemberAccess]
        if self.surfaces is None or self.flipped is None or modes is None:
            return rhs, None
        surface_code = self.surfaces

        def surfaces(t: float, x: Any) -> tuple[float, ...]:
            return surface_code(float(t), state(x), p, m)

        #: whether any held relation's truth is not its mode, as ``(function, its extra arguments)``
        #: called with ``(t, x)`` first (x: an array as the routine gives it)
        surfaces.flipped = (self.flipped, (p, m))  # pyright: ignore[reportFunctionMemberAccess]

        return rhs, surfaces


def available() -> bool:
    """Whether numba can be imported here (a machine without it runs the Python code)."""
    return _numba() is not None


_NUMBA: list[Any] = []


def _numba() -> Any:
    if not _NUMBA:
        try:
            import numba  # noqa: PLC0415 (optional, and about 0.5 s to import: only when used)

            _NUMBA.append(numba)
        except Exception:  # noqa: BLE001 (any failure to import it: no native code)
            _NUMBA.append(None)
    return _NUMBA[0]


def module_text(
    rates: list[str],
    surfaces: list[str] | None = None,
    flipped: list[str] | None = None,
    sizes: tuple[int, int, int] = (0, 0, 0),
) -> str:
    """The module of a system's native code: the helpers, ``rates``, (for a system with held
    relations) ``surfaces``, and ``quiet``, the test of a step with its output bookkeeping, which
    holds ``flipped`` (whether any held relation's truth is not its mode, ``Held.any_flipped``);
    each given as the lines of its body (reading ``_x``, ``_p``, ``_m``, printed by the compiler
    from the checked trees) ending in its return. Then the C entry points of the loop that steps
    LSODA from C (``bondstudio.solving.clsoda``): ``rates_c`` and (with held relations)
    ``flipped_c``, for ``sizes`` (states, parameters, modes) values in their arrays. Raises
    NotCompilable for a function the helpers do not have."""
    lines = [_HELPERS.replace("_CACHE", "CACHE"), "", "@njit(cache=CACHE)", "def rates(t, _x, _p, _m, _c):"]
    lines += ["    _c[0] += 1", *rates]
    quiet = ["    return _note(t, rwork, iwork, times, store, book)"]
    n, n_p, n_m = sizes
    arrays = [
        f"    _x = carray(x_, ({n},))",
        f"    _p = carray(p_, ({n_p},))",
        f"    _m = carray(m_, ({max(n_m, 1)},))",
    ]
    # a law that fails cannot raise through C: the entry says so, and the loop leaves the routine
    c_entries = ["", "", "@cfunc(_RATES_C, cache=CACHE)", "def rates_c(t, x_, dx_, p_, m_, c_, failed_):", *arrays]
    c_entries += ["    _c = carray(c_, (1,))", "    try:", "        _r = rates(t, _x, _p, _m, _c)"]
    c_entries += ["    except Exception:", "        failed_[0] = 1", "        return"]
    c_entries += [f"    dx_[{i}] = _r[{i}]" for i in range(n)]
    if surfaces is not None and flipped is not None:
        lines += ["", "", "@njit(cache=CACHE)", "def surfaces(t, _x, _p, _m):", *surfaces]
        # (the flip test printed once, in quiet: a function calling another compiles the other's
        # code again inside it, which doubled the compile; ``flipped`` is quiet with nothing to note)
        *body, last = flipped
        if not last.startswith("    return "):
            raise NotCompilable("the flip test does not end in its return")
        test = last.removeprefix("    return ")
        quiet = [*body, f"    if {test}:", "        return 0", *quiet]
        # (flipped_c holds it once more: the C loop's test, 1 flipped, 0 quiet, -1 failed)
        c_entries += ["", "", "@cfunc(_FLIPPED_C, cache=CACHE)", "def flipped_c(t, x_, p_, m_):", *arrays, "    try:"]
        c_entries += [f"    {line}" for line in body]
        c_entries += [f"        if {test}:", "            return 1", "    except Exception:", "        return -1"]
        c_entries += ["    return 0"]
    # a step the stepping loop has nothing to do at but note (bondstudio.solving.lsoda.steps_noting):
    # 1 when no held relation flipped (its output times noted), 0 when one did, 2 when the store is full
    lines += ["", "", "@njit(cache=CACHE)", "def quiet(t, _x, _p, _m, rwork, iwork, times, store, book):", *quiet]
    lines += c_entries
    text = "\n".join(lines) + "\n"
    for name in set(re.findall(r"\b_fn_(\w+)\(", text)):
        if name not in _FUNCTIONS:
            raise NotCompilable(f"function {name} has no native form")
    return text.replace("_float('inf')", "_INF").replace("_float('-inf')", "(-_INF)").replace("_float('nan')", "_NAN")


# --- compiling and the disk cache --------------------------------------------------------------

_LOCK = threading.Lock()
_POOL: list[ThreadPoolExecutor] = []
_ATTRIBUTE = "_native"  # (where a compiled system keeps its Native, its Future or its failure)
_RUNS = "_native_runs"  # (and how many times it was asked for before its compile)
_MADE: list[None] = []  # (one entry per topology whose compile was started in this process)


def _cache_dir() -> Path | None:
    """The folder of the disk cache, made if need be; None where it cannot be written."""
    given = os.environ.get("BONDSTUDIO_NATIVE_CACHE")
    if given is not None and given.strip() in ("", "0", "off"):
        return None
    if given:
        folder = Path(given)
    else:
        home = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
        folder = Path(home) / "bondstudio" / "native"
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".probe-{os.getpid()}-{threading.get_ident()}"
        probe.write_text("")
        probe.unlink()
    except OSError:
        return None
    return folder


def build(compiled: System) -> Native:
    """Print, compile (or load from the disk cache) and check the native code of a compiled
    system, in the caller (raises NotCompilable, or whatever compiling raised)."""
    start = time.perf_counter()
    numba = _numba()
    if numba is None:
        raise NotCompilable("numba is not installed")
    text = compiled.native_source()
    digest = hashlib.sha256(f"numba {numba.__version__}\n{text}".encode()).hexdigest()[:24]
    folder = _cache_dir()
    name = f"bondstudio_native_{digest}"
    cached = False
    if folder is not None:
        path = folder / f"{name}.py"
        file_text = f"CACHE = True\n{text}"
        same = path.exists() and path.read_text() == file_text
        cached = same and any(folder.glob(f"**/{name}*.nbi"))  # (numba's index of its cached code)
        if not same:
            fd, temp = tempfile.mkstemp(dir=folder, suffix=".tmp")
            with os.fdopen(fd, "w") as f:
                f.write(file_text)
            os.replace(temp, path)  # (whole, or not at all: another process may be reading it)
        spec = importlib.util.spec_from_file_location(name, path)
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module  # (numba's disk cache finds the module by its name while loading)
        try:
            spec.loader.exec_module(module)  # (printed from checked trees, as the Python code)
            entries = _entries(vars(module), compiled, module)
        finally:  # (not kept there: a module per topology would never be freed)
            sys.modules.pop(name, None)
    else:
        namespace: dict[str, Any] = {"CACHE": False, "__name__": name}
        exec(compile(text, f"<{name}>", "exec"), namespace)  # source printed from checked trees
        entries = _entries(namespace, compiled)
    n, k = len(compiled.system.states), len(compiled.switching.relations) if compiled.switching else 0
    return Native(*entries, n, k, time.perf_counter() - start, cached, text)


def _entries(namespace: dict[str, Any], compiled: System, module: Any = None) -> tuple[Any, Any, Any, Any, Any, Any]:
    """``rates``, ``surfaces``, ``flipped`` and ``quiet`` of the module, compiled (or loaded) for
    the arrays the stepping loop gives them (``quiet``: LSODA's work arrays, float64 and int32,
    the output times, the store and its book, every one C-contiguous), then the C entry points
    ``rates_c`` and ``flipped_c`` (compiled, or loaded, when the module ran)."""
    n, k = len(compiled.system.states), len(compiled.switching.relations) if compiled.switching else 0
    x = np.zeros(n)
    p = np.zeros(len(compiled.system.parameters))
    m = np.zeros(max(k, 1))
    calls = np.zeros(1, dtype=np.int64)
    rates = _entry(namespace["rates"], (0.0, x, p, m, calls))
    work = (np.zeros(1), np.zeros(1, dtype=np.int32), np.zeros(1), np.zeros((1, 1)), np.zeros(3))
    types = (0.0, x, p, m, *work)
    quiet = _entry(namespace["quiet"], types) if EAGER_QUIET else _Lazy(namespace["quiet"], types, module)
    rates_c, flipped_c = namespace["rates_c"], namespace.get("flipped_c")
    if not k:
        return rates, None, None, quiet, rates_c, None
    return rates, _entry(namespace["surfaces"], (0.0, x, p, m)), _flip_test(quiet), quiet, rates_c, flipped_c


class _Lazy:
    """A numba function's compiled wrapper, compiled (or loaded from the disk cache, its module
    put back in ``sys.modules`` meanwhile, where numba looks for it) on its first call."""

    def __init__(self, function: Any, args: tuple[Any, ...], module: Any) -> None:
        self._function, self._args, self._module, self._entry = function, args, module, None
        self._lock = threading.Lock()

    def __call__(self, *args: Any) -> Any:
        entry = self._entry
        if entry is None:
            with self._lock:
                if self._entry is None:
                    name = getattr(self._module, "__name__", None)
                    if name is not None:
                        sys.modules[name] = self._module
                    try:
                        self._entry = _entry(self._function, self._args)
                    finally:
                        if name is not None:
                            sys.modules.pop(name, None)
                entry = self._entry
        return entry(*args)


def _flip_test(quiet: Callable[..., int]) -> Callable[..., bool]:
    """``flipped(t, x, p, m)``: whether any held relation's truth is not its mode, by ``quiet``
    with no output time to note (the loop's Python ``quiet`` calls it: interval mode, or
    ``NATIVE_NOTING`` off)."""
    rwork, iwork, times, store = np.zeros(1), np.zeros(1, dtype=np.int32), np.zeros(0), np.zeros((1, 1))

    def flipped(t: float, x: np.ndarray, p: np.ndarray, m: np.ndarray) -> bool:
        return not quiet(t, x, p, m, rwork, iwork, times, store, np.zeros(3))

    return flipped


def _entry(function: Any, args: tuple[Any, ...]) -> Callable[..., Any]:
    """The compiled wrapper of a numba function for these argument types (compiled, or loaded,
    here): called without numba's dispatch on types, a third of a call's cost."""
    return function.compile(tuple(function.typeof_pyval(a) for a in args))  # (numba gives its entry point)


def get(compiled: System) -> Native | None:
    """The native code of a compiled system when it is ready; on its ``MIN_RUNS``-th use it is
    compiled (in a background thread with ``BACKGROUND``, at once otherwise). None: not yet, not
    ready, not compilable, or turned off."""
    if not ENABLED:
        return None
    state = getattr(compiled, _ATTRIBUTE, None)
    if isinstance(state, Native):
        return state
    if state is not None:
        if isinstance(state, Future) and state.done():
            return _settle(compiled, state)
        return None  # (being compiled, or not compilable)
    with _LOCK:
        if getattr(compiled, _ATTRIBUTE, None) is not None:
            return get(compiled)
        runs = getattr(compiled, _RUNS, 0) + 1
        setattr(compiled, _RUNS, runs)
        if runs < MIN_RUNS:
            return None
        if len(_MADE) >= MAX_TOPOLOGIES:
            setattr(compiled, _ATTRIBUTE, Failed(f"{MAX_TOPOLOGIES} topologies compiled in this process already"))
            return None
        _MADE.append(None)
        if not BACKGROUND:
            setattr(compiled, _ATTRIBUTE, _attempt(compiled))
            return get(compiled)
        if not _POOL:
            _POOL.append(ThreadPoolExecutor(1, thread_name_prefix="bondstudio-native"))
        setattr(compiled, _ATTRIBUTE, _POOL[0].submit(_attempt, compiled))
    return None


def _settle(compiled: System, future: Future) -> Native | None:
    result = future.result()
    setattr(compiled, _ATTRIBUTE, result)
    return result if isinstance(result, Native) else None


class Failed:
    """Why a system has no native code (kept so it is not tried again)."""

    def __init__(self, reason: str):
        self.reason = reason

    def __repr__(self) -> str:
        return f"Failed({self.reason!r})"


def _attempt(compiled: System) -> Native | Failed:
    try:
        return build(compiled)
    except NotCompilable as exc:
        return Failed(str(exc))
    except Exception as exc:  # noqa: BLE001 (any failure to compile: the Python code runs)
        print(f"bondstudio: native right-hand side not compiled: {exc!r}", file=sys.stderr)
        return Failed(f"{type(exc).__name__}: {exc}")


def start(compiled: System) -> Native | None:
    """``get``, with the compile started now whatever ``MIN_RUNS`` (for callers that know many runs
    of this topology follow, a study's batch): the native code when it is ready, else None."""
    if getattr(compiled, _ATTRIBUTE, None) is None:
        setattr(compiled, _RUNS, max(getattr(compiled, _RUNS, 0), MIN_RUNS - 1))
    return get(compiled)


def wait(compiled: System, timeout: float | None = None) -> Native | None:
    """The native code of a compiled system, compiled now if it was not (whatever ``MIN_RUNS``),
    waiting for its compile if one is under way."""
    start(compiled)
    state = getattr(compiled, _ATTRIBUTE, None)
    if isinstance(state, Future):
        state.result(timeout)
        return _settle(compiled, state)
    return state if isinstance(state, Native) else None


def reason(compiled: System) -> str | None:
    """Why a compiled system has no native code (None: it has, it is being compiled, or it was
    never asked for)."""
    state = getattr(compiled, _ATTRIBUTE, None)
    return state.reason if isinstance(state, Failed) else None


__all__ = [
    "BACKGROUND",
    "ENABLED",
    "MAX_ASSIGNMENTS",
    "MAX_TOPOLOGIES",
    "MIN_RUNS",
    "Modes",
    "Native",
    "NotCompilable",
    "available",
    "build",
    "get",
    "start",
    "wait",
]
