"""The ``bondstudio`` command: ``check`` (causality, equations, diagnostics; exit 1 on an invalid
model) and ``simulate`` (CSV header and rows, --points, --set, --t-end, --method, JSON, --out,
--plot), in process and once through the installed entry point."""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from engine_helpers import MODELS, bond, el, model, paper_data

from bondstudio.cli.main import main

UNLIKE = str(MODELS / "string_tube_unlike.json")
ENTRY_POINT = Path(sys.executable).with_name("bondstudio")


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def write(tmp_path: Path, data: dict, name: str = "m.json") -> str:
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return str(path)


def expected_header(data: dict) -> list[str]:
    """t, every state (storage elements in document order, then observers), outputs, BOND.e, BOND.f."""
    states = [f"{e['id']}.{'p' if e['type'] == 'I' else 'q'}" for e in data["elements"] if e["type"] in ("I", "C")]
    observers = [o["name"] for o in data.get("observers", [])]
    outputs = list(data.get("outputs", {}))
    bonds = [f"{b['id']}.{v}" for b in data["bonds"] for v in "ef"]
    return ["t", *states, *observers, *outputs, *bonds]


def read_csv(text: str) -> tuple[list[str], np.ndarray]:
    """The header's series names (without their units: ``thetaA [rad]`` is ``thetaA``) and the rows."""
    rows = list(csv.reader(io.StringIO(text)))
    return [h.split(" [")[0] for h in rows[0]], np.array([[float(v) for v in r] for r in rows[1:]])


# --------------------------------------------------------------------------------------------
# check


def test_check_prints_causality_equations_and_diagnostics(capsys):
    code, out, err = run(capsys, "check", UNLIKE)
    assert code == 0, err
    data = paper_data("string_tube_unlike")
    assert data["name"] in out
    assert "causality" in out and "state equations:" in out
    for b in data["bonds"]:
        assert f"  {b['id']}: {b['from']} -> {b['to']}  stroke at " in out
    assert "b1: tauA -> wA  stroke at to (wA)" in out  # an Se's stroke is at the far end
    for st in ("JA", "JP", "Ks1", "Ks2"):
        assert f"  {st}: integral causality" in out
    assert r"\dot{p}_{JA} = " in out and r"\dot{q}_{Ks1} = " in out and r"\dot{\theta}_{A} = " in out
    assert "states: JA.p, JP.p, Ks1.q, Ks2.q, thetaA, thetaP" in out
    assert "diagnostics: none" in out


def test_check_reports_derivative_causality_as_a_warning_and_succeeds(capsys):
    code, out, _ = run(capsys, "check", str(MODELS / "string_tube_unlike_rigid.json"))
    assert code == 0
    assert "JP: derivative causality" in out
    assert "warning: [derivative-causality]" in out and "JP" in out


def test_check_exits_1_on_a_causal_conflict_naming_it(capsys, tmp_path):
    data = model(
        [el("E1", "Se", effort=1.0), el("E2", "Se", effort=2.0), el("J0", "0"), el("R1", "R")],
        [bond("b1", "E1", "J0"), bond("b2", "E2", "J0"), bond("b3", "J0", "R1")],
        raw=True,
    )
    code, out, _ = run(capsys, "check", write(tmp_path, data))
    assert code == 1
    assert "error: [causal-conflict]" in out and "J0" in out and "E1" in out and "E2" in out


def test_check_exits_1_on_an_invalid_document_naming_the_field(capsys, tmp_path):
    data = paper_data("string_tube_unlike")
    data["elements"][0]["parameters"]["effort"] = "tau0*__import__('os')"
    code, out, _ = run(capsys, "check", write(tmp_path, data))
    assert code == 1
    assert "[bad-expression]" in out and "tauA" in out and "__import__" in out and "position" in out
    data = paper_data("string_tube_unlike")
    data["bonds"][0]["colour"] = "red"
    code, out, err = run(capsys, "check", write(tmp_path, data))
    assert code == 1 and "invalid model document" in err and "b1" in err and "colour" in err


def test_check_reads_an_old_document_version(capsys):
    from engine_helpers import FIXTURES

    code, out, _ = run(capsys, "check", str(FIXTURES / "model_v0_rc.json"))
    assert code == 0 and "states: C1.q" in out and "C1: integral causality" in out


