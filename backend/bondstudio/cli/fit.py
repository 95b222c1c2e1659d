"""``bondstudio fit``: fit a model's parameters to measured data in a CSV file.

    bondstudio fit MODEL --data FILE.csv|DATASET --fit k --fit b[:MIN:MAX[:START]] --match K.q=x
                   [--match SERIES=COLUMN[*WEIGHT]] [--window T0:T1] [--set NAME=VALUE]
                   [--time COLUMN] [--max-evaluations N] [--format text|json]

The CSV is read as a data set is (``bondstudio.model.csvdata``: a header row, a time column ``t``
or ``time`` unless ``--time`` names another, units in the header, ms converted; a bad cell is
refused naming its row and column). A ``--fit`` without bounds takes the parameter's slider range
(``min``/``max`` in the model), else a decade either side of its value. The answer is the one
of ``GET /api/fits/{id}`` (``--format json``), or for people the values with their standard
errors, the correlations, the residuals and, in words, what the data cannot fix.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from bondstudio.core.diagnostics import Diagnostic, ModelError


def add_parser(sub: Any, run: Callable[[argparse.Namespace], int]) -> None:
    """The ``fit`` subcommand, on the ``bondstudio`` parser's subparsers; ``run`` runs it."""
    fit = sub.add_parser("fit", help="fit parameters to measured data (a CSV): values, std, correlations")
    fit.add_argument("model")
    fit.add_argument(
        "--data",
        required=True,
        metavar="FILE.csv",
        help="the measurements: a header row, a time column (or a data set of the model)",
    )
    fit.add_argument(
        "--time", default=None, metavar="COLUMN", help="the time column (default: t or time, else the first)"
    )
    fit.add_argument(
        "--fit",
        action="append",
        default=[],
        metavar="NAME[:MIN:MAX[:START]]",
        help="a parameter to fit, with its bounds (default: its slider range) and start",
    )
    fit.add_argument(
        "--match",
        action="append",
        default=[],
        metavar="SERIES=COLUMN[*WEIGHT]",
        help="a result series that must match a column of the data",
    )
    fit.add_argument("--window", default=None, metavar="T0:T1", help="fit only the measured times from T0 to T1")
    fit.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="hold a parameter at a value")
    fit.add_argument("--max-evaluations", type=int, default=200, help="runs of the model at most (default 200)")
    fit.add_argument("--format", choices=["text", "json"], default="text")
    fit.set_defaults(func=run)


def _bad(option: str, message: str) -> ModelError:
    return ModelError([Diagnostic("bad-option", f"{option}: {message}", field=option.lstrip("-"))])


