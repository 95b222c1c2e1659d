"""``bondstudio fit``: a CSV of measurements in, the fitted values with their standard errors out
(text and JSON, the JSON being the engine's answer), bounds from the model's slider ranges, the
window, a model's own data set, and errors on standard error naming the option, row or column."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from engine_helpers import MODELS

from bondstudio.analyses.fitting import Data, Fit, FitParameter, Match, fit
from bondstudio.api.schemas import EXAMPLE_MODEL
from bondstudio.cli.main import main
from bondstudio.model import load_document, parse_document
from bondstudio.solving.simulate import simulate


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def measured(seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    r = simulate(parse_document(EXAMPLE_MODEL), t_end=4.0, points=401)
    return r.t[1:], r["K.q"][1:] + 1e-4 * np.random.default_rng(seed).standard_normal(400)


@pytest.fixture
def files(tmp_path):
    model = tmp_path / "msd.json"
    model.write_text(json.dumps(EXAMPLE_MODEL))
    t, x = measured()
    csv = tmp_path / "x.csv"
    csv.write_text("t [s],x [m]\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(t.tolist(), x.tolist())))
    return str(model), str(csv), t, x


def test_json_is_the_engines_answer_and_recovers_k_and_b(capsys, files):
    model, csv, t, x = files
    code, out, _ = run(
        capsys, "fit", model, "--data", csv, "--fit", "k:10:1000:50", "--fit", "b:0.1:10:1", "--match", "K.q=x",
        "--format", "json",
    )  # fmt: skip
    assert code == 0
    data = json.loads(out)
    engine = fit(
        Fit(
            parse_document(EXAMPLE_MODEL),
            [FitParameter("k", 10, 1000, 50), FitParameter("b", 0.1, 10, 1)],
            [Match("K.q", "x")],
            Data(tuple(t), {"x": tuple(x)}),
        )
    )
    assert data["parameters"] == pytest.approx(engine.parameters, rel=1e-9)
    assert data["std"] == pytest.approx(engine.std, rel=1e-6)
    for name, truth in (("k", 100.0), ("b", 2.0)):
        assert abs(data["parameters"][name] - truth) < 3 * data["std"][name]


def test_text_shows_values_std_correlation_and_what_cannot_be_fitted(capsys, files, tmp_path):
    _, csv, _, _ = files
    d = copy.deepcopy(EXAMPLE_MODEL)
    d["parameters"]["c"] = {"value": 1.0, "min": 0.5, "max": 2.0}  # used by nothing
    d["parameters"]["k"].update({"min": 10.0, "max": 1000.0})
    model = tmp_path / "msd_c.json"
    model.write_text(json.dumps(d))
    code, out, _ = run(
        capsys, "fit", str(model), "--data", csv, "--fit", "k", "--fit", "b:0.1:10:1", "--fit", "c",
        "--match", "K.q=x", "--window", "0.5:",
    )  # fmt: skip
    assert code == 0
    lines = out.splitlines()
    assert lines[0].split() == ["parameter", "value", "std", "rel.", "scale"]
    k_line = next(line for line in lines if line.startswith("k "))
    value, std = float(k_line.split()[1]), float(k_line.split()[3])
    assert abs(value - 100.0) < 3 * std and k_line.endswith("log")  # the slider range 10..1000
    assert next(line for line in lines if line.startswith("c ")).split()[3] == "unknown"
    assert "correlation:" in out and "residual RMS K.q=x:" in out
    assert "note: c does not change K.q: it cannot be fitted from these data" in out


def test_a_data_set_of_the_model_is_read_by_name(capsys, files, tmp_path):
    _, _, t, x = files
    d = copy.deepcopy(EXAMPLE_MODEL)
    d["datasets"] = {"capture": {"time": t.tolist(), "columns": {"x": {"unit": "m", "values": x.tolist()}}}}
    model = tmp_path / "msd_data.json"
    model.write_text(json.dumps(d))
    code, out, _ = run(
        capsys, "fit", str(model), "--data", "capture", "--fit", "k:10:1000:50", "--fit", "b:0.1:10:1",
        "--match", "K.q=x", "--format", "json",
    )  # fmt: skip
    assert code == 0
    assert json.loads(out)["parameters"]["k"] == pytest.approx(100.0, rel=1e-3)


def test_errors_exit_1_naming_the_option_row_or_column(capsys, files, tmp_path):
    model, csv, _, _ = files
    code, out, err = run(capsys, "fit", model, "--data", csv, "--fit", "zz:1:2", "--match", "K.q=x")
    assert code == 1 and out == "" and "--fit: 'zz:1:2': the model has no parameter 'zz'" in err
    d = copy.deepcopy(EXAMPLE_MODEL)
    d["parameters"]["z"] = {"value": 0.0}  # no slider range, and no decade either side of 0
    zero = tmp_path / "zero.json"
    zero.write_text(json.dumps(d))
    code, _, err = run(capsys, "fit", str(zero), "--data", csv, "--fit", "z", "--match", "K.q=x")
    assert code == 1 and "give the bounds (NAME:MIN:MAX): z has no slider range" in err
    code, _, err = run(capsys, "fit", model, "--data", csv, "--fit", "k:10:1000", "--match", "K.nope=x")
    assert code == 1 and "match[0].series" in err
    code, _, err = run(capsys, "fit", model, "--data", csv, "--fit", "k:10:1000", "--match", "K.q")
    assert code == 1 and "write SERIES=COLUMN" in err
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x\n0.1,1\n0.2,oops\n")
    code, _, err = run(capsys, "fit", model, "--data", str(bad), "--fit", "k:10:1000", "--match", "K.q=x")
    assert code == 1 and "row 3" in err and "'x'" in err
    code, _, err = run(capsys, "fit", model, "--data", csv, "--fit", "k:10:1000", "--match", "K.q=x", "--window", "3")
    assert code == 1 and "--window" in err


def test_the_string_tube_from_a_csv_of_thetap(capsys, tmp_path):
    doc = load_document(MODELS / "string_tube_like.json")
    r = simulate(doc)
    theta = r["thetaP"][1:] + 1e-5 * np.random.default_rng(4).standard_normal(400)
    csv = tmp_path / "thumb.csv"
    csv.write_text(
        "time [s],thetaP [rad]\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(r.t[1:].tolist(), theta.tolist()))
    )
    code, out, _ = run(
        capsys, "fit", str(MODELS / "string_tube_like.json"), "--data", str(csv), "--fit", "Ks1:1e3:1e6:3e4",
        "--fit", "RjointA", "--match", "thetaP=thetaP", "--format", "json",
    )  # fmt: skip
    assert code == 0
    data = json.loads(out)
    for name, truth in (("Ks1", 1e5), ("RjointA", 1e-4)):
        assert abs(data["parameters"][name] - truth) < 3 * data["std"][name], (name, data)