def test_check_exits_1_on_a_missing_file(capsys, tmp_path):
    code, _, err = run(capsys, "check", str(tmp_path / "missing.json"))
    assert code == 1 and "missing.json" in err


# --------------------------------------------------------------------------------------------
# simulate


def test_simulate_csv_header_is_t_states_observers_outputs_and_every_bond(capsys):
    code, out, err = run(capsys, "simulate", UNLIKE, "--points", "21")
    assert code == 0, err
    header, rows = read_csv(out)
    data = paper_data("string_tube_unlike")
    assert header == expected_header(data)
    assert header[:7] == ["t", "JA.p", "JP.p", "Ks1.q", "Ks2.q", "thetaA", "thetaP"]
    assert rows.shape == (21, len(header))
    # each header carries its unit: the observers' own, the states' and bonds' from the unit check
    with_units = out.splitlines()[0].split(",")
    assert with_units[:7] == [
        "t [s]",
        "JA.p [N·m·s]",
        "JP.p [N·m·s]",
        "Ks1.q [m]",
        "Ks2.q [m]",
        "thetaA [rad]",
        "thetaP [rad]",
    ]
    assert "F1 [N]" in with_units and "b5.e [N]" in with_units and "b5.f [m/s]" in with_units


@pytest.mark.parametrize("points, t_end", [(5, None), (11, "0.5"), (2, "3")])
def test_points_rows_are_evenly_spaced_from_0_to_t_end_inclusive(capsys, points, t_end):
    argv = ["simulate", UNLIKE, "--points", str(points)] + (["--t-end", t_end] if t_end else [])
    code, out, _ = run(capsys, *argv)
    assert code == 0
    _, rows = read_csv(out)
    end = float(t_end) if t_end else 2.0
    assert rows.shape[0] == points
    np.testing.assert_allclose(rows[:, 0], np.linspace(0.0, end, points), rtol=0, atol=1e-15)
    assert rows[0, 0] == 0.0 and rows[-1, 0] == end