def _number(option: str, item: str, text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise _bad(option, f"{item!r}: {text!r} is not a number") from None


def parse_fit(item: str, doc: Any) -> Any:
    """``NAME[:MIN:MAX[:START]]`` as a FitParameter (bounds from the model's slider range, else a
    decade either side of a positive value)."""
    from bondstudio.analyses.fitting import FitParameter

    name, *rest = item.split(":")
    if name not in doc.parameters:
        known = ", ".join(doc.parameters) or "none"
        raise _bad("--fit", f"{item!r}: the model has no parameter {name!r} (it has: {known})")
    if len(rest) not in (0, 2, 3):
        raise _bad("--fit", f"{item!r}: write NAME, NAME:MIN:MAX or NAME:MIN:MAX:START")
    numbers = [_number("--fit", item, t) for t in rest]
    p = doc.parameters[name]
    value = p.value if isinstance(p.value, (int, float)) else None
    if numbers:
        lo, hi = numbers[0], numbers[1]
    elif p.min is not None and p.max is not None:
        lo, hi = float(p.min), float(p.max)
    elif value is not None and value > 0:
        lo, hi = value / 10, value * 10
    else:
        raise _bad("--fit", f"{item!r}: give the bounds (NAME:MIN:MAX): {name} has no slider range")
    start = numbers[2] if len(numbers) == 3 else None
    if start is None and value is not None and lo <= value <= hi:
        start = float(value)
    return FitParameter(name, lo, hi, start)


def parse_match(item: str) -> Any:
    """``SERIES=COLUMN[*WEIGHT]`` as a Match."""
    from bondstudio.analyses.fitting import Match

    series, sep, rest = item.partition("=")
    if not sep or not series or not rest:
        raise _bad("--match", f"{item!r}: write SERIES=COLUMN (K.q=x), or SERIES=COLUMN*WEIGHT")
    column, star, weight = rest.partition("*")
    return Match(series.strip(), column.strip(), _number("--match", item, weight) if star else 1.0)


def parse_window(text: str | None) -> tuple[float | None, float | None]:
    if text is None:
        return (None, None)
    t0, sep, t1 = text.partition(":")
    if not sep:
        raise _bad("--window", f"{text!r}: write T0:T1 (either may be left out: 0.5: or :2)")
    return (
        _number("--window", text, t0) if t0.strip() else None,
        _number("--window", text, t1) if t1.strip() else None,
    )


def read_data(path: str, time: str | None, doc: Any) -> Any:
    """The CSV file as fit data (its columns by the names the data set gives them), or the
    model's data set of that name when there is no such file."""
    from bondstudio.analyses.fitting import Data, data_of_dataset
    from bondstudio.model.csvdata import parse_csv

    if not Path(path).exists() and path in (getattr(doc, "datasets", None) or {}):
        return data_of_dataset(doc, path)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise _bad("--data", f"cannot read {path}: {exc}") from None
    dataset = parse_csv(text, "data", time=time, source=Path(path).name)
    return Data(tuple(dataset.time), {name: tuple(col.values) for name, col in dataset.columns.items()})


def cmd_fit(
    args: argparse.Namespace,
    load: Callable[[str], Any],
    parse_set: Callable[[list[str]], dict[str, float]],
    report: Callable[[Any, Any], None],
) -> int:
    """Fit and print; exit 1 (``report`` puts the diagnostics on standard error) when it cannot,
    2 when the fit stopped before it converged."""
    from bondstudio.analyses.fitting import Fit, FitStopped, fit

    try:
        doc = load(args.model)
        if not args.fit:
            raise _bad("--fit", "name one or more parameters to fit")
        if not args.match:
            raise _bad("--match", "name one or more SERIES=COLUMN to match")
        spec = Fit(
            doc,
            [parse_fit(item, doc) for item in args.fit],
            [parse_match(item) for item in args.match],
            read_data(args.data, args.time, doc),
            window=parse_window(args.window),
            overrides=parse_set(args.set),
            max_evaluations=args.max_evaluations,
        )
        result = fit(spec)
    except ModelError as exc:
        print(f"{args.model}: cannot fit", file=sys.stderr)
        report(exc.diagnostics, sys.stderr)
        return 1
    except FitStopped as exc:
        print(f"{args.model}: {exc}", file=sys.stderr)
        return 2
    data = result.to_dict()
    if args.format == "json":
        print(json.dumps(data))
    else:
        sys.stdout.write(as_text(data))
    return 0 if result.success else 2


def as_text(data: dict[str, Any]) -> str:
    """The fit for people: values +- std, correlations, residuals, what the data cannot fix."""
    names = list(data["parameters"])
    width = max(len("parameter"), *(len(n) for n in names))
    lines = [f"{'parameter':<{width}}  {'value':>12}    {'std':>10}  {'rel.':>9}  scale"]
    for name in names:
        value, std = data["parameters"][name], data["std"][name]
        rel = f"{abs(std / value) * 100:7.3g} %" if std is not None and value else f"{'-':>9}"
        shown = f"{std:10.4g}" if std is not None else f"{'unknown':>10}"
        lines.append(f"{name:<{width}}  {value:12.6g} +- {shown}  {rel}  {data['scales'][name]}")
    if len(names) > 1:
        lines.append("correlation:")
        lines.append(" " * (width + 2) + "".join(f"{n:>10}" for n in names))
        for name, row in zip(names, data["correlation"]):
            lines.append(f"  {name:<{width}}" + "".join(f"{'-':>10}" if c is None else f"{c:10.3f}" for c in row))
    lines.append(f"cost: {data['cost']:.6g} (1/2 the sum of squared weighted residuals)")
    for match, rms in data["rms"].items():
        lines.append(f"residual RMS {match}: {rms:.4g}")
    lines.append(f"evaluations: {data['evaluations']}, iterations: {data['iterations']}: {data['message']}")
    for note in data["identifiability"]:
        lines.append(f"note: {note['message']}")
    return "\n".join(lines) + "\n"
