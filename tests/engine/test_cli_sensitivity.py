"""``bondstudio sensitivity``: the API's answer as JSON, a ranked table as text, errors on stderr."""

from __future__ import annotations

import json

from engine_helpers import MODELS

from bondstudio.cli.main import main

TUBE = str(MODELS / "string_tube_like.json")


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_the_drive_and_the_joint_damping_move_the_passive_angle_and_the_stiff_string_hardly(capsys):
    """With strings of 1e5 N/m a 1 % softer string changes thetaP by a few parts in 1e8 of its
    range: the transmission is all but rigid, and what sets the passive joint's swing is the
    torque and the joints' damping."""
    args = ["sensitivity", TUBE, "--output", "thetaP", "--vary", "Ks1", "--vary", "RjointA", "--vary", "tau0"]
    code, out, _ = run(capsys, *args, "--format", "json")
    assert code == 0
    data = json.loads(out)
    assert data["parameters"] == ["Ks1", "RjointA", "tau0"] and data["runs"] == 7
    ranking = data["ranking"]["thetaP"]
    assert [r["parameter"] for r in ranking] == ["tau0", "RjointA", "Ks1"]
    assert ranking[-1]["score"] < 1e-3 * ranking[1]["score"]
    # the table lists the same order
    code, text, _ = run(capsys, *args)
    assert code == 0
    rows = [line.split()[0] for line in text.splitlines() if line.startswith("  ") and "parameter" not in line]
    assert rows == [r["parameter"] for r in ranking]
    assert "7 runs" in text


def test_an_unknown_parameter_exits_1_naming_it(capsys):
    code, out, err = run(capsys, "sensitivity", TUBE, "--output", "thetaP", "--vary", "nope")
    assert code == 1 and out == ""
    assert "vary[0]" in err and "nope" in err
