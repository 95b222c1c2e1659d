"""CSV text -> a :class:`~bondstudio.model.datasets.Dataset` (issue #16).

What a spreadsheet or a logger writes: comma, semicolon or tab separated, one header row, then
one row per sample. A header may carry its unit as ``angle [rad]`` or ``angle (rad)``; in a file not separated by commas a decimal comma (``3,5``) is read too. The time
column is the one named ``time`` or ``t`` (else the first) unless the caller names it; a time in
``ms`` is converted to seconds. Header names become column names (identifiers, as expressions
read them: ``Torque 1`` -> ``Torque_1``); one that cannot be made into one is refused.

A bad file is refused with a message naming the row (1-based, the header is row 1, as an editor
shows it) and the column: ``row 17, column 'tau': 'abc' is not a number``. The text is only read
as numbers and names; nothing in it is evaluated, and names that reach a page are identifiers.
"""

from __future__ import annotations

import csv
import math
import re

from pydantic import ValidationError

from bondstudio.core.diagnostics import Diagnostic, ModelError
from bondstudio.model.datasets import Dataset

#: Rows of one file at most (the values in all of a document's data sets are bounded as well).
MAX_ROWS = 200_000
#: Columns of one file at most.
MAX_COLUMNS = 64
#: A header cell longer than this is not a name.
MAX_HEADER = 64
#: Names a column may not take: the names an expression reserves, and Python's dunders.
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_UNIT = re.compile(r"^(?P<name>.*?)\s*[\[(](?P<unit>[^\[\]()]*)[\])]\s*$")
#: Seconds in one of each time unit a header may give.
_TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "min": 60.0}
_DELIMITERS = ",;\t"
#: The code of a file refused for its length (an API answers it 413, the rest 422).
TOO_MANY_ROWS = "too-many-rows"


def _refuse(message: str, field: str = "csv", hint: str | None = None, code: str = "bad-csv") -> ModelError:
    return ModelError([Diagnostic(code, message, field=field, hint=hint)])


def _shown(text: str, most: int = 40) -> str:
    """A cell of the file as a message quotes it: printable characters, cut short."""
    text = "".join(ch for ch in text if ch.isprintable())
    return repr(text if len(text) <= most else text[:most] + "...")


def _delimiter(first: str) -> str:
    """The separator of the header row: the one of ``, ; tab`` it holds most of (a comma when
    it holds none: a file of one column)."""
    counts = {d: first.count(d) for d in _DELIMITERS}
    best = max(counts, key=lambda d: counts[d])
    return best if counts[best] else ","


def _name_and_unit(cell: str, index: int) -> tuple[str, str]:
    """A header cell as a column name and its unit (``angle [rad]`` -> ``angle``, ``rad``)."""
    text = cell.strip().lstrip("\ufeff")
    if len(text) > MAX_HEADER:
        raise _refuse(
            f"row 1, column {index + 1}: the header {_shown(text)} is longer than {MAX_HEADER} characters",
            hint="give the column a short name",
        )
    unit = ""
    match = _UNIT.match(text)
    if match and match.group("name"):
        text, unit = match.group("name").strip(), match.group("unit").strip()
    name = re.sub(r"[^A-Za-z0-9_]+", "_", text).strip("_")
    if name and name[0].isdigit():
        name = "c_" + name
    if not name or not _IDENTIFIER.fullmatch(name) or name.startswith("__"):
        raise _refuse(
            f"row 1, column {index + 1}: the header {_shown(cell)} is not a name (letters, digits and _)",
            hint="name each column, e.g. 'time [s]', 'tau [N m]'",
        )
    return name, unit


def _number(cell: str, row: int, column: str, comma: bool) -> float:
    """A cell as a number; with ``comma`` (a file not separated by commas) ``3,5`` is 3.5."""
    text = cell.strip()
    try:
        value = float(text.replace(",", ".") if comma else text)
    except ValueError:
        raise _refuse(f"row {row}, column {column!r}: {_shown(text)} is not a number") from None
    if not math.isfinite(value):
        raise _refuse(f"row {row}, column {column!r}: {_shown(text)} is not a finite number")
    return value


