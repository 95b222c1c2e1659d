"""LSODA stepped directly: scipy's compiled LSODA routine called one step at a time, without the
``OdeSolver`` wrappers around it.

scipy's :class:`scipy.integrate.LSODA` takes each step through three layers of Python
(``OdeSolver.step``, ``ode.run``, a wrapper of the right-hand side that counts and converts every
call) and builds a new dense-output object for every output time it fills. On the string tube
(2 s, rtol 1e-8, about 600 steps and 1,500 right-hand-side calls) those layers cost more than the
model's own laws. :class:`DirectLSODA` has the same shape (``step()``, ``t``, ``t_old``, ``y``,
``status``, ``dense_output()``, ``nfev``, ``njev``, ``nlu``), so the stepping loop of
:mod:`bondstudio.solving.events` drives it exactly as it drives every other integrator: one
step per ``step()``, its surfaces checked after each, nothing stepped over. It calls the same
routine with the same work arrays and options as scipy's class (``itask`` 5: one step, never past
``t_bound``), so it takes the very same steps; only the Python around them is gone. Its dense
output reads the Nordsieck history the routine leaves in its work array, as scipy's does.

The routine is a private name of scipy (``scipy.integrate._odepack.lsoda``, what
``scipy.integrate.ode('lsoda')`` and ``LSODA`` call); :data:`AVAILABLE` is False when this
scipy does not have it in the shape used here, and the registry then keeps scipy's class.

A Jacobian ``jac(t, x)`` (a dense n x n array) may be given: LSODA then uses it instead of
finite differences (``jt`` 1).

With the native right-hand side (``bondstudio.pipeline.native``), :meth:`DirectLSODA.steps_noting`
has its compiled ``quiet`` test each step (the held relations' flips) and note the output times
it passed (the step's Nordsieck history kept in a row of :class:`Outputs`' preallocated store), in
one call of machine code: between two steps only the routine's call and the deadline check are
Python. The output times are evaluated when the run ends, as before, so the digits are the same.
"""

from __future__ import annotations

import ctypes
import sys
import sysconfig
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.integrate import LSODA, DenseOutput, OdeSolver

from bondstudio.pipeline import native
from bondstudio.pipeline.compiler import TimeBudgetExceeded
from bondstudio.solving import clsoda

# (the C loop tests and notes the steps itself: the native code's own test is compiled if used)
native.EAGER_QUIET = not clsoda.AVAILABLE

try:  # (the compiled routine behind scipy's LSODA; private, so checked below before use)
    from scipy.integrate._odepack import lsoda as _lsoda  # pyright: ignore[reportMissingImports]
except ImportError:  # pragma: no cover (another scipy)
    _lsoda = None

_EPS = float(np.finfo(float).eps)
#: LSODA's method orders at most (Adams, BDF), as scipy's ``ode('lsoda')`` sets them.
_MAX_ORDER_ADAMS, _MAX_ORDER_BDF = 12, 5
#: Positions in the work arrays (ODEPACK's RWORK/IWORK, 0-based): step size used last and to be
#: tried next, the order used last and to be tried next, counts of f and Jacobian evaluations.
_H_USED, _H_NEXT, _ORDER_USED, _ORDER_NEXT, _NFE, _NJE = 10, 11, 13, 14, 11, 12
#: Columns of the Nordsieck history at most (order 12 and below): what an output time needs.
_HISTORY_COLUMNS = _MAX_ORDER_ADAMS + 1
#: The routine's current time (RWORK(13), TCUR: the end of its last step).
_T_CURRENT = 12
_MESSAGES = {
    -1: "excess work done on this call",
    -2: "excess accuracy requested (tolerances too small)",
    -3: "illegal input detected",
    -4: "repeated error test failures",
    -5: "repeated convergence failures (perhaps a bad Jacobian or tolerances)",
    -6: "an error weight became zero (a state's absolute tolerance is 0 and the state 0)",
    -7: "internal workspace insufficient",
}


