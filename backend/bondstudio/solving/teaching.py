"""Teaching integrators (issue #15): fixed-step explicit Euler, classical RK4 and symplectic Euler,
and when their step is unstable for a model.

The three are ``scipy.integrate.OdeSolver`` subclasses, so ``solve_ivp(fun, span, y0,
method=ExplicitEuler, max_step=h)`` runs them and an event-locating driver can call ``step()`` and
``dense_output()`` as it does scipy's own. They take the fixed step ``max_step`` (no error control:
``rtol`` and ``atol`` are accepted and have no effect), the last one shortened to land exactly on
``t_bound``. Steps are counted from the start (``t0 + k h``), so a thousand steps do not drift.

A fixed step is only as good as its stability: on ``dx/dt = A x`` one step is ``x <- M x`` with
``M`` the method's amplification matrix (:func:`amplification`), and the step is stable when no
eigenvalue of ``M`` lies outside the unit circle. :func:`largest_stable_step` finds the largest
step for which that holds (closed forms per eigenvalue for Euler, a fine scan and bisection along
each eigenvalue's ray for RK4, a scan and bisection of ``M``'s spectral radius for symplectic
Euler, whose ``M`` depends on the p/q split of ``A`` and not on its eigenvalues alone), and
:func:`stability_warning` turns a step beyond it into a warning that names the model's fastest
eigenvalue. :func:`jacobian_at_start` gives the exact ``A`` of a model at its initial state.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.integrate import DenseOutput, OdeSolver

from bondstudio.core.diagnostics import Diagnostic

#: A step is stable when the spectral radius of its amplification matrix is at most 1 + this
#: (rounding: an undamped oscillation under symplectic Euler sits on the unit circle).
STABILITY_TOLERANCE = 1e-9
#: An eigenvalue whose real part is this small against its size is undamped (on the imaginary
#: axis): computed eigenvalues of a lossless oscillator carry a real part of rounding size.
UNDAMPED = 1e-9
#: An eigenvalue this small against the largest is zero (a pure integrator: every step is stable).
ZERO = 1e-10
#: The state kinds of :class:`SymplecticEuler` (``bondstudio.pipeline.equations.State.kind``).
MOMENTUM = "p"


def _fixed_step(name: str, max_step: Any) -> float:
    if isinstance(max_step, bool) or not isinstance(max_step, (int, float, np.integer, np.floating)):
        raise ValueError(f"max_step: {name} takes a fixed step, a number of seconds, not {max_step!r}")
    h = float(max_step)
    if not math.isfinite(h) or h <= 0:
        raise ValueError(f"max_step: {name} takes a fixed step: give a finite max_step above 0 s, not {h!r}")
    return h


class _FixedStep(OdeSolver):
    """The stepping shared by the teaching methods: step ``k`` ends at ``t0 + k h``, the last at
    ``t_bound`` exactly; a subclass says how to advance ``y`` by one step of ``h``."""

    label = "a fixed-step method"

    def __init__(
        self,
        fun,
        t0,
        y0,
        t_bound,
        max_step: Any = np.inf,
        vectorized: bool = False,
        rtol: Any = None,
        atol: Any = None,
        first_step: Any = None,
        **extraneous: Any,
    ):
        # rtol, atol and first_step come from drivers that pass every method the same options: a
        # fixed step has no error control and starts with its own step, so they have no effect.
        if extraneous:
            warnings.warn(f"{type(self).__name__} ignores {', '.join(sorted(extraneous))}", stacklevel=2)
        super().__init__(fun, t0, y0, t_bound, vectorized)
        self.h = _fixed_step(self.label, max_step)
        if not math.isfinite(t_bound) or t_bound < t0:
            raise ValueError(f"{self.label} integrates forward to a finite end: t_bound {t_bound!r}, t0 {t0!r}")
        self.t0 = float(t0)
        self.steps = 0
        self.y_old: np.ndarray = self.y.copy()

    def _next_time(self) -> float:
        t_next = self.t0 + (self.steps + 1) * self.h
        # within rounding of t_bound (a span that is a whole number of steps) it lands there too,
        # rather than leaving a last step of 1e-16 s
        if t_next >= self.t_bound - 1e-9 * self.h:
            return float(self.t_bound)
        return t_next

    def _step_impl(self):
        t_next = self._next_time()
        self.y_old = self.y
        self.y = self._advance(self.t, self.y, t_next - self.t)
        self.t = t_next
        self.steps += 1
        if not np.all(np.isfinite(self.y)):
            return False, f"the state is no longer finite at t = {t_next:.6g} (is the step stable?)"
        return True, None

    def _advance(self, t: float, y: np.ndarray, h: float) -> np.ndarray:
        raise NotImplementedError

    def _dense_output_impl(self):
        return _Linear(self.t_old, self.t, self.y_old, self.y)


class _Linear(DenseOutput):
    """The straight line between a step's ends (the Euler methods are first order)."""

    def __init__(self, t_old, t, y_old: np.ndarray, y: np.ndarray):
        super().__init__(t_old, t)
        self.y_old = y_old
        self.y_new = y

    def _call_impl(self, t):
        s = (t - self.t_old) / (self.t - self.t_old)
        if np.ndim(s) == 0:
            return self.y_old + s * (self.y_new - self.y_old)
        return self.y_old[:, None] + np.multiply.outer(self.y_new - self.y_old, s)


