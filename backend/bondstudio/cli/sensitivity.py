"""``bondstudio sensitivity``: which parameter moves which output, ranked, as text or JSON.

    bondstudio sensitivity MODEL --output NAME [--vary PARAM ...] [--set NAME=VALUE]
                           [--step H] [--format json|text]

The answer is the one of ``POST /api/sensitivity`` (``--format json``), or for people, per output,
the varied parameters ranked by how much of the output's scale they move (the RMS over the run of
``p dy/dp / max|y|``), with the largest normalised sensitivity ``|(p / y) dy/dp|`` and when.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from typing import Any

from bondstudio.core.diagnostics import ModelError


def add_parser(sub: Any, run: Callable[[argparse.Namespace], int]) -> None:
    """The ``sensitivity`` subcommand on the ``bondstudio`` parser's subparsers; ``run`` runs it."""
    sen = sub.add_parser("sensitivity", help="normalised parameter sensitivities of outputs, ranked")
    sen.add_argument("model")
    sen.add_argument(
        "--output", action="append", default=[], required=True, metavar="NAME", help="a result series (repeat)"
    )
    sen.add_argument(
        "--vary",
        action="append",
        default=None,
        metavar="PARAM",
        help="a parameter to vary (repeat; default: every parameter given as a number)",
    )
    sen.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="override a parameter")
    sen.add_argument("--step", type=float, default=1e-3, help="relative step of the central differences (1e-3)")
    sen.add_argument("--format", choices=["text", "json"], default="text")
    sen.set_defaults(func=run)


def cmd_sensitivity(
    args: argparse.Namespace,
    load: Callable[[str], Any],
    parse_set: Callable[[list[str]], dict[str, float]],
    report: Callable[[Any, Any], None],
) -> int:
    """Compute and print; exit 1 (``report`` puts the diagnostics on standard error) when it cannot."""
    from bondstudio.analyses.sensitivity import sensitivity, simulation_runner

    try:
        doc = load(args.model)
        found = sensitivity(
            doc, args.output, simulation_runner(doc), vary=args.vary, parameters=parse_set(args.set), step=args.step
        )
    except ModelError as exc:
        print(f"{args.model}: cannot compute the sensitivities", file=sys.stderr)
        report(exc.diagnostics, sys.stderr)
        return 1
    data = found.to_dict()
    if args.format == "json":
        print(json.dumps(data))
    else:
        sys.stdout.write(as_text(data))
    return 0


def as_text(data: dict[str, Any]) -> str:
    """The ranking of each output as an aligned table, then the notes."""
    lines = []
    width = max([len(p) for p in data["parameters"]] + [9])
    for output in data["outputs"]:
        lines.append(f"{output}: parameters by their effect (score: RMS of p dy/dp / max|y|)")
        lines.append(f"  {'parameter':<{width}}  {'value':>12}  {'score':>10}  {'peak |S|':>10}  {'at t':>10}")
        for row in data["ranking"][output]:
            peak = "-" if row["peak"] is None else f"{row['peak']:.4g}"
            when = "-" if row["peak_t"] is None else f"{row['peak_t']:.4g}"
            value = data["values"][row["parameter"]]
            lines.append(
                f"  {row['parameter']:<{width}}  {value:>12.6g}  {row['score']:>10.4g}  {peak:>10}  {when:>10}"
            )
        lines.append("")
    for note in data["notes"]:
        lines.append(f"note: {note['message']}")
    lines.append(f"{data['runs']} runs")
    return "\n".join(lines) + "\n"
