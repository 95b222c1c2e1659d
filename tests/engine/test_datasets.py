"""Measured data sets (issue #16): a column read at the current time drives a law.

Checked against what the same run gives with the input written as an expression: the string
tube driven by its own torque sampled at 1 ms (within the error of interpolating those samples),
a held square wave against the same square wave as a ``where`` law, an RC charged by a held step
against its closed form (the step's instant is a break the integrator lands on, for every method
of the registry), the rules outside the measured span, and the faults named where they are.
"""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest

import bondstudio as bs
from bondstudio.core.diagnostics import ModelError
from bondstudio.model.datasets import Dataset
from bondstudio.pipeline.analysis import analyze
from bondstudio.pipeline.tables import Table, breaks
from tests.engine.engine_helpers import bond, el, model, paper_data

#: The fixed-step teaching methods, with the step they take and the error their order gives.
FIXED = {"Euler": (1e-4, 2e-4), "SymplecticEuler": (1e-4, 2e-4), "RK4": (1e-3, 1e-9)}
ADAPTIVE = sorted(n for n, i in bs.INTEGRATORS.items() if not i.fixed_step)
TIGHT = {"rtol": 1e-10, "atol": 1e-12}


def dataset(time, columns: dict[str, list[float]], **fields) -> dict:
    return {"time": list(time), "columns": {k: {"values": list(v)} for k, v in columns.items()}, **fields}


def rc(drive: str, datasets: dict | None = None, t_end: float = 1.0, points: int = 101):
    """An RC circuit driven by ``drive``: Se -> 1 -> (R, C), the charge starting at 0."""
    data = model(
        [
            el("E", "Se", effort=drive),
            el("J", "1"),
            el("R", "R", resistance="R0"),
            el("C", "C", compliance="C0", initial=0.0),
        ],
        [bond("b1", "E", "J"), bond("b2", "J", "R"), bond("b3", "J", "C")],
        parameters={"R0": 0.5, "C0": 0.2, "V": 2.0},
        simulation={"t_end": t_end, "points": points},
        raw=True,
    )
    data["datasets"] = datasets or {}
    return bs.parse_document(data)


def rc_charge(t: np.ndarray, t_on: float, V: float = 2.0, tau: float = 0.1) -> np.ndarray:
    return np.where(t >= t_on, 0.2 * V * (1.0 - np.exp(-(t - t_on) / tau)), 0.0)


# -- the string tube driven by a measured torque -------------------------------------------------


def _string_tube_with_measured_torque(h: float) -> dict:
    """The string tube with tauA's law replaced by its own torque sampled every ``h`` seconds."""
    data = paper_data("string_tube_like")
    tau0 = data["parameters"]["tau0"]["value"]
    t = np.linspace(0.0, 2.0, round(2.0 / h) + 1)
    data["datasets"] = {
        "torque": {
            "source": "tau0*sin(pi*t) sampled",
            "time": t.tolist(),
            "columns": {"tau": {"unit": "N m", "values": (tau0 * np.sin(np.pi * t)).tolist()}},
        }
    }
    (tau_a,) = [e for e in data["elements"] if e["id"] == "tauA"]
    assert tau_a["parameters"]["effort"] == "tau0*sin(pi*t)"
    tau_a["parameters"]["effort"] = "torque.tau"
    return data


def test_a_measured_torque_drives_the_string_tube_as_its_expression_does():
    """Linear interpolation of sin sampled every h is short of it by at most h^2/8 of its second
    derivative: pi^2 h^2/8 of the torque itself, on its side. So the measured run may differ
    from the written one by about what a torque larger by that fraction moves thetaP (run with
    tau0 raised so); it stays within 1.5 times that, and sampling 4 times coarser is at least 8
    times further off (second order: the difference is the interpolation's, not the integrator's)."""
    data = paper_data("string_tube_like")
    written = np.asarray(bs.simulate(bs.parse_document(data))["thetaP"])
    fraction = (math.pi * 1e-3) ** 2 / 8
    data["parameters"]["tau0"]["value"] *= 1 + fraction
    larger = np.asarray(bs.simulate(bs.parse_document(data))["thetaP"])
    bound = 1.5 * float(np.max(np.abs(larger - written)))
    errors = {}
    for h in (1e-3, 4e-3):
        measured = bs.simulate(bs.parse_document(_string_tube_with_measured_torque(h)))
        errors[h] = float(np.max(np.abs(np.asarray(measured["thetaP"]) - written)))
    assert 1e-7 < errors[1e-3] <= bound
    assert errors[4e-3] >= 8 * errors[1e-3]


