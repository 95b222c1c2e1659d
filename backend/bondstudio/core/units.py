"""Unit text read safely: a unit's dimension, a value written with a unit, dimensions for people.

Units are hostile text (a model's parameter units, a value typed as ``"10 mm"``). They are read
by pint's own parser (a tokenizer and a tree it evaluates with unit arithmetic only, never
Python's ``eval``), after a bound on their length and a whitelist of characters: letters,
digits, spaces, ``* / ^ ( ) . - _`` and the unit signs people type (``· ² ³ µ Ω °``); an exponent
is at most two digits, so ``m^99999999999`` is refused before pint sees it.

A *dimension* is a tuple of the exponents of the SI base quantities, each counted in 24ths (so
that square roots and cube roots stay exact integers, and adding them is cheap: a 10,000-bond
graph adds some 100,000), ``DIMENSIONLESS`` for a pure number; the radian is dimensionless, as in
SI (``N m/rad`` is ``N m``).
"""

from __future__ import annotations

import math
import re
import threading
from fractions import Fraction
from functools import lru_cache
from typing import Any

#: The SI base quantities, in the order of a dimension's exponents.
BASES = ("[mass]", "[length]", "[time]", "[current]", "[temperature]", "[substance]", "[luminosity]")
_SYMBOLS = ("kg", "m", "s", "A", "K", "mol", "cd")

#: An exponent of 1 in a Dimension (exponents are counted in 24ths).
SCALE = 24
Dimension = tuple[int, ...]
DIMENSIONLESS: Dimension = (0,) * len(BASES)

#: The longest unit text read (``kg·m²/(s²·A)`` is 12 characters).
MAX_UNIT_LENGTH = 64
_ALLOWED = re.compile(r"[A-Za-z0-9 *·/^().\-_²³µΩ°%]*")
_EXPONENT = re.compile(r"(\*\*|\^)\s*\(?\s*-?\s*(\d+)\s*\)?")
_CHAINED = re.compile(r"(\*\*|\^)\s*\(?\s*-?\s*\d+\s*\)?\s*(\*\*|\^)")
_NUMBER = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*")
#: What a dimensionless unit may be written as.
_NONE = frozenset({"-", "1", "%", "rad", "radian", "radians"})


class UnitError(ValueError):
    """Unit text that is not a unit: what is wrong, for a message that quotes it."""


_LOCK = threading.Lock()
_REGISTRY: Any = None


def _registry() -> Any:
    """pint's registry, made once (about 0.7 s) on first use."""
    global _REGISTRY
    with _LOCK:
        if _REGISTRY is None:
            import pint  # a unit library that knows thousands of units and their prefixes

            _REGISTRY = pint.UnitRegistry(autoconvert_offset_to_baseunit=True, cache_folder=None)
        return _REGISTRY


def _clean(text: str) -> str:
    """Unit text as pint's parser reads it, or UnitError for text outside the whitelist.

    Numbers are what could make pint's arithmetic run away (``9^9^9`` is a 370-million-digit
    integer): the only numbers allowed are exponents of at most two digits, never raised again,
    and a bare ``1`` (``1/s``)."""
    if len(text) > MAX_UNIT_LENGTH:
        raise UnitError(f"longer than {MAX_UNIT_LENGTH} characters")
    if not _ALLOWED.fullmatch(text):
        bad = next(c for c in text if not _ALLOWED.fullmatch(c))
        raise UnitError(f"the character {bad!r} is not part of a unit")
    cleaned = (
        text.replace("·", "*")
        .replace("²", "^2")
        .replace("³", "^3")
        .replace("µ", "u")
        .replace("Ω", "ohm")
        .replace("°", "degree")
        .replace("%", "percent")
    )
    for match in _EXPONENT.finditer(cleaned):
        if len(match.group(2)) > 2:
            raise UnitError("an exponent has more than two digits")
    if _CHAINED.search(cleaned):
        raise UnitError("an exponent is raised to a power again")
    rest = _EXPONENT.sub(" ", cleaned)
    if any(number != "1" for number in re.findall(r"\d+", rest)):
        raise UnitError("a unit holds no numbers but exponents (m^2) and 1 (1/s)")
    return cleaned


@lru_cache(maxsize=1024)
def _parsed(text: str) -> tuple[Dimension, float]:
    """The dimension of a unit and its factor to the SI base units, or UnitError."""
    stripped = text.strip()
    if stripped in _NONE:
        return DIMENSIONLESS, 0.01 if stripped == "%" else 1.0
    cleaned = _clean(stripped)
    ureg = _registry()
    try:
        unit = ureg.parse_units(cleaned)
        quantity = ureg.Quantity(1.0, unit).to_base_units()
        zero = ureg.Quantity(0.0, unit).to_base_units().magnitude
    except Exception as exc:  # pint raises many kinds (undefined unit, syntax, offset units)
        raise UnitError(_reason(exc)) from None
    dims = unit.dimensionality
    unknown = [k for k in dims if k not in BASES]
    if unknown:
        raise UnitError(f"it is a quantity of {unknown[0]}, not of the SI base quantities")
    if zero != 0:
        raise UnitError("it is a scale with an offset (degC, degF): write the unit of a difference, K")
    factor = float(quantity.magnitude)
    if not math.isfinite(factor) or factor == 0:
        raise UnitError("its size is out of range")
    exponents = [Fraction(dims.get(b, 0)).limit_denominator(SCALE) * SCALE for b in BASES]
    if any(e.denominator != 1 for e in exponents):
        raise UnitError(f"an exponent is not a multiple of 1/{SCALE}")
    return tuple(int(e) for e in exponents), factor