def parse_csv(
    text: str,
    name: str,
    time: str | None = None,
    units: dict[str, str] | None = None,
    *,
    source: str = "",
    max_rows: int = MAX_ROWS,
) -> Dataset:
    """Read CSV text into a data set named ``name`` (the name is the caller's to check).

    ``time`` names the time column (by its name as made an identifier, or as written);
    ``units`` gives or overrides columns' units (``{"tau": "N m"}``). Raises ModelError
    (code ``bad-csv``) naming the row and column of the first fault."""
    if not _IDENTIFIER.fullmatch(name) or len(name) > MAX_HEADER or name.startswith("__"):
        raise _refuse(f"name: {_shown(name)} is not a data set name (letters, digits and _)", field="name")
    units = dict(units or {})
    lines = text.splitlines()
    while lines and not lines[-1].strip():
        lines.pop()
    if not lines or not lines[0].strip():
        raise _refuse("the file is empty: it needs a header row and at least one row of numbers")
    if len(lines) - 1 > max_rows:
        raise _refuse(
            f"the file has {len(lines) - 1} rows of data, more than the limit of {max_rows}",
            hint="resample it more coarsely, or split it",
            code=TOO_MANY_ROWS,
        )
    delimiter = _delimiter(lines[0])
    reader = csv.reader(lines, delimiter=delimiter, skipinitialspace=True)
    header = next(reader)
    if len(header) > MAX_COLUMNS:
        raise _refuse(f"row 1: {len(header)} columns, more than the limit of {MAX_COLUMNS}")
    names: list[str] = []
    header_units: dict[str, str] = {}
    for i, cell in enumerate(header):
        column, unit = _name_and_unit(cell, i)
        if column in names:
            raise _refuse(f"row 1, column {i + 1}: the name {column!r} is used twice", hint="rename one of them")
        names.append(column)
        header_units[column] = unit
    written = {cell.strip(): n for cell, n in zip(header, names)}
    if time is not None:
        time_name = written.get(time, time)
        if time_name not in names:
            raise _refuse(f"time: the file has no column {_shown(time)} (it has: {', '.join(names)})", field="time")
    else:
        time_name = next((n for n in names if n.lower() in ("time", "t")), names[0])
    if len(names) < 2:
        raise _refuse("row 1: the file has only a time column; it needs at least one column of values")
    for column in units:
        if column not in names:
            raise _refuse(f"units: the file has no column {_shown(column)}", field=f"units.{column[:40]}")
    header_units.update(units)
    time_unit = header_units.get(time_name, "") or "s"
    scale = _TIME_UNITS.get(time_unit)
    if scale is None:
        raise _refuse(
            f"row 1, column {time_name!r}: the time unit {_shown(time_unit)} is not one of {', '.join(_TIME_UNITS)}",
            hint="write the time in s or ms",
        )
    columns: dict[str, list[float]] = {n: [] for n in names}
    for row_number, row in enumerate(reader, start=2):
        if not any(cell.strip() for cell in row):
            continue  # (a blank line between rows)
        if len(row) != len(names):
            what = "short" if len(row) < len(names) else "long"
            raise _refuse(
                f"row {row_number}: {len(row)} cells for {len(names)} columns (the row is too {what})",
                hint="every row has one number per column",
            )
        for cell, column in zip(row, names):
            columns[column].append(_number(cell, row_number, column, delimiter != ","))
        times = columns[time_name]
        if len(times) > 1 and not times[-1] > times[-2]:
            raise _refuse(
                f"row {row_number}, column {time_name!r}: time {times[-1]:g} is not after {times[-2]:g}",
                hint="the rows must be in order of time, each time once",
            )
    if not columns[time_name]:
        raise _refuse("the file has a header but no rows of numbers")
    try:
        return Dataset.model_validate(
            {
                "source": source,
                "time": [t * scale for t in columns[time_name]],
                "columns": {
                    n: {"unit": header_units[n][:64], "values": v} for n, v in columns.items() if n != time_name
                },
            }
        )
    except ValidationError as exc:  # (a scaled time that no longer increases: 1e-320 ms)
        raise _refuse(f"the data are not a table: {exc.errors()[0]['msg']}") from None


__all__ = ["MAX_COLUMNS", "MAX_ROWS", "TOO_MANY_ROWS", "parse_csv"]
