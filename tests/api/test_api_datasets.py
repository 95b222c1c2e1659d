"""Measured data over the API (issue #16): ``POST /api/datasets/parse`` reads CSV into a data set,
naming the row and column of a bad file; a data set travels in the document (saved with each
revision, run as a source's input); the limit on the numbers one model holds answers 413."""

from __future__ import annotations

import numpy as np
import pytest
from api_helpers import TEST_HOSTS, assert_problem
from fastapi.testclient import TestClient

from bondstudio.api import create_app
from bondstudio.settings import Settings


def parse(client, csv: str, name: str = "torque", **extra):
    return client.post("/api/datasets/parse", json={"csv": csv, "name": name, **extra})


def sampled_force(oscillator: dict, h: float = 1e-3) -> dict:
    """The oscillator with its force F0 sin(10 t) sampled every h seconds and read back as ``force.F``."""
    f0 = oscillator["parameters"]["F0"]["value"]
    t = np.linspace(0.0, 2.0, round(2.0 / h) + 1)
    doc = {
        **oscillator,
        "datasets": {
            "force": {
                "source": "F0*sin(10*t) sampled at 1 kHz",
                "time": t.tolist(),
                "columns": {"F": {"unit": "N", "values": (f0 * np.sin(10 * t)).tolist()}},
            }
        },
    }
    doc["elements"] = [
        {**e, "parameters": {"effort": "force.F"}} if e["id"] == "F" else e for e in oscillator["elements"]
    ]
    return doc


# -- parsing ------------------------------------------------------------------------------------


def test_a_csv_with_units_in_its_header_and_ms_is_read_as_a_data_set(client):
    r = parse(client, "time [ms];angle (rad);tau [N m]\n0;0,5;1e-3\n10;0,75;2e-3\n20;1;3e-3\n", source="bench.csv")
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["time"] == pytest.approx([0.0, 0.01, 0.02]) and d["time_unit"] == "s"
    assert d["columns"]["angle"] == {"unit": "rad", "description": "", "values": [0.5, 0.75, 1.0]}
    assert d["columns"]["tau"]["unit"] == "N m" and d["columns"]["tau"]["values"] == [1e-3, 2e-3, 3e-3]
    assert d["source"] == "bench.csv" and d["interpolation"] == "linear" and d["outside"] == "hold"


def test_the_time_column_units_and_rules_can_be_given(client):
    r = parse(
        client,
        "angle\tclock\n1\t0\n2\t0.5\n",
        time="clock",
        units={"angle": "deg"},
        interpolation="hold",
        outside="refuse",
    )
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["time"] == [0.0, 0.5] and d["columns"] == {"angle": {"unit": "deg", "description": "", "values": [1, 2]}}
    assert (d["interpolation"], d["outside"]) == ("hold", "refuse")


@pytest.mark.parametrize(
    ("csv", "message"),
    [
        ("t,tau\n0,1\n0.1,2\n0.2,abc\n", "row 4, column 'tau': 'abc' is not a number"),
        ("t,tau\n0,1\n0.1\n", "row 3: 1 cells for 2 columns (the row is too short)"),
        ("t,tau\n0,1\n0.1,2,3\n", "row 3: 3 cells for 2 columns (the row is too long)"),
        ("t,tau\n0,1\n0.4,2\n0.3,3\n", "row 4, column 't': time 0.3 is not after 0.4"),
        ("t,tau\n0,1\n0,2\n", "row 3, column 't': time 0 is not after 0"),
        ("t,tau\n0,inf\n", "row 2, column 'tau': 'inf' is not a finite number"),
        ("t,tau\n", "the file has a header but no rows of numbers"),
        ("t\n0\n1\n", "only a time column"),
        ("t [h],x\n0,1\n", "the time unit 'h' is not one of"),
        ("t,x,x\n0,1,2\n", "row 1, column 3: the name 'x' is used twice"),
    ],
)
def test_a_bad_file_is_refused_naming_the_row_and_column(client, csv, message):
    p = assert_problem(parse(client, csv), 422, field="csv", code="bad-csv")
    assert message in p["message"]


def test_an_empty_file_and_a_missing_time_column_are_refused(client):
    assert_problem(parse(client, "\n\n"), 422, field="csv", code="bad-csv")
    p = assert_problem(parse(client, "t,x\n0,1\n", time="clock"), 422, field="time")
    assert "no column 'clock' (it has: t, x)" in p["message"]
    assert_problem(parse(client, "t,x\n0,1\n", units={"y": "m"}), 422, field="units.y")
    assert_problem(parse(client, "t,x\n0,1\n", name="not a name"), 422, field="name")


@pytest.mark.parametrize(
    ("header", "column"),
    [
        ("<script>alert(1)</script> [N]", "script_alert_1_script"),
        ("__proto__", "proto"),
        ("constructor.prototype", "constructor_prototype"),
        ('x"onload="y', "x_onload_y"),
    ],
)
def test_a_hostile_header_is_made_an_identifier(client, header, column):
    r = parse(client, f't,"{header}"\n0,1\n' if '"' not in header else f"t,{header}\n0,1\n")
    assert r.status_code == 200, r.text
    assert list(r.json()["columns"]) == [column]


@pytest.mark.parametrize("header", ["x" * 65, "!!!", "()", "\u202e"])
def test_a_header_that_is_no_name_is_refused_without_echoing_it_whole(client, header):
    p = assert_problem(parse(client, f"t,{header}\n0,1\n"), 422, field="csv", code="bad-csv")
    assert "row 1, column 2" in p["message"] and len(p["message"]) < 200
    assert "\u202e" not in p["message"]