def _reason(exc: Exception) -> str:
    name = type(exc).__name__
    if name == "UndefinedUnitError":
        return "it names a unit pint does not know"
    if name in ("DefinitionSyntaxError", "TokenError", "SyntaxError"):
        return "it is not written as a unit"
    return "it is not a unit"


def dimension(text: str) -> Dimension:
    """The dimension of a unit's text (``"N m"`` -> kg m² s⁻²), or UnitError saying why not."""
    return _parsed(text)[0]


def si_factor(text: str) -> float:
    """What one of the unit is in SI base units (``"mm"`` -> 0.001)."""
    return _parsed(text)[1]


def value_with_unit(text: str) -> tuple[float, str] | None:
    """``"10 mm"`` -> (10.0, "mm"): a number followed by unit text, or None for anything else
    (an expression, a bare number)."""
    match = _NUMBER.fullmatch(text)
    if match is None or not match.group(2) or not re.match(r"[A-Za-zµΩ°%(]", match.group(2)):
        return None
    return float(match.group(1)), match.group(2)


def convert(value: float, unit: str, to: str) -> float:
    """A value in ``unit`` in the unit ``to`` (same dimension), or UnitError naming both."""
    try:
        have = dimension(unit)
    except UnitError as exc:
        raise UnitError(f"{unit!r}: {exc}") from None
    try:
        want = dimension(to)
    except UnitError as exc:
        raise UnitError(f"the unit {to!r}: {exc}") from None
    if have != want:
        raise UnitError(f"{unit!r} is {show(have)}, not {show(want)} as {to!r} is")
    return value * si_factor(unit) / si_factor(to)


def base_unit(dim: Dimension) -> str:
    """The SI base units of a dimension, as pint reads them (``kg*m^2/s^2``)."""
    num = [_power(s, e) for s, e in zip(_SYMBOLS, dim, strict=True) if e > 0]
    den = [_power(s, -e) for s, e in zip(_SYMBOLS, dim, strict=True) if e < 0]
    text = "*".join(num) or "1"
    return text + ("/" + "/".join(den) if den else "")


def _power(symbol: str, scaled: int) -> str:
    e = Fraction(scaled, SCALE)
    return symbol if e == 1 else f"{symbol}^{e}" if e.denominator == 1 else f"{symbol}^({e})"


def mul(a: Dimension, b: Dimension) -> Dimension:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4], a[5] + b[5], a[6] + b[6])


def div(a: Dimension, b: Dimension) -> Dimension:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3], a[4] - b[4], a[5] - b[5], a[6] - b[6])


def power(a: Dimension, n: Fraction) -> Dimension | None:
    """``a`` to the power n, or None when an exponent would not be a whole number of 24ths."""
    out = [x * n for x in a]
    if any(e.denominator != 1 for e in out):
        return None
    return tuple(int(e) for e in out)


def _dim(**exponents: int) -> Dimension:
    return tuple(SCALE * exponents.get(s, 0) for s in _SYMBOLS)


#: Named dimensions, as messages show them (mechanics first: N·m rather than J).
NAMED: dict[Dimension, str] = {
    DIMENSIONLESS: "1",
    _dim(kg=1): "kg",
    _dim(m=1): "m",
    _dim(s=1): "s",
    _dim(A=1): "A",
    _dim(s=-1): "1/s",
    _dim(m=1, s=-1): "m/s",
    _dim(m=1, s=-2): "m/s²",
    _dim(kg=1, m=1, s=-2): "N",
    _dim(kg=1, m=2, s=-2): "N·m",
    _dim(kg=1, m=2, s=-3): "W",
    _dim(kg=1, m=1, s=-1): "N·s",
    _dim(kg=1, m=2, s=-1): "N·m·s",
    _dim(kg=1, m=2): "kg·m²",
    _dim(kg=1, s=-2): "N/m",
    _dim(kg=1, s=-1): "N·s/m",
    _dim(kg=-1, s=2): "m/N",
    _dim(kg=-1, m=-2, s=2): "1/(N·m)",
    _dim(kg=1, m=-1, s=-2): "Pa",
    _dim(m=3): "m³",
    _dim(m=3, s=-1): "m³/s",
    _dim(kg=1, m=-4, s=-1): "Pa·s/m³",
    _dim(kg=1, m=2, s=-3, A=-1): "V",
    _dim(kg=1, m=2, s=-3, A=-2): "Ω",
    _dim(s=1, A=1): "C",
    _dim(kg=-1, m=-2, s=4, A=2): "F",
    _dim(kg=1, m=2, s=-2, A=-2): "H",
    _dim(kg=1, m=2, s=-2, A=-1): "Wb",
}


def show(dim: Dimension) -> str:
    """A dimension for people: its name (``N·m``) or its SI base units (``kg·m²/s³``)."""
    named = NAMED.get(dim)
    if named is not None:
        return named
    return base_unit(dim).replace("*", "·").replace("^2", "²").replace("^3", "³")


__all__ = [
    "DIMENSIONLESS",
    "MAX_UNIT_LENGTH",
    "Dimension",
    "UnitError",
    "base_unit",
    "convert",
    "dimension",
    "div",
    "mul",
    "power",
    "show",
    "si_factor",
    "value_with_unit",
]