def test_a_column_is_read_inside_an_expression():
    """``2*torque.tau`` of a torque sampled at half its size is the same run."""
    data = _string_tube_with_measured_torque(1e-3)
    once = bs.simulate(bs.parse_document(data))
    column = data["datasets"]["torque"]["columns"]["tau"]
    column["values"] = [v / 2 for v in column["values"]]
    (tau_a,) = [e for e in data["elements"] if e["id"] == "tauA"]
    tau_a["parameters"]["effort"] = "2*torque.tau"
    twice = bs.simulate(bs.parse_document(data))
    np.testing.assert_allclose(twice["thetaP"], once["thetaP"], rtol=0, atol=1e-9)
    (drive,) = [b["id"] for b in data["bonds"] if "tauA" in (b["from"], b["to"])]
    np.testing.assert_allclose(twice[f"{drive}.e"], once[f"{drive}.e"], rtol=0, atol=1e-18)


# -- held columns: breaks --------------------------------------------------------------------------

SQUARE_EDGES = [0.25, 0.5, 0.75]


def square_wave(hold: bool = True) -> dict:
    """A square wave of period 0.5 s between 0 and V = 2, sampled at 1/160 s (every edge a sample)."""
    t = np.arange(0, 161) / 160.0
    values = np.where((t % 0.5) < 0.25, 2.0, 0.0)
    return {"wave": dataset(t, {"u": values.tolist()}, interpolation="hold" if hold else "linear")}


@pytest.mark.parametrize("method", ADAPTIVE)
def test_a_held_square_wave_is_the_same_square_wave_written_as_a_law(method):
    measured = bs.simulate(rc("wave.u", square_wave()), method=method, **TIGHT)
    written = bs.simulate(rc("where((t % 0.5) < 0.25, V, 0)"), method=method, **TIGHT)
    assert [round(e["t"], 9) for e in written.stats["events"] if e["t"] < 1.0] == SQUARE_EDGES
    np.testing.assert_allclose(measured["C.q"], written["C.q"], atol=1e-8)
    np.testing.assert_allclose(measured["b1.e"], written["b1.e"], atol=0)


def test_a_held_columns_breaks_are_where_its_value_changes():
    doc = rc("wave.u", square_wave())
    tables = analyze(doc).system.tables
    assert list(tables) == ["data:wave.u"]
    assert breaks(tables.values(), 1.0) == SQUARE_EDGES
    # a linear column bends at its samples but does not jump: no breaks
    linear = analyze(rc("wave.u", square_wave(hold=False))).system.tables
    assert breaks(linear.values(), 1.0) == []


@pytest.mark.parametrize("method", ADAPTIVE)
def test_an_rc_charged_by_a_held_step_follows_its_closed_form(method):
    """The step at t_on (between output times) is a break: the integrator ends its span there
    and starts afresh, so the charge is exact to the tolerance from the first instant on."""
    t_on = 0.31372549
    step = {"step": dataset([0.0, t_on, 1.0], {"v": [0.0, 2.0, 2.0]}, interpolation="hold")}
    r = bs.simulate(rc("step.v", step), method=method, **TIGHT)
    np.testing.assert_allclose(r["C.q"], rc_charge(r.t, t_on), atol=2e-8)
    assert r.stats["event_count"] == 0  # (a break is not a switching event)


@pytest.mark.parametrize("method", sorted(FIXED))
def test_a_fixed_step_method_lands_on_the_break_too(method):
    step, error = FIXED[method]
    t_on = 0.31372549
    held = {"step": dataset([0.0, t_on], {"v": [0.0, 2.0]}, interpolation="hold")}
    r = bs.simulate(rc("step.v", held), method=method, max_step=step)
    np.testing.assert_allclose(r["C.q"], rc_charge(r.t, t_on), atol=error * 10)


# -- outside the span --------------------------------------------------------------------------------


