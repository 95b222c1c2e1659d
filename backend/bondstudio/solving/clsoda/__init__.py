"""LSODA stepped from C: scipy's own LSODA routine driven by a loop of compiled code.

The library (``_library*.so``, built from ``driver.c`` and scipy 1.17.1's ``lsoda.c`` when the
package is installed; see ``setup.py``) steps the routine one step at a time as
:meth:`bondstudio.solving.lsoda.DirectLSODA.steps_noting` does through scipy's Python binding,
with each step's flip test and output notes, but with the model's native code (numba cfuncs of
``bondstudio.pipeline.native``) called through pointers, so that nothing runs in Python between
the steps nor between the routine and the laws. It keeps the routine's state in the same arrays
as scipy's binding: a run can go on either way from any step, and takes the same steps.

``lsoda.c`` is scipy's file, unchanged, under scipy's BSD licence (``LICENSE-scipy.txt``); its
LAPACK calls go to scipy's LAPACK through the pointers ``scipy.linalg.cython_lapack`` exports.

:data:`AVAILABLE` is False where the library was not built (no C compiler at install) or does
not load; LSODA then steps through scipy's Python binding, as before.
"""

from __future__ import annotations

import ctypes
import importlib
import importlib.machinery
from pathlib import Path
from typing import Any

import numpy as np

#: What :func:`steps` returns (``driver.c``'s ``BS_*``).
BUDGET, FINISHED, FLIPPED, FULL = 0, 1, 2, 3
FAILED, RATES_FAILED, FLIP_FAILED, JACOBIAN_FAILED = -1, -2, -3, -4

_P = ctypes.c_void_p
_I32, _F64 = ctypes.c_int32, ctypes.c_double
#: ``int32 jacobian(t, x, pd, nrowpd)``: the full Jacobian into ``pd`` (column-major, rows
#: ``nrowpd``), ``x`` and ``pd`` addresses; 0, or failed.
JACOBIAN = ctypes.CFUNCTYPE(_I32, _F64, ctypes.c_void_p, ctypes.c_void_p, _I32)

_ARGUMENTS = (
    [_P] * 6  # rates, p, m, calls, flipped, jacobian
    + [_I32, _P, _P, _P, _F64]  # n, y, t, t_old, t_bound
    + [_F64, _P, _I32, _P, _P, _I32, _P, _I32, _I32, _P, _P]  # rtol ... state_ints
    + [_P, _I32, _P, _I32, _I32, _P]  # times, ntimes, store, rows, cols, book
    + [_I32, _F64, _P, _P]  # max_steps, max_seconds, failed_at, steps
)


def _library_path() -> Path | None:
    folder = Path(__file__).resolve().parent
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = folder / f"_library{suffix}"
        if path.exists():
            return path
    return None


def _capsule_pointer(capsule: Any) -> int:
    """The address a PyCapsule holds (scipy's ``__pyx_capi__`` entries name their C signature)."""
    name = ctypes.pythonapi.PyCapsule_GetName
    name.argtypes, name.restype = [ctypes.py_object], ctypes.c_char_p
    pointer = ctypes.pythonapi.PyCapsule_GetPointer
    pointer.argtypes, pointer.restype = [ctypes.py_object, ctypes.c_char_p], ctypes.c_void_p
    return int(pointer(capsule, name(capsule)) or 0)


def _load() -> tuple[Any, str | None]:
    """The library's entry points (the loop, the output writer, the step test), or None and why not."""
    path = _library_path()
    if path is None:
        return None, "the C library was not built (no C compiler when the package was installed)"
    try:
        library = ctypes.CDLL(str(path))
        api = importlib.import_module("scipy.linalg.cython_lapack").__pyx_capi__
        lapack = [_capsule_pointer(api[name]) for name in ("dgetrf", "dgetrs", "dgbtrf", "dgbtrs")]
        setter = library.bs_set_lapack
        setter.argtypes, setter.restype = [_P] * 4, _I32
        if setter(*lapack) != 0:
            return None, "scipy's LAPACK pointers were not found"
        entry = library.bs_lsoda_steps
        entry.argtypes, entry.restype = _ARGUMENTS, _I32
        writer = library.bs_write_outputs
        writer.argtypes, writer.restype = [_P, _I32, _I32, _I32, _P, _P, _I32], None
        test = library.bs_quiet
        test.argtypes, test.restype = [_P, _F64, _P, _P, _P, _P, _P, _P, _I32, _P, _I32, _I32, _P], _I32
    except Exception as error:  # noqa: BLE001 (any failure to load: the binding's path instead)
        return None, f"the C library did not load: {error}"
    return (entry, writer, test), None


_ENTRIES, REASON = _load()
#: Whether the library is here and loaded.
AVAILABLE = _ENTRIES is not None
_ENTRY, _WRITER, _QUIET = _ENTRIES if _ENTRIES is not None else (None, None, None)


def steps(*arguments: Any) -> int:
    """``bs_lsoda_steps`` of ``driver.c`` (the arguments as it takes them; pointers as addresses).
    The routine runs with the GIL released: the native code it calls touches no Python object,
    and a Jacobian given from Python takes the GIL back for its call."""
    assert _ENTRY is not None
    return int(_ENTRY(*arguments))


def quiet(*arguments: Any) -> int:
    """``bs_quiet`` of ``driver.c``: a step's flip test and output notes, as the native code's
    ``quiet`` (1 quiet and noted, 0 flipped, 2 the store full, -1 the flip test failed)."""
    assert _QUIET is not None
    return int(_QUIET(*arguments))


def write_outputs(store: np.ndarray, rows: int, t_eval: np.ndarray, y: np.ndarray) -> None:
    """``bs_write_outputs`` of ``driver.c``: the output times of the first ``rows`` rows of
    ``store`` (:class:`bondstudio.solving.lsoda.Outputs`'), each from its step's Nordsieck
    history, into the columns of ``y`` (n x m), as ``Outputs.write`` does with numpy. Every
    array C-contiguous float64; the store's rows as wide as ``20 + 13 n`` and more."""
    assert _WRITER is not None
    n, m = y.shape
    for array in (store, t_eval, y):
        if array.dtype != np.float64 or not array.flags.c_contiguous:
            raise ValueError("the outputs' arrays must be C-contiguous float64")
    if store.shape[1] < 5 + 20 + 13 * n or rows > store.shape[0] or t_eval.size < m:
        raise ValueError("the store does not hold the histories of these states")
    _WRITER(store.ctypes.data, rows, store.shape[1], n, t_eval.ctypes.data, y.ctypes.data, m)


__all__ = [
    "AVAILABLE",
    "BUDGET",
    "FAILED",
    "FINISHED",
    "FLIPPED",
    "FLIP_FAILED",
    "FULL",
    "JACOBIAN",
    "JACOBIAN_FAILED",
    "RATES_FAILED",
    "REASON",
    "quiet",
    "steps",
    "write_outputs",
]