class _Hermite(DenseOutput):
    """The cubic through a step's ends with the rates there (fourth order, as RK4 is)."""

    def __init__(self, t_old, t, y_old: np.ndarray, f_old: np.ndarray, y: np.ndarray, f: np.ndarray):
        super().__init__(t_old, t)
        self.h = t - t_old
        self.ends = (y_old, f_old, y, f)

    def _call_impl(self, t):
        s = (t - self.t_old) / self.h
        y0, f0, y1, f1 = self.ends
        weights = (2 * s**3 - 3 * s**2 + 1, self.h * (s**3 - 2 * s**2 + s), 3 * s**2 - 2 * s**3, self.h * (s**3 - s**2))
        if np.ndim(s) == 0:
            return sum(w * v for w, v in zip(weights, (y0, f0, y1, f1)))
        return sum(np.multiply.outer(v, w) for w, v in zip(weights, (y0, f0, y1, f1)))


class ExplicitEuler(_FixedStep):
    """Forward Euler, ``y_{n+1} = y_n + h f(t_n, y_n)``: first order, one rate a step (``nfev`` is
    the number of steps); stable on ``dx/dt = lambda x`` when ``|1 + h lambda| <= 1``, so never on
    an undamped oscillation, whose energy it multiplies by ``1 + (h w)^2`` every step."""

    label = "explicit Euler"

    def _advance(self, t, y, h):
        return y + h * self.fun(t, y)


class ClassicalRK4(_FixedStep):
    """The classical four-stage Runge-Kutta method: fourth order, with a cubic Hermite dense output
    from the rates at both ends of a step. The rate at a step's end is the next step's first stage,
    so it costs four rates a step and one at the start (``nfev = 4 steps + 1``)."""

    label = "RK4"

    def __init__(self, fun, t0, y0, t_bound, **options: Any):
        super().__init__(fun, t0, y0, t_bound, **options)
        self.f = self.fun(self.t, self.y)
        self.f_old = self.f

    def _advance(self, t, y, h):
        k1 = self.f
        k2 = self.fun(t + h / 2, y + h / 2 * k1)
        k3 = self.fun(t + h / 2, y + h / 2 * k2)
        k4 = self.fun(t + h, y + h * k3)
        y_new = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        self.f_old, self.f = k1, self.fun(t + h, y_new)
        return y_new

    def _dense_output_impl(self):
        return _Hermite(self.t_old, self.t, self.y_old, self.f_old, self.y, self.f)


class SymplecticEuler(_FixedStep):
    """Semi-implicit (symplectic) Euler in the bond-graph split of the states.

    ``kinds`` has one entry a state: ``"p"`` for the momentum of an I element, anything else (the
    displacement ``"q"`` of a C element, an observer, an energy) for the rest. A step moves the
    momenta first and the rest with the new momenta::

        p_{n+1} = p_n + h f_p(t_n, p_n, q_n)
        q_{n+1} = q_n + h f_q(t_n, p_{n+1}, q_n)

    two rates a step (``nfev = 2 steps``). On a lossless mechanical or electrical oscillator it
    keeps a modified energy exactly, so the energy stays bounded over any number of steps (stable
    for ``h < 2/w``), where explicit Euler's grows. Without any ``"p"`` state it is explicit Euler.
    """

    label = "symplectic Euler"

    def __init__(self, fun, t0, y0, t_bound, kinds: Sequence[str] | None = None, **options: Any):
        super().__init__(fun, t0, y0, t_bound, **options)
        self.momentum = _momenta(kinds, self.n)

    def _advance(self, t, y, h):
        y_mid = y.copy()
        y_mid[self.momentum] += h * self.fun(t, y)[self.momentum]
        y_new = y_mid.copy()
        rest = ~self.momentum
        y_new[rest] += h * self.fun(t, y_mid)[rest]
        return y_new