def test_outside_the_span_a_column_holds_its_ends_or_reads_zero():
    ramp = dataset([0.2, 0.6], {"v": [1.0, 3.0]})
    t = np.linspace(0.0, 1.0, 101)
    held = bs.simulate(rc("ramp.v", {"ramp": ramp}))
    np.testing.assert_allclose(held["b1.e"], np.interp(t, [0.2, 0.6], [1.0, 3.0]), atol=1e-12)
    zero = bs.simulate(rc("ramp.v", {"ramp": {**ramp, "outside": "zero"}}), **TIGHT)
    inside = (t >= 0.2) & (t <= 0.6)
    np.testing.assert_allclose(zero["b1.e"], np.where(inside, np.interp(t, [0.2, 0.6], [1.0, 3.0]), 0.0), atol=1e-12)
    # no charge before the span starts, and the jumps at its ends are breaks
    assert np.all(zero["C.q"][t < 0.2] == 0.0)
    assert breaks(analyze(rc("ramp.v", {"ramp": {**ramp, "outside": "zero"}})).system.tables.values(), 1.0) == [
        0.2,
        0.6,
    ]


def test_a_run_past_a_refusing_data_set_is_refused_naming_it():
    short = {"short": dataset([0.0, 0.5], {"v": [1.0, 2.0]}, outside="refuse")}
    with pytest.raises(ModelError) as caught:
        bs.simulate(rc("short.v", short))
    (d,) = caught.value.diagnostics
    assert d.code == "outside-data" and d.field == "datasets.short.outside"
    assert "0 to 0.5 s" in d.message and "0 to 1 s" in d.message
    r = bs.simulate(rc("short.v", short, t_end=0.5, points=51))  # within its span it runs
    np.testing.assert_allclose(r["b1.e"], 1.0 + 2.0 * r.t, atol=1e-12)


# -- faults named where they are ---------------------------------------------------------------------


def _fault(doc) -> list:
    analysis = analyze(doc, use_cache=False)
    assert not analysis.ok
    return analysis.errors


def test_an_unknown_column_is_named_with_the_element_and_field():
    (d,) = _fault(rc("wave.v", square_wave()))
    assert d.elements == ("E",) and d.field == "elements[0].parameters.effort"
    assert "data set wave has no column 'v' (it has: u)" in d.message


def test_an_unknown_data_set_is_named_with_the_element_and_field():
    (d,) = _fault(rc("waves.u", square_wave()))
    assert d.elements == ("E",) and d.field == "elements[0].parameters.effort"
    assert "'waves' is not an element, bond or data set" in d.message


def _rc_with(parameters: dict[str, str], drive: str, **fields):
    data = rc("V", square_wave()).to_json_dict()
    data["parameters"].update({k: {"value": v} for k, v in parameters.items()})
    data["elements"][0]["parameters"]["effort"] = drive
    for key, value in fields.items():
        element, field = key.split("__")
        (target,) = [e for e in data["elements"] if e["id"] == element]
        target.setdefault("parameters", {})[field] = value
    return bs.parse_document(data)