class DirectLSODA(OdeSolver):
    """LSODA stepping ``dx/dt = fun(t, x)`` from ``(t0, y0)`` towards ``t_bound`` (never past it),
    one step per :meth:`step`; the arguments are scipy's ``LSODA``'s."""

    def __init__(
        self,
        fun: Callable[[float, np.ndarray], Any],
        t0: float,
        y0: np.ndarray,
        t_bound: float,
        first_step: float | None = None,
        min_step: float = 0.0,
        max_step: float = np.inf,
        rtol: float = 1e-3,
        atol: float | np.ndarray = 1e-6,
        jac: Callable[[float, np.ndarray], Any] | None = None,
        **_ignored: Any,
    ):
        # (no OdeSolver.__init__: it wraps ``fun`` in a counting, converting layer, the cost this
        # class exists to leave out; the attributes the loop reads are set here)
        if _lsoda is None:  # pragma: no cover
            raise RuntimeError("this scipy has no compiled LSODA routine to call directly")
        y = np.array(y0, dtype=float)
        n = y.size
        self.n, self.t, self.t_old, self.t_bound, self.direction = n, float(t0), None, float(t_bound), 1.0
        if self.t_bound < self.t:
            raise ValueError("DirectLSODA integrates forwards only")
        self.fun, self.y, self.status, self.vectorized = fun, y.copy(), "running", False
        if max_step <= 0:
            raise ValueError("`max_step` must be positive.")
        # a native right-hand side (``bondstudio.pipeline.native``) is called by the routine itself,
        # with its arrays as the extra arguments, and its deadline checked after every step
        native = getattr(fun, "native", None)
        self._fun, self._args, self._over = native if native is not None else (fun, (), None)
        self._jac = jac if jac is None or native is None else _dropping_arguments(jac)
        self.rtol = max(float(rtol), 100 * _EPS)  # (scipy's own floor)
        self.atol = float(atol) if isinstance(atol, (int, float)) else np.asarray(atol, dtype=float)
        self._jt = 1 if jac is not None else 2  # a given full Jacobian, or finite differences
        size = max(20 + (_MAX_ORDER_ADAMS + 4) * n, 22 + (_MAX_ORDER_BDF + 4) * n + n * n)
        # the work arrays and the routine's own state between calls (its common block, packed),
        # each kind in one block, then room for the C loop's own values (``_CLoop``): it reads
        # every array's address, a microsecond each, at every solver (one per switch)
        self._reals = np.zeros(size + 240 + _CLoop.reals(n))
        self._whole = np.zeros(20 + n + 48 + _CLoop.INTS, dtype=np.int32)
        self._rwork = rwork = self._reals[:size]
        rwork[0] = self.t_bound  # tcrit: itask 5 never steps past it
        rwork[4] = 0.0 if first_step is None else float(first_step)  # (0: LSODA chooses)
        rwork[5] = 0.0 if not np.isfinite(max_step) else float(max_step)  # (0: no limit)
        rwork[6] = float(min_step)
        self._iwork = iwork = self._whole[: 20 + n]
        iwork[5] = 500  # steps per call at most (one is taken per call)
        iwork[7], iwork[8] = _MAX_ORDER_ADAMS, _MAX_ORDER_BDF
        self._doubles = self._reals[size : size + 240]
        self._ints = self._whole[20 + n : 20 + n + 48]
        self._x = y  # (the array the routine advances in place)
        self._istate = 1  # (1: the first call; 2 after it)
        self._saved: tuple[np.ndarray, ...] | None = None  # (interval(): the arrays as before its call)
        self.njev = self.nlu = 0
        # the native code's C entry points: its steps_noting then runs in the C loop
        entries = getattr(fun, "native_c", None)
        self._c = _CLoop(self, entries, jac) if entries is not None and COMPILED and clsoda.AVAILABLE else None

    @property
    def nfev(self) -> int:  # pyright: ignore[reportIncompatibleVariableOverride]
        """Right-hand-side calls so far (the routine's count, its finite-difference Jacobians'
        calls included)."""
        return int(self._iwork[_NFE])

    @nfev.setter
    def nfev(self, value: int) -> None:  # (OdeSolver declares it an attribute)
        pass

    def step(self) -> str | None:
        """One step (``itask`` 5: not past ``t_bound``); a message when it failed."""
        if self.status != "running":
            raise RuntimeError("Attempt to step on a failed or finished solver.")
        t = self.t
        if t == self.t_bound:
            self.t_old, self.status = t, "finished"
            return None
        rwork, iwork = self._rwork, self._iwork
        held_r, held_i = _held(rwork), _held(iwork)
        try:
            x, t_new, istate = _lsoda(  # pyright: ignore[reportOptionalCall]
                self._fun,
                self._x,
                t,
                self.t_bound,
                self.rtol,
                self.atol,
                5,
                self._istate,
                rwork,
                iwork,
                self._jac,
                self._jt,
                self._args,
                1,
                (),
                self._doubles,
                self._ints,
            )
        finally:  # (raised: nothing kept)
            _release(rwork, held_r, 1)
            _release(iwork, held_i, 1)
        if self._over is not None and self._over():
            raise TimeBudgetExceeded()
        if istate < 0:
            self.status = "failed"
            return f"LSODA: {_MESSAGES.get(int(istate), f'istate {int(istate)}')}"
        self._istate = 2
        self._x = x
        self.t_old, self.t = t, float(t_new)
        self.y = x.copy()  # (the routine advances its array in place)
        self.njev = self.nlu = int(self._iwork[_NJE])
        if self.t >= self.t_bound:
            self.status = "finished"
        return None

    def steps_while(self, quiet: Callable[[float, np.ndarray], bool]) -> str | None:
        """Steps, one after another, as long as ``quiet(t, x)`` says the stepping loop has nothing
        to do at the step just taken (no relation flipped; it notes the output times the step
        passed itself): the loop sees only the step it must look at, the last one, or a failure
        (its message), exactly as after as many calls of :meth:`step`. (:meth:`step` written
        out, its attributes set once at the end: this loop is most of a run's Python.)"""
        if self.status != "running" or self.t == self.t_bound:
            return self.step()
        routine, fun, jac, jt, rtol, atol = _lsoda, self._fun, self._jac, self._jt, self.rtol, self.atol
        rwork, iwork, doubles, ints, args, over = (
            self._rwork,
            self._iwork,
            self._doubles,
            self._ints,
            self._args,
            self._over,
        )
        t_bound, x, t, istate = self.t_bound, self._x, self.t, self._istate
        t_old = t
        held_r, held_i, calls = _held(rwork), _held(iwork), 0
        try:
            while True:
                x, t_new, istate = routine(  # pyright: ignore[reportOptionalCall]
                    fun, x, t, t_bound, rtol, atol, 5, istate, rwork, iwork, jac, jt, args, 1, (), doubles, ints
                )
                calls += 1
                if over is not None and over():
                    raise TimeBudgetExceeded()
                if istate < 0:
                    self.status = "failed"
                    return f"LSODA: {_MESSAGES.get(int(istate), f'istate {int(istate)}')}"
                istate, t_old, t = 2, t, float(t_new)
                if t >= t_bound:
                    self.status = "finished"
                    return None
                if not quiet(t, x):
                    return None
        finally:
            self._istate, self._x, self.t_old, self.t = istate, x, t_old, t
            self.y = x.copy()
            self.njev = self.nlu = int(iwork[_NJE])
            _release(rwork, held_r, calls)
            _release(iwork, held_i, calls)

    def steps_noting(
        self, quiet: Callable[..., int], p: np.ndarray, m: np.ndarray, times: np.ndarray, outputs: Outputs
    ) -> str | None:
        """:meth:`steps_while` with the native code's test of a step (``bondstudio.pipeline.native``:
        ``quiet(t, x, p, m, rwork, iwork, times, store, book)``, the held relations' flip test and
        the output bookkeeping of :class:`Outputs` in one call of machine code): the same steps,
        the loop seeing the same last one, with no Python between them but the routine's call and
        the deadline check. ``times`` (the output times) and ``outputs``' arrays are C-contiguous
        float64, as the code was compiled for."""
        if self.status != "running" or self.t == self.t_bound:
            return self.step()
        if self._c is not None:
            return self._c.steps(quiet, times, outputs)
        routine, fun, jac, jt, rtol, atol = _lsoda, self._fun, self._jac, self._jt, self.rtol, self.atol
        rwork, iwork, doubles, ints, args, over = (
            self._rwork,
            self._iwork,
            self._doubles,
            self._ints,
            self._args,
            self._over,
        )
        store, book = outputs.store, outputs.book
        t_bound, x, t, istate = self.t_bound, self._x, self.t, self._istate
        t_old = t
        held_r, held_i, calls = _held(rwork), _held(iwork), 0
        try:
            while True:
                x, t_new, istate = routine(  # pyright: ignore[reportOptionalCall]
                    fun, x, t, t_bound, rtol, atol, 5, istate, rwork, iwork, jac, jt, args, 1, (), doubles, ints
                )
                calls += 1
                if over is not None and over():
                    raise TimeBudgetExceeded()
                if istate < 0:
                    self.status = "failed"
                    return f"LSODA: {_MESSAGES.get(int(istate), f'istate {int(istate)}')}"
                istate, t_old, t = 2, t, t_new
                if t >= t_bound:
                    self.status = "finished"
                    return None
                kind = quiet(t, x, p, m, rwork, iwork, times, store, book)
                if kind == 2:  # (the store is full: grown, and the step noted again)
                    outputs.grow()
                    store = outputs.store
                    kind = quiet(t, x, p, m, rwork, iwork, times, store, book)
                if not kind:
                    return None
        finally:
            self._istate, self._x, self.t_old, self.t = istate, x, t_old, float(t)
            self.y = x.copy()
            self.njev = self.nlu = int(iwork[_NJE])
            _release(rwork, held_r, calls)
            _release(iwork, held_i, calls)

    def interval(self, tout: float, flag: list[int]) -> bool:
        """Every step up to ``tout`` (not past ``t_bound``) in one call of the routine (``itask``
        4: to ``tout``, never past ``tcrit``, the routine's own steps with no Python between
        them but the right-hand side's), its ``fun`` a watched one raising ``flag`` (see
        :mod:`bondstudio.solving.watch`). True: the call went through with the flag down; the
        solver is as after the last of those steps (``t`` its end, at or past ``tout``; ``t_old``
        its start; ``y`` its state; its dense output holds ``tout``). False: the flag went up (a relation may
        have flipped at a step's end) or the routine failed, and everything is put back as it was
        before the call, to be stepped again one step at a time."""
        if self.status != "running" or self.t >= self.t_bound:
            return False
        rwork, iwork, doubles, ints, x = self._rwork, self._iwork, self._doubles, self._ints, self._x
        saved = self._saved
        if saved is None:
            saved = self._saved = (x.copy(), rwork.copy(), iwork.copy(), doubles.copy(), ints.copy())
        else:
            for keep, now in zip(saved, (x, rwork, iwork, doubles, ints)):
                np.copyto(keep, now)
        flag[0] = 0
        t_bound = self.t_bound
        tout = min(float(tout), t_bound)
        routine, fun, jac, jt, rtol, atol = _lsoda, self._fun, self._jac, self._jt, self.rtol, self.atol
        args = self._args
        t_new, istate = self.t, self._istate
        held_r, held_i, calls = _held(rwork), _held(iwork), 0
        try:
            if istate == 1:  # (the first step as step() takes it: its size is chosen from the span to tout)
                x, t_new, istate = routine(  # pyright: ignore[reportOptionalCall]
                    fun, x, t_new, t_bound, rtol, atol, 5, 1, rwork, iwork, jac, jt, args, 1, (), doubles, ints
                )
                calls += 1
            if istate > 0 and t_new < tout:
                x, t_new, istate = routine(  # pyright: ignore[reportOptionalCall]
                    fun, x, t_new, tout, rtol, atol, 4, istate, rwork, iwork, jac, jt, args, 1, (), doubles, ints
                )
                calls += 1
        finally:
            _release(rwork, held_r, calls)
            _release(iwork, held_i, calls)
        if self._over is not None and self._over():
            raise TimeBudgetExceeded()
        if istate < 0 or flag[0]:
            for keep, now in zip(saved, (self._x, rwork, iwork, doubles, ints)):
                np.copyto(now, keep)
            return False
        self._istate = 2
        t = float(rwork[_T_CURRENT])
        self.t_old = t - float(rwork[_H_USED])
        self.t = t_bound if t_new >= t_bound else t  # (tcrit hit to rounding: at it)
        self._x = self.y = rwork[20 : 20 + self.n].copy()  # (the state at the last step's end, as step() has it)
        self.njev = self.nlu = int(iwork[_NJE])
        if self.t >= t_bound:
            self.status = "finished"
        return True

    def dense_output(self) -> Nordsieck:  # pyright: ignore[reportIncompatibleMethodOverride]
        """The last step's interpolant, from the Nordsieck history in the work array (up to the
        order the step used; the history is kept for the next step, so when the order is to drop
        its last column is rescaled to the step size of the others)."""
        if self.t_old is None:
            raise RuntimeError("Dense output is available after a successful step was made.")
        iwork, rwork, n = self._iwork, self._rwork, self.n
        order = int(iwork[_ORDER_USED])
        h = float(rwork[_H_NEXT])
        yh = rwork[20 : 20 + (order + 1) * n].reshape((n, order + 1), order="F").copy()
        if iwork[_ORDER_NEXT] < order:
            yh[:, -1] *= (h / rwork[_H_USED]) ** order
        return Nordsieck(self.t_old, self.t, h, yh)


