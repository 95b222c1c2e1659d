"""The ``bondstudio`` command: serve the app, check a model, simulate a model, linearise one
(cli/linearize.py), manage accounts (cli/users.py)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from bondstudio.core.diagnostics import ModelError


def _load(path: str):
    from bondstudio.model import load_document

    return load_document(path)


def _print_diagnostics(diagnostics, out) -> None:
    for d in diagnostics:
        where = []
        if d.elements:
            where.append("elements " + ", ".join(d.elements))
        if d.bonds:
            where.append("bonds " + ", ".join(d.bonds))
        if d.field:
            where.append("field " + d.field)
        print(f"  {d.severity}: [{d.code}] {d.message}", file=out)
        if where:
            print(f"      at: {'; '.join(where)}", file=out)
        if d.hint:
            print(f"      hint: {d.hint}", file=out)


def cmd_check(args: argparse.Namespace) -> int:
    """Print causality, state equations and diagnostics; exit 1 on an invalid model."""
    from bondstudio.pipeline.analysis import analyze

    try:
        doc = _load(args.model)
    except ModelError as exc:
        print(f"{args.model}: invalid model document", file=sys.stderr)
        _print_diagnostics(exc.diagnostics, sys.stderr)
        return 1
    analysis = analyze(doc)
    print(f"model: {doc.name}")
    if analysis.causal is not None:
        print("causality (end bearing the causal stroke):")
        for bond in doc.bonds:
            stroke = analysis.causal.strokes.get(bond.id)
            at = {"from": bond.from_, "to": bond.to}.get(stroke, "?") if stroke else "unassigned"
            print(f"  {bond.id}: {bond.from_} -> {bond.to}  stroke at {stroke or '-'} ({at})")
        for el, kind in analysis.causal.storage.items():
            print(f"  {el}: {kind} causality")
    if analysis.system is not None:
        equations, definitions = analysis.system.latex
        print("states: " + ", ".join(s.name for s in analysis.system.states))
        print("state equations:")
        for eq in equations:
            print(f"  {eq['latex']}")
        if definitions:
            print("where:")
            for d in definitions:
                print(f"  {d['latex']}")
    if analysis.diagnostics:
        print("diagnostics:")
        _print_diagnostics(analysis.diagnostics, sys.stdout)
    else:
        print("diagnostics: none")
    return 0 if analysis.ok else 1


def _parse_set(items: list[str]) -> dict[str, float]:
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep:
            raise SystemExit(f"--set {item!r}: write NAME=VALUE")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise SystemExit(f"--set {item!r}: {value!r} is not a number") from None
    return out


class _BadData(Exception):
    """A ``--data`` file that cannot be read as a data set: what to print, before exit 2."""

    def __init__(self, where: str, diagnostics):
        super().__init__(where)
        self.where = where
        self.diagnostics = diagnostics


def _with_data(doc, items: list[str]):
    """The document with each ``--data NAME=FILE.csv`` added, or replacing the data set of that
    name (whose interpolation, outside rule and description it keeps: the measurements change,
    not how the model reads them)."""
    if not items:
        return doc
    from bondstudio.core.diagnostics import Diagnostic
    from bondstudio.model import parse_document
    from bondstudio.model.csvdata import parse_csv

    data = doc.to_json_dict()
    datasets = data.setdefault("datasets", {})
    for item in items:
        name, sep, file = item.partition("=")
        name = name.strip()
        if not sep or not name or not file:
            raise _BadData(f"--data {item!r}", [Diagnostic("bad-option", "write --data NAME=FILE.csv")])
        try:
            text = Path(file).read_text(encoding="utf-8-sig")
        except (OSError, UnicodeError) as exc:
            reason = exc.strerror if isinstance(exc, OSError) else "not UTF-8 text"
            raise _BadData(file, [Diagnostic("unreadable", f"{file}: {reason}")]) from None
        try:
            table = parse_csv(text, name, source=Path(file).name).model_dump(mode="json")
        except ModelError as exc:
            raise _BadData(file, exc.diagnostics) from None
        old = datasets.get(name, {})
        datasets[name] = {**table, **{k: old[k] for k in ("interpolation", "outside", "description") if k in old}}
    try:
        return parse_document(data)
    except ModelError as exc:  # (a name that is an element's, say)
        raise _BadData("--data", exc.diagnostics) from None


def _series_units(doc) -> dict[str, str] | None:
    """Each series' unit for the CSV header (``thetaA [rad]``), from the unit check's bonds."""
    from bondstudio.pipeline.analysis import analyze
    from bondstudio.pipeline.units import series_units

    graph = analyze(doc).graph
    return series_units(graph, doc.domain) if graph is not None else None


def cmd_simulate(args: argparse.Namespace) -> int:
    from bondstudio.solving.simulate import simulate

    try:
        doc = _load(args.model)
        doc = _with_data(doc, args.data)
    except _BadData as exc:
        print(f"{exc.where}: cannot read the data", file=sys.stderr)
        _print_diagnostics(exc.diagnostics, sys.stderr)
        return 2
    except ModelError as exc:
        print(f"{args.model}: cannot simulate", file=sys.stderr)
        _print_diagnostics(exc.diagnostics, sys.stderr)
        return 1
    try:
        result = simulate(
            doc,
            parameters=_parse_set(args.set),
            t_end=args.t_end,
            points=args.points,
            method=args.method,
            rtol=args.rtol,
            atol=args.atol,
            max_step=args.max_step,
        )
    except ModelError as exc:
        print(f"{args.model}: cannot simulate", file=sys.stderr)
        _print_diagnostics(exc.diagnostics, sys.stderr)
        return 1
    text = result.to_csv(_series_units(doc)) if args.format == "csv" else json.dumps(result.to_dict(result.columns))
    # With --plot alone only the picture is asked for; `--out -` puts the table on stdout as well.
    if args.out == "-" or (args.out is None and not args.plot):
        sys.stdout.write(text)
    elif args.out:
        Path(args.out).write_text(text)
    if args.plot:
        from bondstudio.cli.plotting import plot_result

        plot_result(doc, result, args.plot)
    return 0


def cmd_schema(args: argparse.Namespace) -> int:
    from bondstudio.model import json_schema

    print(json.dumps(json_schema(), indent=2))
    return 0


def cmd_serve(args: argparse.Namespace) -> int:
    from bondstudio.api.server import serve

    serve(host=args.host, port=args.port, data_dir=args.data, workers=args.workers)
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bondstudio", description="Bond-graph editor and simulator")
    sub = parser.add_subparsers(dest="command", required=True)

    serve = sub.add_parser("serve", help="start the web app (API, editor, 3D view)")
    serve.add_argument(
        "--host",
        default=None,
        help="address to bind (default: BONDSTUDIO_HOST or 127.0.0.1); one address is also "
        "added to the allowed host names, 0.0.0.0 needs BONDSTUDIO_ALLOWED_HOSTS",
    )
    serve.add_argument("--port", type=int, default=None, help="port (default: BONDSTUDIO_PORT or 8000)")
    serve.add_argument("--data", default=None, help="folder for the database (default: BONDSTUDIO_DATA or ./data)")
    serve.add_argument(
        "--workers",
        type=int,
        default=None,
        help="server processes sharing the port (default: BONDSTUDIO_WORKERS or 1)",
    )
    serve.set_defaults(func=cmd_serve)

    schema = sub.add_parser("schema", help="print the JSON Schema of the model document")
    schema.set_defaults(func=cmd_schema)

    check = sub.add_parser("check", help="print causality, state equations and diagnostics of a model")
    check.add_argument("model")
    check.set_defaults(func=cmd_check)

    sim = sub.add_parser("simulate", help="simulate a model; CSV or JSON out, optional PNG plot")
    sim.add_argument("model")
    sim.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help="override a parameter")
    sim.add_argument(
        "--data",
        action="append",
        default=[],
        metavar="NAME=FILE.csv",
        help="add a measured data set (or replace the model's of that name) from a CSV file; laws read its "
        "columns as NAME.COLUMN",
    )
    sim.add_argument("--t-end", type=float, default=None)
    sim.add_argument("--points", type=int, default=None)
    sim.add_argument(
        "--method",
        default=None,
        help="LSODA (default), Radau, BDF, RK45, DOP853; fixed-step teaching methods Euler, RK4, SymplecticEuler",
    )
    sim.add_argument("--rtol", type=float, default=None)
    sim.add_argument("--atol", type=float, default=None)
    sim.add_argument("--max-step", type=float, default=None)
    sim.add_argument("--format", choices=["csv", "json"], default="csv")
    sim.add_argument(
        "--out",
        default=None,
        help="file to write, - for standard output (default: standard output, none with --plot)",
    )
    sim.add_argument(
        "--plot",
        default=None,
        metavar="FILE.png",
        help="draw the model's plots to a PNG (alone: only the picture, no table)",
    )
    sim.set_defaults(func=cmd_simulate)

    from bondstudio.cli import linearize

    linearize.add_parser(sub, lambda args: linearize.cmd_linearize(args, _load, _parse_set, _print_diagnostics))

    from bondstudio.cli import sensitivity

    sensitivity.add_parser(sub, lambda args: sensitivity.cmd_sensitivity(args, _load, _parse_set, _print_diagnostics))

    from bondstudio.cli import fit

    fit.add_parser(sub, lambda args: fit.cmd_fit(args, _load, _parse_set, _print_diagnostics))

    from bondstudio.cli import users

    users.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