def test_a_parameter_follows_a_column_wherever_a_law_reads_it():
    """``V = wave.u`` (and ``V2 = 2*V``, through it) vary as the column does where a law reads
    them: the source's effort, and a linear resistor's coefficient."""
    direct = bs.simulate(rc("wave.u", square_wave()), **TIGHT)
    through = bs.simulate(_rc_with({"V": "wave.u", "V2": "2*V"}, "V2/2"), **TIGHT)
    np.testing.assert_allclose(through["C.q"], direct["C.q"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(through["b1.e"], direct["b1.e"], rtol=0, atol=0)
    # a resistance that follows the wave: e = R f with R = 0.25 + 0.125 u (0.5 while u = 2)
    varying = bs.simulate(_rc_with({"R1": "0.25 + 0.125*wave.u"}, "2", R__resistance="R1"), **TIGHT)
    constant = bs.simulate(rc("2"), **TIGHT)
    first = varying.t <= 0.25
    np.testing.assert_allclose(varying["C.q"][first], constant["C.q"][first], atol=1e-9)
    tau = 0.25 * 0.2  # R = 0.25 while u = 0: a faster charge from where it was at 0.25
    later = (varying.t > 0.25) & (varying.t <= 0.5)
    q25 = float(np.interp(0.25, constant.t, constant["C.q"]))
    want = 0.4 - (0.4 - q25) * np.exp(-(varying.t[later] - 0.25) / tau)
    np.testing.assert_allclose(varying["C.q"][later], want, atol=1e-7)


def test_a_parameter_that_follows_a_column_cannot_be_set_nor_start_a_state():
    doc = _rc_with({"V": "wave.u", "V2": "2*V"}, "V2/2")
    with pytest.raises(ModelError) as caught:
        bs.simulate(doc, parameters={"V2": 1.0})
    (d,) = caught.value.diagnostics
    assert d.code == "follows-data" and d.field == "parameters.V2"
    (d,) = _fault(_initial(doc))
    assert d.code == "initial-follows-data" and d.field == "parameters.V.value" and d.elements == ("C",)


def _initial(doc):
    data = doc.to_json_dict()
    (c,) = [e for e in data["elements"] if e["id"] == "C"]
    c["initial"] = "V"
    return bs.parse_document(data)


def test_a_column_read_directly_where_a_constant_is_wanted_is_refused_with_what_to_do():
    (d,) = _fault(_rc_with({}, "1", R__resistance="wave.u"))
    assert d.field == "elements[2].parameters.resistance" and "changes in time" in d.message
    assert d.hint is not None and "define a parameter that reads it (g = wave.u)" in d.hint


def test_a_data_set_name_is_nobody_elses():
    data = rc("V").to_json_dict()
    for taken, kind in (("E", "element"), ("b1", "bond"), ("V", "parameter"), ("t", "reserved")):
        bad = copy.deepcopy(data)
        bad["datasets"] = {taken: dataset([0.0, 1.0], {"u": [0.0, 1.0]})}
        with pytest.raises(ModelError) as caught:
            bs.parse_document(bad)
        (d,) = caught.value.diagnostics
        assert d.field == "datasets" and repr(taken) in d.message and kind in d.message


@pytest.mark.parametrize(
    ("table", "where"),
    [
        (dataset([0.0, 0.4, 0.3], {"u": [1, 2, 3]}), "time[2]: 0.3 is not after 0.4"),
        (dataset([0.0, 1.0], {"u": [1.0]}), "columns.u: 1 values for 2 sample times"),
        (dataset([0.0, math.nan], {"u": [1, 2]}), "time[1]"),
        (dataset([0.0, 1.0], {"u": [1, math.inf]}), "columns.u.values[1]"),
        (dataset([0.0, 1.0], {"_u": [1, 2]}), "columns._u"),
        (dataset([], {"u": []}), "time"),
    ],
)
def test_a_data_set_that_is_not_a_table_is_refused_naming_the_field(table, where):
    data = rc("V").to_json_dict()
    data["datasets"] = {"m": table}
    with pytest.raises(ModelError) as caught:
        bs.parse_document(data)
    text = " ".join(f"{d.field} {d.message}" for d in caught.value.diagnostics)
    assert "datasets.m" in text and where in text


def test_a_document_without_data_sets_is_as_it_was():
    data = paper_data("string_tube_like")
    assert "datasets" not in data
    doc = bs.parse_document(data)
    assert doc.datasets == {} and "datasets" not in {k for k, v in doc.to_json_dict().items() if v}
    assert analyze(doc).system.tables == {}


# -- the lookups -----------------------------------------------------------------------------------------


@pytest.mark.parametrize("interpolation", ["linear", "hold"])
@pytest.mark.parametrize("outside", ["hold", "zero"])
def test_the_scalar_and_array_lookups_agree_with_numpy(interpolation, outside):
    time = [0.1, 0.2, 0.45, 0.5]
    values = [1.0, -2.0, 4.0, 0.5]
    table = Table.of(
        "m", Dataset.model_validate(dataset(time, {"u": values}, interpolation=interpolation, outside=outside)), "u"
    )
    t = np.concatenate([np.linspace(-0.2, 0.8, 1001), time])
    if interpolation == "linear":
        want = np.interp(t, time, values)
    else:
        want = np.array(
            [values[max(i for i, s in enumerate(time) if s <= ti)] if ti >= time[0] else values[0] for ti in t]
        )
    if outside == "zero":
        want = np.where((t < time[0]) | (t > time[-1]), 0.0, want)
    read, read_all = table.scalar(), table.array()
    np.testing.assert_allclose([read(float(ti)) for ti in t], want, rtol=0, atol=1e-15)
    np.testing.assert_allclose(read_all(t), want, rtol=0, atol=1e-15)


# -- the command line ----------------------------------------------------------------------------------


def _cli(capsys, *argv: str) -> tuple[int, str, str]:
    from bondstudio.cli.main import main

    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def _rc_file(tmp_path, drive: str, datasets: dict | None = None) -> str:
    path = tmp_path / "rc.json"
    path.write_text(json.dumps(rc(drive, datasets).to_json_dict()))
    return str(path)


def test_simulate_with_data_reads_a_csv_and_drives_the_model(tmp_path, capsys):
    """``--data step=FILE.csv`` adds the data set; a held step in ms (the model's rule for
    ``step`` kept when it replaces the model's own) charges the RC on its closed form."""
    model_path = _rc_file(tmp_path, "step.v", {"step": dataset([0.0, 1.0], {"v": [0.0, 0.0]}, interpolation="hold")})
    (tmp_path / "step.csv").write_text("time [ms];v [V]\n0;0\n313,72549;2\n")
    code, out, err = _cli(capsys, "simulate", model_path, "--data", f"step={tmp_path / 'step.csv'}", "--format", "json")
    assert code == 0, err
    r = json.loads(out)
    t = np.asarray(r["t"])
    np.testing.assert_allclose(r["series"]["C.q"], rc_charge(t, 0.31372549), atol=2e-7)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("t,v\n0,0\n0.5,abc\n", "row 3, column 'v': 'abc' is not a number"),
        ("t,v\n0,0\n0.5\n", "row 3: 1 cells for 2 columns"),
        ("t,v\n0,0\n-1,1\n", "row 3, column 't': time -1 is not after 0"),
    ],
)
def test_simulate_with_a_bad_csv_names_the_row_and_column_and_exits_2(tmp_path, capsys, text, message):
    model_path = _rc_file(tmp_path, "V")
    (tmp_path / "bad.csv").write_text(text)
    code, out, err = _cli(capsys, "simulate", model_path, "--data", f"m={tmp_path / 'bad.csv'}")
    assert code == 2 and out == ""
    assert message in err and "bad.csv" in err