class _CLoop:
    """:meth:`DirectLSODA.steps_noting` in the C loop (``bondstudio.solving.clsoda``): the same
    steps from the same work arrays, each tested by the native flip test and noted in C, the
    routine calling the native rates through their address. Python runs only between calls of
    the loop, which returns every ``_STEPS`` steps or ``_SECONDS`` for the deadline check.

    ``entries`` is ``rhs.native_c`` (``bondstudio.pipeline.native``): the rates' and the flip
    test's addresses, their arrays and the arrays' addresses. A Jacobian of the solver's is called
    from C through a ctypes callback (which takes the GIL back): the analytic one writes straight
    into the routine's matrix (``Jacobian.into``), any other ``jac(t, x)`` has its array copied in."""

    #: The C loop's int32 values after the solver's own: istate, the steps taken.
    INTS = 2

    @staticmethod
    def reals(n: int) -> int:
        """The C loop's float64 values after the solver's own: the last step's end and start
        (t, t_old), where a call failed (t, then x), and the absolute tolerances (n at most)."""
        return 3 + 2 * n

    def __init__(self, solver: DirectLSODA, entries: tuple[Any, ...], jac: Callable[..., Any] | None) -> None:
        self.solver = solver
        rates, flipped, self.p, self.m, self.calls, addresses = entries
        n = solver.n
        atol = np.atleast_1d(np.asarray(solver.atol, dtype=float))
        if atol.size not in (1, n):
            raise ValueError(f"atol has {atol.size} values for {n} states")
        reals, whole, size = solver._reals, solver._whole, solver._rwork.size + 240  # noqa: SLF001
        real, integer = reals.ctypes.data, whole.ctypes.data
        self.clock, self.failed_at = reals[size : size + 2], reals[size + 2 : size + 3 + n]
        self.atol = reals[size + 3 + n : size + 3 + n + atol.size]
        self.atol[:] = atol
        at = integer + 4 * (20 + n + 48)  # (istate, then the steps taken)
        self.ints = whole[20 + n + 48 :]
        self.error: BaseException | None = None
        self.callback: Any = None
        jacobian = None
        if jac is not None and solver._jt == 1:  # noqa: SLF001
            self.callback = clsoda.JACOBIAN(self._jacobian(jac, n))
            jacobian = ctypes.cast(self.callback, ctypes.c_void_p).value
        self.flipped = flipped or None
        self.head = (rates, *addresses, self.flipped, jacobian, n)
        rwork, iwork, doubles, ints = real, integer, real + 8 * solver._rwork.size, integer + 4 * (20 + n)  # noqa: SLF001
        # (the arrays of a step's test: p, m, then LSODA's work arrays)
        self.arrays = (addresses[0], addresses[1], rwork, iwork)
        itol = 2 if atol.size > 1 else 1
        self.rest = (solver.t_bound, solver.rtol, real + 8 * (size + 3 + n), itol, at)
        self.rest += (rwork, solver._rwork.size, iwork, solver._iwork.size, solver._jt, doubles, ints)  # noqa: SLF001
        self.clocks = (real + 8 * size, real + 8 * (size + 1))  # (t, t_old)
        self.tail = (real + 8 * (size + 2), at + 4)  # (failed_at, steps taken)
        self.x: tuple[np.ndarray | None, int] = (None, 0)  # (the state array and its address)

    def _jacobian(self, jac: Callable[..., Any], n: int) -> Callable[..., int]:
        state, size, memmove = np.empty(n), 8 * n, ctypes.memmove
        address = state.ctypes.data
        into = getattr(jac, "into", None)  # (the analytic Jacobian writes into the routine's matrix)
        views: dict[int, np.ndarray] = {}  # (the matrix by its address: the same at every call)

        def called(t: float, x: int, pd: int, rows: int) -> int:
            try:
                memmove(address, x, size)
                if into is not None and rows == n:
                    view = views.get(pd)
                    if view is None:
                        view = views[pd] = np.ctypeslib.as_array((ctypes.c_double * (n * n)).from_address(pd))
                    into(t, state, view)
                    return 0
                value = np.asarray(jac(t, state.copy()), dtype=float)
                if value.shape != (n, n) or rows != n:
                    raise ValueError(f"the Jacobian has shape {value.shape}, not {(n, n)}")
                # (column-major, as the routine's; held while copied: memmove releases the GIL, and
                # another thread would be handed the memory of an array freed before the copy)
                columns = np.asfortranarray(value)
                memmove(pd, columns.ctypes.data, size * n)
                return 0
            except BaseException as error:  # noqa: BLE001 (raised again once the loop is left)
                self.error = error
                return 1

        return called

    def steps(self, quiet: Callable[..., int], times: np.ndarray, outputs: Outputs) -> str | None:
        solver = self.solver
        over, clock, ints = solver._over, self.clock, self.ints  # noqa: SLF001
        clock[0] = clock[1] = solver.t
        ints[0] = solver._istate  # noqa: SLF001
        x = solver._x  # noqa: SLF001
        if self.x[0] is not x:  # (the routine advances one array in place: its address once)
            self.x = (x, x.ctypes.data)
        middle = (self.x[1], *self.clocks, *self.rest, *outputs.addresses(times))
        held = outputs.held
        # (one step first, then the deadline and the cancel flag, as through the binding: a stop
        # raised between two calls lands after the same step either way)
        limit = 1 if over is not None else _STEPS
        try:
            while True:
                code = clsoda.steps(*self.head, *middle, *held, limit, _SECONDS, *self.tail)
                if over is not None and over():
                    raise TimeBudgetExceeded()
                if code == clsoda.BUDGET or code == clsoda.FULL:  # (the last step tested and noted here)
                    limit = _STEPS
                    kind = clsoda.quiet(self.flipped, clock[0], middle[0], *self.arrays, *middle[-2:], *held)
                    if kind == 2:  # (the store is full: grown, and the step noted again)
                        outputs.grow()
                        held = outputs.held
                        kind = clsoda.quiet(self.flipped, clock[0], middle[0], *self.arrays, *middle[-2:], *held)
                    if kind < 0:
                        self._raise(clsoda.FLIP_FAILED, quiet, times, outputs, (clock[0], x))
                    if not kind:
                        return None
                    continue
                if code == clsoda.FINISHED:
                    solver.status = "finished"
                    return None
                if code == clsoda.FLIPPED:
                    return None
                if code == clsoda.FAILED:
                    solver.status = "failed"
                    return f"LSODA: {_MESSAGES.get(int(ints[0]), f'istate {int(ints[0])}')}"
                self._raise(code, quiet, times, outputs)
        finally:
            solver._istate, solver.t_old, solver.t = int(ints[0]), float(clock[1]), float(clock[0])  # noqa: SLF001
            solver.y = x.copy()
            solver.njev = solver.nlu = int(solver._iwork[_NJE])  # noqa: SLF001

    def _raise(
        self,
        code: int,
        quiet: Callable[..., int],
        times: np.ndarray,
        outputs: Outputs,
        at: tuple[float, np.ndarray] | None = None,
    ) -> None:
        """A call that failed in the loop (at ``failed_at``, or ``at``), made again in Python,
        where it raises what it raised in the machine code (a division by zero, a domain
        error), as with scipy's binding."""
        t, x = (float(self.failed_at[0]), self.failed_at[1:].copy()) if at is None else (at[0], at[1].copy())
        if code == clsoda.JACOBIAN_FAILED and self.error is not None:
            error, self.error = self.error, None
            raise error
        solver = self.solver
        if code == clsoda.RATES_FAILED:
            solver._fun(t, x, *solver._args)  # noqa: SLF001 (the native rates, with their arrays)
        elif code == clsoda.FLIP_FAILED:
            quiet(t, x, self.p, self.m, solver._rwork, solver._iwork, times[:0], outputs.store, np.zeros(3))  # noqa: SLF001
        raise RuntimeError(f"the native code failed in the C loop (code {code}) at t = {t!r} but not in Python")


