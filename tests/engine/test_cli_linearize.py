"""``bondstudio linearize``: text and JSON answers, the Bode PNG, and errors on standard error."""

from __future__ import annotations

import json
import math

from engine_helpers import MODELS

from bondstudio.cli.main import main

TUBE = str(MODELS / "string_tube_unlike_pretensioned.json")


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_is_the_api_answer(capsys):
    code, out, _ = run(
        capsys, "linearize", TUBE, "--input", "tauA", "--output", "thetaP", "--format", "json", "--count", "30"
    )
    assert code == 0
    data = json.loads(out)
    assert data["inputs"] == ["tauA"] and data["outputs"] == ["thetaP"] and len(data["frequency"]) == 30
    (response,) = data["responses"]
    assert len(response["magnitude"]) == 30 and response["poles"] == data["eigenvalues"]
    # the time scales leave out the integrators' zero eigenvalues: the string mode's period is the fastest
    string_mode = max(data["modes"], key=lambda m: m["damped_frequency"])
    assert math.isclose(data["time_scales"]["fastest"], 2 * math.pi / string_mode["damped_frequency"])


def test_text_names_the_modes_and_notes_and_bode_writes_a_png(capsys, tmp_path):
    png = tmp_path / "bode.png"
    code, out, _ = run(
        capsys, "linearize", TUBE, "--input", "tauA", "--output", "thetaP", "--equilibrium", "--bode", str(png)
    )
    assert code == 0
    assert "states: JA.p, JP.p, Ks1.q, Ks2.q, thetaA, thetaP" in out
    assert "thetaP / tauA: gain" in out and "note: [branch] Rs1: max(-Ks1.e, Rs1 * ds1.f)" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


def test_an_input_that_is_not_a_source_exits_1_naming_it(capsys):
    code, out, err = run(capsys, "linearize", TUBE, "--input", "JA")
    assert code == 1 and out == ""
    assert "cannot linearise" in err and "[not-a-source] inputs[0]: JA" in err