def _limited(tmp_path, models_dir, values: int):
    settings = Settings(
        data_dir=tmp_path / "data",
        models_dir=models_dir,
        frontend_dir=tmp_path / "no-frontend",
        allowed_hosts=TEST_HOSTS,
        max_data_values=values,
    )
    return TestClient(create_app(settings))


def test_too_many_numbers_are_refused_with_413(tmp_path, models_dir, oscillator):
    with _limited(tmp_path, models_dir, 1000) as small:
        rows = "".join(f"{i * 1e-3},{i},{-i}\n" for i in range(400))  # 1200 numbers in 400 rows
        assert_problem(parse(small, "t,x,y\n" + rows), 413, field="csv", code="too-much-data")
        rows = "".join(f"{i * 1e-3},{i}\n" for i in range(501))  # more rows than 1000 numbers allow
        assert_problem(parse(small, "t,x\n" + rows), 413, field="csv", code="too-many-rows")
        assert parse(small, "t,x\n" + "".join(f"{i * 1e-3},{i}\n" for i in range(500))).status_code == 200
        # a model holding more (2001 times and forces: 4002 numbers) is refused by every route
        doc = sampled_force(oscillator)
        for route, body in (
            ("/api/models", {"model": doc}),
            ("/api/simulate", {"model": doc}),
            ("/api/analyze", {"model": doc}),
        ):
            p = assert_problem(small.post(route, json=body), 413, field="model.datasets.force", code="too-much-data")
            assert "4002 numbers" in p["message"] and "limit of 1000" in p["message"]


# -- in the document -----------------------------------------------------------------------------


def test_a_saved_revision_keeps_its_data_set(client, oscillator):
    doc = sampled_force(oscillator, h=0.01)
    created = client.post("/api/models", json={"model": doc, "message": "measured"})
    assert created.status_code == 201, created.text
    mid = created.json()["id"]
    doc2 = {**doc, "datasets": {}}
    assert client.put(f"/api/models/{mid}", json={"model": doc2}).status_code == 200
    first = client.get(f"/api/models/{mid}/revisions/1").json()["document"]
    assert first["datasets"] == created.json()["document"]["datasets"]
    assert first["datasets"]["force"]["time"] == doc["datasets"]["force"]["time"]
    assert first["datasets"]["force"]["columns"]["F"]["values"] == doc["datasets"]["force"]["columns"]["F"]["values"]
    assert client.get(f"/api/models/{mid}").json()["document"].get("datasets", {}) == {}  # the newest has none


def test_a_measured_force_drives_the_oscillator_as_its_expression_does(client, oscillator):
    """Sampled at 1 kHz, sin(10 t) interpolated linearly is short of it by at most
    (10 h)^2/8 = 1.25e-5 of its size; the displacement is off by about that fraction."""
    written = client.post("/api/simulate", json={"model": oscillator})
    measured = client.post("/api/simulate", json={"model": sampled_force(oscillator)})
    assert written.status_code == 200 and measured.status_code == 200, measured.text
    q_written = np.asarray(written.json()["series"]["K.q"])
    q_measured = np.asarray(measured.json()["series"]["K.q"])
    scale = float(np.max(np.abs(q_written)))
    assert float(np.max(np.abs(q_measured - q_written))) <= 3 * (10 * 1e-3) ** 2 / 8 * scale


def test_faults_of_a_data_reference_name_the_element_and_field(client, oscillator):
    doc = sampled_force(oscillator)
    doc["elements"] = [{**e, "parameters": {"effort": "force.G"}} if e["id"] == "F" else e for e in doc["elements"]]
    p = assert_problem(client.post("/api/simulate", json={"model": doc}), 422, element="F")
    assert p["field"] == "model.elements[0].parameters.effort" and "no column 'G' (it has: F)" in p["message"]
    doc["elements"] = [{**e, "parameters": {"effort": "forces.F"}} if e["id"] == "F" else e for e in doc["elements"]]
    p = assert_problem(client.post("/api/simulate", json={"model": doc}), 422, element="F")
    assert "'forces' is not an element, bond or data set" in p["message"]


def test_a_run_past_a_refusing_data_set_is_422_naming_it(client, oscillator):
    doc = sampled_force(oscillator)
    doc["datasets"]["force"]["outside"] = "refuse"
    p = assert_problem(client.post("/api/simulate", json={"model": doc, "t_end": 3.0}), 422, code="outside-data")
    assert p["field"] == "model.datasets.force.outside"
    ok = client.post("/api/simulate", json={"model": doc, "t_end": 2.0})
    assert ok.status_code == 200, ok.text


def test_a_data_set_with_a_bad_value_is_refused_naming_it(client, oscillator):
    doc = sampled_force(oscillator, h=0.5)
    doc["datasets"]["force"]["time"][2] = doc["datasets"]["force"]["time"][1]
    p = assert_problem(client.post("/api/simulate", json={"model": doc}), 422, field="model.datasets.force")
    assert "time[2]" in p["message"] and "is not after" in p["message"]


def test_the_power_view_and_the_equations_of_a_data_driven_model(client, oscillator):
    doc = sampled_force(oscillator, h=0.01)
    power = client.post("/api/power", json={"model": doc})
    assert power.status_code == 200, power.text
    analysis = client.post("/api/analyze", json={"model": doc}).json()
    assert any(r"\mathrm{force.F}(t)" in eq["latex"] for eq in analysis["equations"])