def _dropping_arguments(jac: Callable[[float, np.ndarray], Any]) -> Callable[..., Any]:
    """``jac`` called as the routine calls it when its right-hand side takes extra arguments:
    with those too."""

    def called(t: float, x: np.ndarray, *_extra: Any) -> Any:
        return jac(t, x)

    return called


class Outputs:
    """Output times a run's quiet steps passed, filled after the run in one evaluation of the
    steps' Nordsieck histories instead of one interpolant per output time.

    ``add`` keeps the head of the work arrays after a step (where its history is) for the output
    times ``t_eval[start:stop]``, one row of ``store`` per step: its time, ``start``, ``stop``, the
    order it used and the one to be used next, then ``rwork[: 20 + 13 n]``. The native code
    (``bondstudio.pipeline.native``, ``quiet``) fills the same rows itself, ``book`` saying how
    far: ``[output times reached, rows used, time reached]``. ``write`` evaluates every one of them
    as :meth:`DirectLSODA.dense_output` does and puts the states into those columns of ``y``."""

    def __init__(self, n: int, times: int) -> None:
        self.width = 20 + _HISTORY_COLUMNS * n  # (rwork's head: the rest holds LSODA's n x n matrices)
        self.times = times
        # (rows for the first steps, grown by doubling: a step passes one output time or more, so
        # there are at most as many rows as output times, but a run stopped early needs few)
        self.store = np.empty((min(times, 64), 5 + self.width))
        self.book = np.zeros(3)
        self._held: tuple[int, int, int, int] | None = None
        self._times: tuple[np.ndarray | None, int, int] = (None, 0, 0)

    @property
    def held(self) -> tuple[int, int, int, int]:
        """The store's address, rows and columns and the book's address, as the C loop takes them
        (read once, and again when the store grows)."""
        if self._held is None:
            store = self.store
            self._held = (store.ctypes.data, store.shape[0], store.shape[1], self.book.ctypes.data)
        return self._held

    def addresses(self, times: np.ndarray) -> tuple[int, int]:
        """The output times' address and count, as the C loop takes them (read once per array)."""
        if self._times[0] is not times:
            self._times = (times, times.ctypes.data, times.size)
        return self._times[1], self._times[2]

    @property
    def rows(self) -> int:
        return int(self.book[1])

    def grow(self) -> None:
        """Room for twice as many rows (at most one per output time)."""
        rows = len(self.store)
        store = np.empty((max(rows + 1, min(2 * rows, self.times)), self.store.shape[1]))
        store[: len(self.store)] = self.store
        self.store, self._held = store, None

    def add(self, solver: DirectLSODA, t: float, start: int, stop: int) -> None:
        """The output times ``start:stop`` of the step of ``solver`` that ended at ``t``."""
        row = int(self.book[1])
        if row >= len(self.store):
            self.grow()
        iwork = solver._iwork  # noqa: SLF001
        kept = self.store[row]
        kept[:5] = (t, start, stop, iwork[_ORDER_USED], iwork[_ORDER_NEXT])
        kept[5:] = solver._rwork[: self.width]  # noqa: SLF001
        self.book[1] = row + 1

    def write(self, y: np.ndarray, t_eval: np.ndarray) -> None:
        rows = int(self.book[1])
        if not rows:
            return
        if COMPILED_OUTPUTS and clsoda.AVAILABLE and y.dtype == np.float64 and y.flags.c_contiguous:
            clsoda.write_outputs(self.store, rows, np.ascontiguousarray(t_eval, dtype=float), y)
            self.book[1] = 0
            return
        n = y.shape[0]
        kept = self.store[:rows]
        starts = kept[:, 1].astype(int)
        counts = kept[:, 2].astype(int) - starts
        step = np.repeat(np.arange(rows), counts)
        columns = starts[step] + np.arange(len(step)) - np.repeat(np.cumsum(counts) - counts, counts)
        t_step = kept[:, 0]
        order, order_next = kept[:, 3].astype(int), kept[:, 4].astype(int)
        width = int(order.max()) + 1
        reals = kept[:, 5 : 5 + 20 + width * n]
        h, h_used = reals[:, _H_NEXT], reals[:, _H_USED]
        yh = reals[:, 20:].reshape(rows, width, n)  # (step, power, state)
        j = np.arange(width)
        yh[j[None, :] > order[:, None]] = 0.0  # (beyond each step's order: not its history)
        drop = np.flatnonzero(order_next < order)  # (the last column rescaled, as dense_output does)
        yh[drop, order[drop]] *= ((h[drop] / h_used[drop]) ** order[drop])[:, None]
        u = (t_eval[columns] - t_step[step]) / h[step]
        y[:, columns] = np.einsum("kjn,kj->nk", yh[step], u[:, None] ** j)
        self.book[1] = 0