def _momenta(kinds: Sequence[str] | None, n: int) -> np.ndarray:
    """Which states are momenta (``"p"``), checked against the number of states."""
    if kinds is None or isinstance(kinds, str):
        raise ValueError("kinds: symplectic Euler needs the kind of every state ('p', 'q' or another)")
    kinds = list(kinds)
    if len(kinds) != n:
        raise ValueError(f"kinds: {len(kinds)} kinds for {n} states")
    return np.array([k == MOMENTUM for k in kinds], dtype=bool)


#: The teaching methods by the names :func:`amplification` and the warnings use.
TEACHING_METHODS: dict[str, type[_FixedStep]] = {
    "Euler": ExplicitEuler,
    "RK4": ClassicalRK4,
    "SymplecticEuler": SymplecticEuler,
}

# -- stability of a fixed step on dx/dt = A x -----------------------------------------------------


def _method(name: str) -> str:
    if name not in TEACHING_METHODS:
        raise ValueError(f"method: {name!r} is not a teaching method (one of {', '.join(TEACHING_METHODS)})")
    return name


def _square(a: Any) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise ValueError(f"A must be a square matrix, not of shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError("A has an entry that is not finite")
    return a


def amplification(method_name: str, A: Any, kinds: Sequence[str] | None, h: float) -> np.ndarray:
    """The one-step matrix ``M`` of ``method_name`` on ``dx/dt = A x``: ``x_{n+1} = M x_n``.

    Euler ``I + hA``; RK4 the Taylor polynomial of ``exp(hA)`` to fourth order; symplectic Euler
    ``(I + h A_q)(I + h A_p)``, with ``A_p`` the momentum rows of ``A`` (``kinds``) and ``A_q``
    the others (the momenta move first, then the rest from the moved state).
    """
    a = _square(A)
    eye = np.eye(len(a))
    ha = h * a
    if _method(method_name) == "Euler":
        return eye + ha
    if method_name == "RK4":
        m, term = eye.copy(), eye
        for k in range(1, 5):
            term = term @ ha / k
            m = m + term
        return m
    p = _momenta(kinds, len(a))
    return (eye + np.where(p[:, None], 0.0, ha)) @ (eye + np.where(p[:, None], ha, 0.0))


def _classified(eig: np.ndarray) -> np.ndarray:
    """The eigenvalues with rounding removed: near-zero ones 0, near-undamped ones imaginary."""
    eig = np.asarray(eig, dtype=complex).copy()
    scale = float(np.max(np.abs(eig))) if eig.size else 0.0
    eig[np.abs(eig) <= ZERO * scale] = 0
    undamped = np.abs(np.real(eig)) <= UNDAMPED * np.abs(eig)
    eig[undamped] = 1j * np.imag(eig[undamped])
    real = np.abs(np.imag(eig)) <= UNDAMPED * np.abs(eig)
    eig[real] = np.real(eig[real])
    return eig


def _rk4_factor(z: np.ndarray) -> np.ndarray:
    return 1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24


#: Along every ray RK4's stability region ends before |h lambda| = 8 (there |z|^4/24 outweighs the rest).
_RK4_REACH = 8.0
_RK4_GRID = np.linspace(_RK4_REACH / 4000, _RK4_REACH, 4000)


def _rk4_ray_limits(rays: np.ndarray) -> np.ndarray:
    """The largest ``|h lambda|`` stable for RK4 along each ray (unit complex numbers): the first
    point of a fine grid outside the region, then bisection between it and the point before."""
    if rays.size == 0:
        return np.zeros(0)
    stable = np.abs(_rk4_factor(np.multiply.outer(rays, _RK4_GRID))) <= 1 + STABILITY_TOLERANCE
    first = np.argmin(stable, axis=1)  # the first unstable point (there is one by _RK4_REACH)
    lo, hi = np.where(first > 0, _RK4_GRID[first - 1], 0.0), _RK4_GRID[first]
    for _ in range(60):
        mid = (lo + hi) / 2
        inside = np.abs(_rk4_factor(mid * rays)) <= 1 + STABILITY_TOLERANCE
        lo, hi = np.where(inside, mid, lo), np.where(inside, hi, mid)
    return np.where(first > 0, lo, 0.0)


def _eigenvalue_limits(method_name: str, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The classified eigenvalues of ``a`` and the largest step stable for each (Euler, RK4): 0
    when none is, inf when all are; a growing eigenvalue (positive real part: the model itself
    grows) sets no limit."""
    eig = _classified(np.linalg.eigvals(a))
    limits = np.full(len(eig), math.inf)
    judged = (eig != 0) & (np.real(eig) <= 0)
    lam = eig[judged]
    size = np.abs(lam)
    if method_name == "Euler":  # |1 + h lam| <= 1  <=>  h <= -2 Re(lam) / |lam|^2
        limits[judged] = -2 * np.real(lam) / size**2
    else:
        limits[judged] = _rk4_ray_limits(lam / size) / size
    return eig, limits


def _outside(m: np.ndarray) -> int:
    """How many eigenvalues of ``m`` lie outside the unit circle (beyond rounding)."""
    return int(np.sum(np.abs(np.linalg.eigvals(m)) > 1 + STABILITY_TOLERANCE))


def _lossless_limit(a: np.ndarray, p: np.ndarray) -> float | None:
    """Symplectic Euler's limit in closed form when no momentum's rate reads a momentum and no
    other rate reads another (``A_pp = 0``, ``A_qq = 0``: a lossless model in the p/q split); None
    when ``A`` is not of that form.

    There an eigenvalue ``mu`` of ``M`` and one ``nu = -w^2`` of ``A_qp A_pq`` satisfy
    ``mu^2 - (2 - h^2 w^2) mu + 1 = 0``, on the unit circle exactly when ``h w <= 2``; a ``nu``
    that is not real and at most 0 is a growing mode of the model and sets no limit."""
    q = ~p
    if np.any(a[np.ix_(p, p)]) or np.any(a[np.ix_(q, q)]):
        return None
    nu = np.linalg.eigvals(a[np.ix_(q, p)] @ a[np.ix_(p, q)]) if p.any() and q.any() else np.zeros(0)
    scale = float(np.max(np.abs(nu), initial=0.0))
    oscillating = (np.abs(np.imag(nu)) <= UNDAMPED * np.abs(nu)) & (np.real(nu) < -ZERO * scale)
    w = np.sqrt(-np.real(nu[oscillating]))
    return 2 / float(np.max(w)) if w.size else math.inf


#: Symplectic Euler's scan: steps from 1e-3 to 1e3 over ``|lambda|max``, eight a decade, then a
#: bisection in log h to a relative 1e-8 (about 50 eigenvalue problems of ``M`` in all).
_SCAN = np.geomspace(1e-3, 1e3, 49)
_BISECTIONS = 26


def _symplectic_limit(a: np.ndarray, kinds: Sequence[str] | None) -> float:
    """The closed form of a lossless model, else: scan ``h`` on a log grid about ``1/|lambda|max``
    for the first unstable step, then bisect. A step is stable when no more eigenvalues of ``M``
    leave the unit circle than the model has growing modes; 0 when the grid's first step is not."""
    p = _momenta(kinds, len(a))
    closed = _lossless_limit(a, p)
    if closed is not None:
        return closed
    eig = _classified(np.linalg.eigvals(a))
    scale = float(np.max(np.abs(eig), initial=0.0)) or float(np.max(np.abs(a), initial=0.0))
    if scale == 0.0:
        return math.inf
    growing = int(np.sum(np.real(eig) > 0))

    def stable(h: float) -> bool:
        return _outside(amplification("SymplecticEuler", a, kinds, h)) <= growing

    last = 0.0
    for y in _SCAN:
        h = float(y) / scale
        if not stable(h):
            if last == 0.0:
                return 0.0
            lo, hi = last, h
            for _ in range(_BISECTIONS):
                mid = math.sqrt(lo * hi)
                lo, hi = (mid, hi) if stable(mid) else (lo, mid)
            return lo
        last = h
    return math.inf


def largest_stable_step(method_name: str, A: Any, kinds: Sequence[str] | None = None) -> float | None:
    """The largest fixed step ``h`` of ``method_name`` whose every smaller step is stable on
    ``dx/dt = A x`` (spectral radius of :func:`amplification` at most ``1 + 1e-9``): ``None`` when
    no step is (explicit Euler on an undamped oscillation), ``inf`` when every step is (``A`` zero).

    Modes that grow in the model itself (an eigenvalue with a positive real part) are left out:
    their growth is the model's, not the step's. ``kinds`` is needed by symplectic Euler only.
    """
    a = _square(A)
    if _method(method_name) == "SymplecticEuler":
        _momenta(kinds, len(a))
        limit = _symplectic_limit(a, kinds)
    elif len(a) == 0:
        limit = math.inf
    else:
        limit = float(np.min(_eigenvalue_limits(method_name, a)[1]))
    return None if limit == 0.0 else limit


# -- the warning ------------------------------------------------------------------------------


#: How each method is named in a warning.
_NAMES = {"Euler": "explicit Euler", "RK4": "RK4", "SymplecticEuler": "symplectic Euler"}


def _below(x: float) -> float:
    """``x`` rounded down to three significant figures (a step "below" it is stable)."""
    unit = 10.0 ** (math.floor(math.log10(x)) - 2)
    return math.floor(x / unit * (1 + 1e-12)) * unit


def _eigenvalue_text(lam: complex) -> str:
    if lam.imag == 0:
        return f"{lam.real:.4g}"
    if lam.real == 0:
        return f"±{abs(lam.imag):.4g}i"
    return f"{lam.real:.4g} ± {abs(lam.imag):.4g}i"


def _mode_text(lam: complex) -> str:
    size = abs(lam)
    return f"lambda = {_eigenvalue_text(lam)} (|lambda| = {size:.4g} rad/s, a period of {2 * math.pi / size:.3g} s)"


def _states_of(a: np.ndarray, lam: complex, state_names: Sequence[str]) -> list[str]:
    """The states that carry most of the mode of ``lam`` (at least 30% of its largest entry)."""
    values, vectors = np.linalg.eig(a)
    v = np.abs(vectors[:, int(np.argmin(np.abs(values - lam)))])
    order = [int(i) for i in np.argsort(-v) if v[i] >= 0.3 * v.max()]
    return [str(state_names[i]) for i in order[:4] if i < len(state_names)]


def stability_warning(
    method_name: str, A: Any, kinds: Sequence[str] | None, h: float, state_names: Sequence[str]
) -> Diagnostic | None:
    """A warning (code ``unstable-step``, field ``max_step``) when the fixed step ``h`` of a
    teaching method is unstable on ``dx/dt = A x``: it names the fastest eigenvalue, the step and
    the largest stable step, and what to do; None when the step is stable (or ``A`` has an entry
    that is not finite, on which no stability can be judged)."""
    a = np.asarray(A, dtype=float)
    if a.size and not np.all(np.isfinite(a)):
        return None
    limit = largest_stable_step(method_name, a, kinds)
    if limit is not None and h <= limit:
        return None
    eig = _classified(np.linalg.eigvals(a))
    fastest = complex(eig[int(np.argmax(np.abs(eig)))])
    method = _NAMES[method_name]
    states = _states_of(a, fastest, state_names)
    needs = f", which needs a step below {_below(limit):.3g} s" if limit is not None else ""
    message = (
        f"max_step = {h:.3g} s is unstable for {method} on this model{needs}: its fastest eigenvalue "
        f"at the start is {_mode_text(fastest)}" + (f", in {', '.join(states)}" if states else "")
    )
    undamped = any(v != 0 and v.real == 0 for v in eig)
    limiting = fastest
    if method_name != "SymplecticEuler":
        eig_all, limits = _eigenvalue_limits(method_name, a)
        limiting = complex(eig_all[int(np.argmin(limits))])
        if limit is not None and abs(abs(limiting) - abs(fastest)) > 1e-9 * abs(fastest):
            message += f"; the limit is set by the slower {_mode_text(limiting)}"
    if limit is None:
        reason = "an undamped oscillation" if limiting.real == 0 else "this mode"
        where = "" if limiting == fastest else f" for {_mode_text(limiting)}"
        message += f"; no step of {method} is stable{where}: it makes {reason} grow at every step"
    hints = [f"take max_step below {_below(limit):.3g} s" if limit is not None else None]
    hints.append("choose a stiff method such as LSODA or Radau")
    if method_name == "Euler" and undamped:
        hints.append("RK4 or symplectic Euler, which keep an undamped oscillation bounded")
    hint = ", or ".join(x for x in hints if x)
    return Diagnostic("unstable-step", message, severity="warning", field="max_step", hint=hint)


# -- A of a model ----------------------------------------------------------------------------


def jacobian_at_start(rhs: Any, x0: Any, t: float = 0.0) -> np.ndarray:
    """``A = d(rates)/d(states)`` of a right-hand side at the state ``x0`` and time ``t`` (default
    the start), for :func:`stability_warning`: central differences, one pair of calls a state.
    (The exact forward-mode Jacobian is the linearisation's, a stage above this one; for where a
    step's stability limit lies, differences are exact enough.)"""
    x0 = np.asarray(x0, dtype=float)
    n = len(x0)
    jac = np.empty((n, n))
    for j in range(n):
        h = 1e-6 * max(1.0, abs(x0[j]))
        ahead, behind = x0.copy(), x0.copy()
        ahead[j] += h
        behind[j] -= h
        jac[:, j] = (np.asarray(rhs(t, ahead), dtype=float) - np.asarray(rhs(t, behind), dtype=float)) / (2 * h)
    return jac
