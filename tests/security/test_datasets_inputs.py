"""Hostile measured data (issue #16): CSV text and data sets are read as numbers and identifiers
only. Any text answers 200 or a 4xx naming the field, never a 500; a ``NAME.COLUMN`` reference
reaches no attribute of anything (``torque.__class__`` is refused when parsed, ``torque.mro`` is
an unknown column); headers that would be markup become identifiers; size is bounded."""

from __future__ import annotations

from hypothesis import HealthCheck, given
from hypothesis import settings as hsettings
from hypothesis import strategies as st

import bondstudio as bs
from bondstudio.core import expressions as ex
from bondstudio.core.diagnostics import ModelError
from bondstudio.model.csvdata import parse_csv

#: Characters a hostile file is made of: separators, quotes, markup, numbers, controls.
ALPHABET = st.sampled_from(list(",;\t\n\r\"'<>/&[]()_-+.eE0123456789 abcxyz\x00\u202e\ufeff"))


@given(st.text(ALPHABET, max_size=200))
@hsettings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
def test_any_text_reads_as_a_data_set_or_a_named_refusal(text):
    try:
        dataset = parse_csv(text, "m")
    except ModelError as exc:
        (d,) = exc.diagnostics
        assert d.code in ("bad-csv", "too-many-rows") and d.field in ("csv", "time", "name")
        assert d.message.isprintable() and len(d.message) < 400
        return
    assert all(ex._COLUMN.fullmatch(name) for name in dataset.columns)
    assert all(t2 > t1 for t1, t2 in zip(dataset.time, dataset.time[1:]))


def test_the_route_answers_text_of_any_kind_with_200_or_422(client):
    for text in ("\x00,\x00\n1,2\n", '"a\nb",c\n1,2\n', "t,x\n1,2\n" * 3, "\ufefftime,x\n0,1\n", ",,,\n,,,\n"):
        r = client.post("/api/datasets/parse", json={"csv": text, "name": "m"})
        assert r.status_code in (200, 422), r.text


def test_a_reference_reaches_no_attribute():
    for text in ("torque.__class__", "torque.__dict__", "torque._x"):
        try:
            ex.parse(text)
        except ex.ExpressionError as exc:
            assert "attribute access" in exc.reason
        else:
            raise AssertionError(f"{text} parsed")


def test_a_column_named_like_a_python_attribute_is_only_a_missing_column(oscillator):
    data = {**oscillator, "datasets": {"torque": {"time": [0.0, 1.0], "columns": {"tau": {"values": [0.0, 1.0]}}}}}
    data["elements"] = [
        {**e, "parameters": {"effort": "torque.mro"}} if e["id"] == "F" else e for e in data["elements"]
    ]
    analysis = bs.analyze(bs.parse_document(data), use_cache=False)
    assert not analysis.ok
    (d,) = analysis.errors
    assert d.elements == ("F",) and "no column 'mro'" in d.message


def test_a_document_cannot_name_a_column_with_markup_or_a_dunder(client, oscillator):
    for column in ("__proto__", "<img src=x>", "constructor.prototype", "a" * 65):
        data = {**oscillator, "datasets": {"m": {"time": [0.0], "columns": {column: {"values": [1.0]}}}}}
        r = client.post("/api/models", json={"model": data})
        assert r.status_code == 422, r.text
        assert any((p["field"] or "").startswith("model.datasets.m.columns") for p in r.json()["detail"])


def test_a_body_past_the_limit_is_413_before_it_is_read(client):
    r = client.post("/api/datasets/parse", json={"csv": "t,x\n" + "0.000001,1\n" * 600_000, "name": "m"})
    assert r.status_code == 413