class Nordsieck(DenseOutput):
    """The interpolant of one LSODA step: ``x(s) = yh . ((s - t) / h)^j``, j = 0 .. order."""

    def __init__(self, t_old: float, t: float, h: float, yh: np.ndarray):
        # (DenseOutput.__init__'s four attributes, set directly: one of these is made per output time)
        self.t_old, self.t, self.t_min, self.t_max = t_old, t, min(t_old, t), max(t_old, t)
        self.h, self.yh = h, yh
        self.powers = np.arange(yh.shape[1])  # (integer powers, as scipy's: the same values)

    def __call__(self, t: Any) -> np.ndarray:
        if isinstance(t, float):  # (the event searches ask for one time at a time)
            return self.yh @ (((t - self.t) / self.h) ** self.powers)
        s = np.asarray(t, dtype=float)
        if s.ndim > 1:
            raise ValueError("`t` must be a float or a 1-D array.")
        if s.ndim == 0:
            return self.yh @ (((float(s) - self.t) / self.h) ** self.powers)
        return self.yh @ (((s - self.t) / self.h) ** self.powers[:, None])

    def _call_impl(self, t: np.ndarray) -> np.ndarray:
        return self(t)


def _held(array: np.ndarray) -> int:
    """The references to ``array`` (counted as :func:`_release` counts them)."""
    return sys.getrefcount(array)