def test_csv_values_agree_with_the_model(capsys):
    code, out, _ = run(capsys, "simulate", UNLIKE, "--points", "41")
    header, rows = read_csv(out)
    col = {h: rows[:, i] for i, h in enumerate(header)}
    assert col["thetaA"][0] == pytest.approx(np.radians(60), rel=1e-12)
    np.testing.assert_allclose(col["b1.e"], 0.0005 * np.sin(np.pi * col["t"]), rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(col["omegaA"], col["JA.p"] / 1e-5, rtol=1e-12, atol=1e-12)
    assert 0.022 < col["F1"].max() < 0.028


def test_set_overrides_a_parameter(capsys):
    _, base, _ = run(capsys, "simulate", UNLIKE, "--points", "11", "--t-end", "1")
    # half the torque, half the motion (double would swing the thumb onto its joint stop)
    code, halved, _ = run(
        capsys, "simulate", UNLIKE, "--points", "11", "--t-end", "1", "--set", "tau0=0.00025", "--set", "F0=0"
    )
    assert code == 0
    header, a = read_csv(base)
    _, b = read_csv(halved)
    i = header.index("b1.e")
    np.testing.assert_allclose(b[:, i], 0.5 * a[:, i], rtol=1e-12, atol=1e-18)
    j = header.index("thetaA")
    np.testing.assert_allclose(b[:, j] - b[0, j], 0.5 * (a[:, j] - a[0, j]), rtol=1e-4, atol=1e-7)


def test_set_of_an_unknown_parameter_exits_1_naming_it(capsys):
    code, out, err = run(capsys, "simulate", UNLIKE, "--set", "Kz1=5")
    assert code == 1 and out == ""
    assert "Kz1" in err and "unknown-parameter" in err


def test_set_without_a_number_is_refused(capsys):
    with pytest.raises(SystemExit, match="Ks1=abc"):
        main(["simulate", UNLIKE, "--set", "Ks1=abc"])
    with pytest.raises(SystemExit, match="NAME=VALUE"):
        main(["simulate", UNLIKE, "--set", "Ks1"])


def test_unknown_method_exits_1_naming_it(capsys):
    code, _, err = run(capsys, "simulate", UNLIKE, "--method", "Heun")
    assert code == 1 and "Heun" in err and "LSODA" in err


def test_method_and_tolerances_are_passed_on(capsys):
    code, out, _ = run(
        capsys,
        "simulate",
        UNLIKE,
        "--method",
        "Radau",
        "--rtol",
        "1e-6",
        "--atol",
        "1e-9",
        "--points",
        "5",
        "--format",
        "json",
    )
    assert code == 0
    assert json.loads(out)["stats"]["method"] == "Radau"


def test_format_json_holds_every_column(capsys):
    code, out, _ = run(capsys, "simulate", UNLIKE, "--points", "6", "--format", "json")
    assert code == 0
    data = json.loads(out)
    assert data["t"] == pytest.approx(np.linspace(0, 2, 6).tolist())
    assert list(data["series"]) == expected_header(paper_data("string_tube_unlike"))[1:]
    assert all(len(v) == 6 for v in data["series"].values())
    assert 0.022 < max(data["series"]["F2"]) < 0.028


def test_out_writes_the_file_instead_of_stdout(capsys, tmp_path):
    target = tmp_path / "result.csv"
    code, out, _ = run(capsys, "simulate", UNLIKE, "--points", "3", "--out", str(target))
    assert code == 0 and out == ""
    header, rows = read_csv(target.read_text())
    assert header[0] == "t" and rows.shape[0] == 3


def test_plot_writes_a_png(capsys, tmp_path):
    png = tmp_path / "figs.png"
    code, _, _ = run(capsys, "simulate", UNLIKE, "--points", "51", "--plot", str(png), "--out", str(tmp_path / "r.csv"))
    assert code == 0
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_simulate_a_document_without_plots_still_plots(capsys, tmp_path):
    data = model(
        [el("E", "Se", effort=0.0), el("J", "1"), el("R1", "R"), el("C1", "C", initial=1.0)],
        [bond("b1", "E", "J"), bond("b2", "J", "R1"), bond("b3", "J", "C1")],
        raw=True,
    )
    png = tmp_path / "rc.png"
    code, out, _ = run(capsys, "simulate", write(tmp_path, data), "--points", "11", "--plot", str(png), "--out", "-")
    assert code == 0 and png.read_bytes()[:4] == b"\x89PNG"
    header, rows = read_csv(out)
    assert header == ["t", "C1.q", "b1.e", "b1.f", "b2.e", "b2.f", "b3.e", "b3.f"]
    np.testing.assert_allclose(rows[:, 1], np.exp(-rows[:, 0]), rtol=1e-5)


def test_plot_alone_writes_only_the_picture(capsys, tmp_path):
    """`--plot F.png` without `--out`: the PNG, and nothing on stdout (no CSV mixed into a shell)."""
    png = tmp_path / "only.png"
    code, out, err = run(capsys, "simulate", UNLIKE, "--points", "21", "--plot", str(png))
    assert code == 0 and out == "" and err == ""
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["only.png"]


def test_out_dash_writes_the_table_to_stdout_beside_the_plot(capsys, tmp_path):
    png = tmp_path / "both.png"
    code, out, _ = run(capsys, "simulate", UNLIKE, "--points", "5", "--plot", str(png), "--out", "-")
    assert code == 0 and png.exists()
    header, rows = read_csv(out)
    assert header[0] == "t" and rows.shape[0] == 5
    assert not (tmp_path / "-").exists()


def test_simulate_exits_1_on_an_invalid_model(capsys, tmp_path):
    data = paper_data("string_tube_unlike")
    data["bonds"][3]["to"] = "Nowhere"
    code, out, err = run(capsys, "simulate", write(tmp_path, data))
    assert code == 1 and out == ""
    assert "Nowhere" in err and data["bonds"][3]["id"] in err


def test_installed_entry_point():
    assert ENTRY_POINT.exists(), ENTRY_POINT
    ok = subprocess.run([str(ENTRY_POINT), "check", UNLIKE], capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0 and "state equations:" in ok.stdout
    sim = subprocess.run(
        [str(ENTRY_POINT), "simulate", UNLIKE, "--points", "3"], capture_output=True, text=True, timeout=120
    )
    assert sim.returncode == 0
    assert read_csv(sim.stdout)[0] == expected_header(paper_data("string_tube_unlike"))
    bad = subprocess.run(
        [str(ENTRY_POINT), "check", str(MODELS / "no-such-model.json")], capture_output=True, text=True, timeout=120
    )
    assert bad.returncode == 1