def test_simulate_with_data_refuses_a_missing_file_a_bad_option_and_a_taken_name(tmp_path, capsys):
    model_path = _rc_file(tmp_path, "V")
    code, _, err = _cli(capsys, "simulate", model_path, "--data", f"m={tmp_path / 'none.csv'}")
    assert code == 2 and "none.csv" in err
    code, _, err = _cli(capsys, "simulate", model_path, "--data", "m")
    assert code == 2 and "NAME=FILE.csv" in err
    (tmp_path / "ok.csv").write_text("t,v\n0,1\n")
    code, _, err = _cli(capsys, "simulate", model_path, "--data", f"E={tmp_path / 'ok.csv'}")
    assert code == 2 and "already the name of an element" in err


def test_a_changed_sample_is_another_analysis_and_the_same_samples_the_same():
    """The samples are compiled into the right-hand side, so they are part of the analysis's
    key (as a digest of the numbers); the same numbers again reuse the analysis."""
    wave = square_wave()
    first = analyze(rc("wave.u", wave))
    assert analyze(rc("wave.u", copy.deepcopy(wave))) is first
    wave["wave"]["columns"]["u"]["values"][3] = 1.5
    changed = analyze(rc("wave.u", wave))
    assert changed is not first
    assert changed.system.tables["data:wave.u"].values[3] == 1.5
    assert first.system.tables["data:wave.u"].values[3] == 2.0


def test_a_linearisation_reads_a_measured_column_as_a_known_signal():
    """At its operating point a column is the value it has there, not an input: the string tube
    driven by its sampled torque linearises to the same A and B as with the expression."""
    from bondstudio.analyses.linearize import linearize

    written = linearize(bs.parse_document(paper_data("string_tube_like")))
    measured = linearize(bs.parse_document(_string_tube_with_measured_torque(1e-3)))
    np.testing.assert_array_equal(np.asarray(measured.A), np.asarray(written.A))
    np.testing.assert_array_equal(np.asarray(measured.B), np.asarray(written.B))


def test_a_relation_of_a_held_column_switches_at_its_breaks():
    """``where(wave.u > 1, V, 0)`` is held like any relation; the column jumps at a break, and
    the relation's switch is listed there (the last at t = 1, the final sample's jump)."""
    switched = bs.simulate(rc("where(wave.u > 1, V, 0)", square_wave()), **TIGHT)
    direct = bs.simulate(rc("wave.u", square_wave()), **TIGHT)
    assert [round(e["t"], 12) for e in switched.stats["events"]] == [*SQUARE_EDGES, 1.0]
    np.testing.assert_allclose(switched["C.q"], direct["C.q"], atol=1e-10)