_decref = ctypes.pythonapi.Py_DecRef
_decref.argtypes, _decref.restype = [ctypes.py_object], None
#: Whether an object's reference count is the machine word at its address (CPython's default
#: builds; not a free-threaded one, nor one that traces references).
_COUNT_AT_ADDRESS = (
    sys.implementation.name == "cpython"
    and not hasattr(sys, "getobjects")
    and not sysconfig.get_config_var("Py_GIL_DISABLED")
)


def _release(array: np.ndarray, held: int, calls: int) -> None:
    """The references the routine kept to a work array in ``calls`` calls that returned, dropped.

    scipy 1.17's wrapper of the routine takes a reference to ``rwork`` and ``iwork`` at every call
    and gives it back only when the call raises: the work arrays of every LSODA run were never
    freed (433 kB a run of a 200-state chain, 32 MB at 2,000 states). Where this scipy does so
    (:data:`LEAKS`, measured at import), the references beyond ``held`` (the count before the
    calls, taken in the same frame), and never more than one a call, are given back."""
    if not LEAKS:
        return
    extra = min(sys.getrefcount(array) - held, calls)
    if extra <= 0:
        return
    if _COUNT_AT_ADDRESS:  # (one write for them all: a Py_DecRef through ctypes costs 0.6 us)
        ctypes.c_ssize_t.from_address(id(array)).value -= extra  # (a count above `held`: no borrow)
    else:  # pragma: no cover (another build of Python)
        for _ in range(extra):
            _decref(array)


