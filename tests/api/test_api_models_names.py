"""A save's answer names its document as GET then does: ``POST /api/models`` with a ``name``
that is not the document's own, and ``PUT`` with or without one, answer the document under the
saved model's name, the same as ``GET /api/models/{id}`` and its revisions."""

from __future__ import annotations

import copy


def opened(client, model_id: str) -> dict:
    r = client.get(f"/api/models/{model_id}")
    assert r.status_code == 200, r.text
    return r.json()


def test_a_new_model_with_its_own_name_answers_as_it_opens(client, oscillator):
    assert oscillator["name"] == "Driven mass-spring-damper"
    r = client.post("/api/models", json={"model": oscillator, "name": "My copy"})
    assert r.status_code == 201, r.text
    made = r.json()
    assert made["name"] == "My copy" and made["document"]["name"] == "My copy"
    got = opened(client, made["id"])
    assert got["name"] == made["name"] and got["document"] == made["document"]
    # without a name the document's own names the model, and the answer is the same either way
    plain = client.post("/api/models", json={"model": oscillator}).json()
    assert plain["name"] == plain["document"]["name"] == oscillator["name"]
    assert opened(client, plain["id"])["document"] == plain["document"]


def test_a_save_answers_as_the_model_then_opens(client, oscillator):
    made = client.post("/api/models", json={"model": oscillator, "name": "Quarter car"}).json()
    changed = copy.deepcopy(oscillator)
    changed["parameters"]["k"]["value"] = 250.0
    # a PUT without a name keeps the model's, whatever the document says
    r = client.put(f"/api/models/{made['id']}", json={"model": changed})
    assert r.status_code == 200, r.text
    saved = r.json()
    assert saved["name"] == saved["document"]["name"] == "Quarter car"
    assert saved["document"]["parameters"]["k"]["value"] == 250.0
    assert opened(client, made["id"])["document"] == saved["document"]
    # a PUT with one renames the model: answer, GET and every revision agree
    r = client.put(f"/api/models/{made['id']}", json={"model": changed, "name": "Half car"})
    assert r.status_code == 200, r.text
    renamed = r.json()
    assert renamed["name"] == renamed["document"]["name"] == "Half car"
    assert opened(client, made["id"])["document"] == renamed["document"]
    for n in (1, 2, 3):
        rev = client.get(f"/api/models/{made['id']}/revisions/{n}").json()
        assert rev["document"]["name"] == "Half car", n
