"""``bondstudio linearize``: a model about an operating point, as text or JSON, with a Bode PNG.

    bondstudio linearize MODEL --input ID --output NAME [--at-t T | --equilibrium]
                         [--set NAME=VALUE] [--bode F.png] [--format json|text]

The answer is the one of ``POST /api/linearize`` (``--format json``), or for people its states,
A, eigenvalues, modes (Hz, rad/s, damping, the states taking part), each pair's poles, zeros and
gain, the time scales and the notes.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from bondstudio.core.diagnostics import ModelError


def add_parser(sub: Any, run: Callable[[argparse.Namespace], int]) -> None:
    """The ``linearize`` subcommand, on the ``bondstudio`` parser's subparsers; ``run`` runs it
    (``cmd_linearize`` with the command's loader and diagnostics printer)."""
    lin = sub.add_parser("linearize", help="linearise a model: A, B, C, D, modes, transfer functions, Bode")
    lin.add_argument("model")
    lin.add_argument("--input", action="append", default=[], metavar="ID", help="a source (Se, Sf) taken as input")
    lin.add_argument("--output", action="append", default=[], metavar="NAME", help="a series taken as output")
    at = lin.add_mutually_exclusive_group()
    at.add_argument("--at-t", type=float, default=None, metavar="T", help="the state at time T of a run")
    at.add_argument("--equilibrium", action="store_true", help="the equilibrium, sources held at t = 0")
    lin.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="override a parameter")
    lin.add_argument("--start", type=float, default=None, help="lowest frequency of the Bode plot, rad/s")
    lin.add_argument("--stop", type=float, default=None, help="highest frequency, rad/s")
    lin.add_argument("--count", type=int, default=200, help="frequencies (default 200)")
    lin.add_argument("--bode", default=None, metavar="FILE.png", help="draw the Bode plot of each pair to a PNG")
    lin.add_argument("--format", choices=["text", "json"], default="text")
    lin.set_defaults(func=run)


def cmd_linearize(
    args: argparse.Namespace,
    load: Callable[[str], Any],
    parse_set: Callable[[list[str]], dict[str, float]],
    report: Callable[[Any, Any], None],
) -> int:
    """Linearise and print; exit 1 (``report`` puts the diagnostics on standard error) when it cannot."""
    from bondstudio.analyses.linearize import FrequencyGrid, OperatingPoint, linearize

    try:
        doc = load(args.model)
        at = OperatingPoint(0.0, True) if args.equilibrium else OperatingPoint(args.at_t or 0.0)
        lin = linearize(
            doc,
            parameters=parse_set(args.set),
            inputs=args.input,
            outputs=args.output,
            at=at,
            frequencies=FrequencyGrid(args.start, args.stop, args.count),
        )
        data = lin.to_dict()
    except ModelError as exc:
        print(f"{args.model}: cannot linearise", file=sys.stderr)
        report(exc.diagnostics, sys.stderr)
        return 1
    if args.format == "json":
        print(json.dumps(data))
    else:
        sys.stdout.write(as_text(data))
    if args.bode:
        draw_bode(data, args.bode, doc.name)
    return 0


def _complex(z: list[float]) -> str:
    re, im = z
    return f"{re:.6g}" if im == 0 else f"{re:.6g} {'+' if im > 0 else '-'} {abs(im):.6g}j"


def _matrix(name: str, rows: list[list[float]]) -> list[str]:
    if not rows or not rows[0]:
        return [f"{name}: (empty)"]
    return [f"{name}:"] + ["  " + "  ".join(f"{v:12.5g}" for v in row) for row in rows]


def as_text(data: dict[str, Any]) -> str:
    """The linearisation for people."""
    lines = [f"operating point: t = {data['at']['t']:g} s", "states: " + ", ".join(data["states"])]
    lines += [f"  {s} = {v:.6g}" for s, v in data["at"]["state"].items()]
    for name in ("A", "B", "C", "D"):
        lines += _matrix(name, data[name])
    lines.append("eigenvalues: " + ", ".join(_complex(z) for z in data["eigenvalues"]))
    lines.append("modes:  frequency (Hz)  (rad/s)   damping   states taking part")
    for mode in data["modes"]:
        share = sorted(mode["participation"].items(), key=lambda kv: -kv[1])
        top = ", ".join(f"{s} {p:.0%}" for s, p in share if p >= 0.1)
        damping = "-" if mode["damping"] is None else f"{mode['damping']:.4g}"
        lines.append(f"  {mode['frequency'] / 6.283185307179586:14.5g}  {mode['frequency']:9.5g}  {damping:>8}   {top}")
    for resp in data["responses"]:
        lines.append(f"{resp['output']} / {resp['input']}: gain {resp['gain']:.6g}")
        lines.append("  poles: " + ", ".join(_complex(p) for p in resp["poles"]))
        lines.append("  zeros: " + (", ".join(_complex(z) for z in resp["zeros"]) or "none"))
    scales = data["time_scales"]
    if scales["slowest"] is not None:
        lines.append(f"time scales: slowest {scales['slowest']:.4g} s, fastest {scales['fastest']:.4g} s")
    for note in data["notes"]:
        lines.append(f"note: [{note['code']}] {note['message']}")
    return "\n".join(lines) + "\n"


def draw_bode(data: dict[str, Any], path: str | Path, title: str) -> None:
    """Magnitude (dB) and phase (degrees) of every input/output pair over log frequency, to a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, (mag, phase) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    w = np.asarray(data["frequency"], dtype=float)
    for resp in data["responses"]:
        label = f"{resp['output']} / {resp['input']}"
        magnitude = np.asarray([np.nan if v is None else v for v in resp["magnitude"]], dtype=float)
        with np.errstate(divide="ignore"):
            mag.semilogx(w, 20 * np.log10(magnitude), label=label, linewidth=1.6)
        phase.semilogx(w, [np.nan if v is None else v for v in resp["phase"]], label=label, linewidth=1.6)
    mag.set_ylabel("magnitude [dB]")
    phase.set_ylabel("phase [deg]")
    phase.set_xlabel("angular frequency [rad/s]")
    for ax in (mag, phase):
        ax.grid(True, which="both", alpha=0.3)
    if data["responses"]:
        mag.legend(fontsize=9, loc="best")
    fig.suptitle(f"{title}: Bode plot", fontsize=12)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