def _leaks() -> bool:
    """Whether a call of this scipy's routine that returns keeps one reference to each of its work
    arrays (one step of dx/dt = -x, counted; checked once at import)."""
    if _lsoda is None:  # pragma: no cover
        return False
    try:
        solver = DirectLSODA(lambda t, x: -x, 0.0, np.ones(1), 1.0, rtol=1e-6, atol=1e-9)
        rwork, iwork = solver._rwork, solver._iwork  # noqa: SLF001
        before = (sys.getrefcount(rwork), sys.getrefcount(iwork))
        _lsoda(  # pyright: ignore[reportOptionalCall]
            solver._fun,
            solver._x,
            0.0,
            1.0,
            1e-6,
            1e-9,
            5,
            1,
            rwork,
            iwork,
            None,
            2,
            (),
            1,
            (),
            solver._doubles,
            solver._ints,  # noqa: SLF001
        )
        after = (sys.getrefcount(rwork), sys.getrefcount(iwork))
    except Exception:  # pragma: no cover (a private routine whose arguments changed)  # noqa: BLE001
        return False
    if after != (before[0] + 1, before[1] + 1):
        return False
    _decref(rwork)  # (this check's own)
    _decref(iwork)
    return True


#: Whether this scipy's routine keeps a reference to its work arrays at every call (given back
#: by :func:`_release`).
LEAKS = _leaks()


