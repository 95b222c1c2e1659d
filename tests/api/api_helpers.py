"""Helpers of the API tests (a module of its own so that test files can import it)."""

from __future__ import annotations

import json
from pathlib import Path

FIXTURES = Path(__file__).parent / "fixtures"


def fixture_model(name: str = "oscillator") -> dict:
    return json.loads((FIXTURES / f"{name}.json").read_text())


def assert_problem(response, status: int, *, field: str | None = None, code: str | None = None,
                   element: str | None = None, bond: str | None = None) -> dict:
    """The response is an error in the one shape, and some problem names what is expected."""
    assert response.status_code == status, response.text
    body = response.json()
    assert set(body) == {"detail"} and body["detail"], body
    for p in body["detail"]:
        assert {"code", "message", "field", "elements", "bonds", "hint"} <= set(p), p
        assert p["message"]
    matches = [
        p for p in body["detail"]
        if (field is None or p["field"] == field or (p["field"] or "").startswith(field))
        and (code is None or p["code"] == code)
        and (element is None or element in p["elements"])
        and (bond is None or bond in p["bonds"])
    ]
    assert matches, f"no problem with field={field} code={code} element={element} bond={bond}: {body}"
    return matches[0]

