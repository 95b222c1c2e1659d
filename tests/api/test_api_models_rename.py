"""Finding models: PATCH /api/models/{id} renames, the listings' sketches (a graph drawn small)."""

from __future__ import annotations

import copy

import pytest
from api_helpers import assert_problem

from bondstudio.model.sketch import MAX_SKETCH_BONDS, MAX_SKETCH_ELEMENTS, graph_sketch

HOSTILE = '<img src=x onerror="alert(1)">__proto__ {{constructor}} \\text{x} &amp;'


def create(client, doc, **extra) -> dict:
    r = client.post("/api/models", json={"model": doc, **extra})
    assert r.status_code == 201, r.text
    return r.json()


def test_rename_keeps_revisions_and_every_open_shows_the_name(client, oscillator):
    m = create(client, oscillator)
    r = client.patch(f"/api/models/{m['id']}", json={"name": "  Quarter car  "})
    assert r.status_code == 200, r.text
    assert r.json()["name"] == "Quarter car" and r.json()["revision"] == 1  # trimmed, no new revision
    assert [x["name"] for x in client.get("/api/models").json()] == ["Quarter car"]
    assert client.get(f"/api/models/{m['id']}").json()["document"]["name"] == "Quarter car"
    assert client.get(f"/api/models/{m['id']}/revisions/1").json()["document"]["name"] == "Quarter car"
    assert len(client.get(f"/api/models/{m['id']}/revisions").json()) == 1


def test_a_hostile_name_is_kept_as_text(client, oscillator):
    m = create(client, oscillator)
    r = client.patch(f"/api/models/{m['id']}", json={"name": HOSTILE})
    assert r.status_code == 200, r.text
    assert client.get("/api/models").json()[0]["name"] == HOSTILE
    assert client.get(f"/api/models/{m['id']}").json()["document"]["name"] == HOSTILE


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ({"name": ""}, "name"),
        ({"name": "   "}, "name"),
        ({"name": "two\nlines"}, "name"),
        ({"name": "bell\u0007"}, "name"),
        ({"name": "x" * 201}, "name"),
        ({"name": 7}, "name"),
        ({}, "name"),
        ({"name": "ok", "owner": "me"}, "owner"),
    ],
)
def test_a_bad_name_is_a_422_naming_the_field(client, oscillator, body, field):
    m = create(client, oscillator)
    assert_problem(client.patch(f"/api/models/{m['id']}", json=body), 422, field=field)
    assert client.get("/api/models").json()[0]["name"] == oscillator["name"]


def test_rename_of_an_unknown_or_deleted_model_is_a_404(client, oscillator):
    assert_problem(client.patch("/api/models/nope", json={"name": "x"}), 404, code="not-found", field="model_id")
    m = create(client, oscillator)
    client.delete(f"/api/models/{m['id']}")
    p = assert_problem(client.patch(f"/api/models/{m['id']}", json={"name": "x"}), 404, code="model-deleted")
    assert "restore" in p["hint"]


def test_a_renamed_model_saved_again_keeps_the_name_the_editor_sends(client, oscillator):
    m = create(client, oscillator)
    client.patch(f"/api/models/{m['id']}", json={"name": "Renamed"})
    opened = client.get(f"/api/models/{m['id']}").json()["document"]
    # The editor saves the document it opened, whose name is the new one.
    r = client.put(f"/api/models/{m['id']}", json={"model": opened, "name": opened["name"]})
    assert r.json()["name"] == "Renamed" and r.json()["revision"] == 2


def test_listing_with_sketches_matches_the_documents(client, oscillator):
    placed = copy.deepcopy(oscillator)
    placed["layout"] = {"elements": {"F": {"x": -10, "y": 5}, "J": {"x": 100, "y": 5}}}
    a = create(client, oscillator)
    b = create(client, placed)
    listed = {m["id"]: m for m in client.get("/api/models?sketches=true").json()}
    for m, doc in ((a, oscillator), (b, placed)):
        sketch = listed[m["id"]]["sketch"]
        assert sketch == graph_sketch(doc)  # the store's outline gives what the whole document does
        assert len(sketch["nodes"]) == 5 and sketch["bonds"] == [[0, 1], [1, 2], [1, 3], [1, 4]]
        assert [n["junction"] for n in sketch["nodes"]] == [False, True, False, False, False]
    assert listed[b["id"]]["sketch"]["nodes"][:2] == [
        {"x": -10, "y": 5, "junction": False},
        {"x": 100, "y": 5, "junction": True},
    ]
    # Without asking, a listing stays as small as it was.
    assert all(m.get("sketch") is None for m in client.get("/api/models").json())
    assert all(m.get("sketch") is None for m in client.get("/api/models?deleted=true&sketches=true").json())


def test_a_sketch_has_no_text_of_the_model(client, oscillator):
    doc = copy.deepcopy(oscillator)
    ids = {e["id"]: f"secret_{e['id']}" for e in doc["elements"]}
    for e in doc["elements"]:
        e["id"] = ids[e["id"]]
        e["label"] = HOSTILE
    for b in doc["bonds"]:
        b["from"], b["to"] = ids[b["from"]], ids[b["to"]]
    doc["name"] = doc["description"] = HOSTILE
    m = create(client, doc)
    sketch = next(x for x in client.get("/api/models?sketches=true").json() if x["id"] == m["id"])["sketch"]
    text = repr(sketch)
    assert "secret" not in text and "img" not in text and "proto" not in text
    assert set(sketch) == {"nodes", "bonds", "more"} and len(sketch["bonds"]) == 4


def test_a_large_graph_is_cut_and_says_so():
    n = MAX_SKETCH_ELEMENTS + 40
    doc = {
        "elements": [{"id": f"e{i}", "type": "1" if i % 2 else "C"} for i in range(n)],
        "bonds": [{"id": f"b{i}", "from": f"e{i}", "to": f"e{i + 1}"} for i in range(n - 1)],
        "layout": {"elements": {"e0": {"x": 1e308 * 10, "y": "3"}, "e1": {"x": 1e12, "y": -1e12}}},
    }
    sketch = graph_sketch(doc)
    assert len(sketch["nodes"]) == MAX_SKETCH_ELEMENTS and len(sketch["bonds"]) <= MAX_SKETCH_BONDS
    assert sketch["more"] is True
    assert all(max(a, b) < MAX_SKETCH_ELEMENTS for a, b in sketch["bonds"])
    assert sketch["nodes"][0] == {"x": 0.0, "y": 0.0, "junction": False}  # inf and text: the grid place
    assert sketch["nodes"][1]["x"] == 1_000_000.0 and sketch["nodes"][1]["y"] == -1_000_000.0
    many_bonds = {**doc, "bonds": [{"id": f"c{i}", "from": "e0", "to": "e1"} for i in range(MAX_SKETCH_BONDS + 5)]}
    assert len(graph_sketch(many_bonds)["bonds"]) == MAX_SKETCH_BONDS


def test_a_malformed_document_still_has_a_sketch():
    assert graph_sketch({}) == {"nodes": [], "bonds": [], "more": False}
    odd = {
        "elements": [1, {"id": 3}, {"id": "a"}, {"id": "a"}],
        "bonds": [None, {"from": "a", "to": "zz"}],
        "layout": [],
    }
    assert graph_sketch(odd) == {"nodes": [{"x": 0.0, "y": 0.0, "junction": False}], "bonds": [], "more": False}


def test_the_library_lists_each_model_with_its_sketch(client, oscillator):
    (entry,) = client.get("/api/library").json()
    assert entry["sketch"] == graph_sketch(oscillator)