def _works() -> bool:
    """Whether this scipy has the compiled routine in the shape used here (one step of
    dx/dt = -x, checked once at import)."""
    if _lsoda is None:  # pragma: no cover
        return False
    try:
        solver = DirectLSODA(lambda t, x: -x, 0.0, np.ones(1), 1.0, rtol=1e-6, atol=1e-9)
        return solver.step() is None and 0.0 < solver.t <= 1.0 and 0.0 < solver.y[0] < 1.0
    except Exception:  # pragma: no cover (a private routine whose arguments changed)  # noqa: BLE001
        return False


#: Whether this scipy has the compiled routine in the shape used here.
AVAILABLE = _works()
#: Whether the registry's LSODA entry steps with :class:`DirectLSODA` (True) or with scipy's
#: ``LSODA`` class (False: the plain path, which the tests and ``bench/engine_bench.py`` compare
#: it with).
DIRECT = True
#: Whether the stepping loop integrates :class:`DirectLSODA` a whole output interval per call
#: where it can (interval mode, :meth:`DirectLSODA.interval`, tested against one step per call).
#: Off: on the string tube it is 10-25% slower than one step per call (at 401, 41 and 5 output
#: points alike), since watching the surfaces at every evaluation costs more (about 1.7 us a call,
#: 1.7 calls a step) than the Python it saves between steps (a call of the routine and the
#: surfaces once a step, about 3 us), and the intervals it redoes; ``bench/engine_bench.py`` 3.
INTERVALS = False
#: Whether the stepping loop has the native code (``bondstudio.pipeline.native``, ``quiet``) test
#: each step and note its output times, in one call of machine code per step
#: (:meth:`DirectLSODA.steps_noting`), where the right-hand side is native; False: the loop's
#: Python ``quiet`` (the same steps and the same digits: tested; ``bench/engine_bench.py`` 3).
NATIVE_NOTING = True
#: Whether :meth:`DirectLSODA.steps_noting` runs in the C loop (``bondstudio.solving.clsoda``)
#: where the library is built and the right-hand side native (False: through scipy's binding,
#: the same steps; tested, ``bench/engine_bench.py`` 3).
COMPILED = True
#: Whether :meth:`Outputs.write` evaluates the histories in C (``clsoda.write_outputs``, the
#: same formula in loops: the same values to rounding, tested) where the library is built.
COMPILED_OUTPUTS = True
#: The C loop comes back to Python for the deadline check after this many steps or seconds.
_STEPS, _SECONDS = 1 << 20, 0.005


def lsoda(
    fun: Callable[[float, np.ndarray], Any], t0: float, y0: np.ndarray, t_bound: float, **options: Any
) -> OdeSolver:
    """The registry's LSODA: :class:`DirectLSODA` when :data:`DIRECT` and available, else scipy's."""
    if DIRECT and AVAILABLE:
        return DirectLSODA(fun, t0, y0, t_bound, **options)
    return LSODA(fun, t0, y0, t_bound, **options)


__all__ = [
    "AVAILABLE",
    "COMPILED",
    "COMPILED_OUTPUTS",
    "DIRECT",
    "INTERVALS",
    "NATIVE_NOTING",
    "DirectLSODA",
    "Nordsieck",
    "Outputs",
    "lsoda",
]
