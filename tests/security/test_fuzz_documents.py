"""Property-based fuzzing of model documents through the API (Hypothesis, deterministic, bounded).

Library models are mutated at random places (a value of the wrong type, a number past float
range, NaN-ish and script-ish strings, unicode, nesting far too deep, a field removed or an
unknown one added) and sent to ``/api/validate``, ``/api/analyze`` and ``/api/simulate``. The
answer is never a 500: a 200 of the route's shape, or a 4xx in the one error shape.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
from api_helpers import fixture_model
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given
from hypothesis import settings as hsettings
from hypothesis import strategies as st

from bondstudio.api import create_app
from bondstudio.settings import Settings

ROOT = Path(__file__).resolve().parents[2]
#: The fixture oscillator and library models of each kind: a plain graph, nonlinear laws with
#: modulated transformers, and modules (rigid bodies, compliant joints) on vector bonds.
MODELS = [fixture_model()] + [
    json.loads((ROOT / "models" / f"{name}.json").read_text())
    for name in ("string_tube_unlike", "active_prosthesis", "rigid_body")
]

FUZZ = hsettings(
    max_examples=120,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture, HealthCheck.data_too_large],
)

HOSTILE = st.one_of(
    st.sampled_from(
        [
            None,
            True,
            False,
            0,
            -1,
            1e308,
            -1e308,
            1e-320,
            10**30,
            2**63,
            -(2**63),
            "",
            " ",
            "NaN",
            "nan",
            "Infinity",
            "-inf",
            "1e400",
            "1" + "0" * 400,
            "0/0",
            "t/0",
            "10**10000",
            "__import__('os').system('x')",
            "().__class__",
            "lambda: 1",
            "<script>alert(1)</script>",
            "é∑😀",
            "\x00",
            "t" * 3000,
            "(" * 300,
            "-" * 1500 + "1",
            [],
            {},
            [[1, 2], [3]],
            {"value": "x"},
            "max(",
            "sin(t",
            "J.x",
            "b1.e/0",
        ]
    ),
    # expressions that parse but fail, overflow or divide by zero only as the run goes
    st.sampled_from(
        [
            "1/t",
            "t**-1",
            "0/(t-t)",
            "log(t - 0.01)",
            "sqrt(-t)",
            "(-t)**0.5",
            "exp(exp(100*t))",
            "t*1e308*1e308",
            "where(t > 0.01, 1e308, 0)*1e10",
            "1e-320/t",
            "0",
            "-1",
            "1e-300",
            "1e300",
        ]
    ),
    st.text(max_size=40),
    st.floats(allow_nan=False, allow_infinity=False),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.integers(min_value=30, max_value=120).map(lambda depth: json.loads('{"a":' * depth + "1" + "}" * depth)),
)


#: A value of the kind the field has, but hostile: what passes the schema and reaches the engine.
HOSTILE_TEXT = st.one_of(
    st.sampled_from(
        [
            "1/t",
            "t**-1",
            "0/(t-t)",
            "log(t - 0.01)",
            "sqrt(-t)",
            "(-t)**0.5",
            "exp(exp(100*t))",
            "t*1e308*1e308",
            "1e400",
            "1" + "0" * 400,
            "0/0",
            "10**10000",
            "(" * 300,
            "-" * 1500 + "1",
            "__import__('os')",
            "é∑😀",
            "",
            "nan",
            "inf",
            "max(",
            "J.x",
            "b1.e/0",
            "F0",
            "t",
            "constructor",
        ]
    ),
    st.text(max_size=20),
)
HOSTILE_NUMBERS = st.one_of(
    st.sampled_from([0, -1, 1e308, -1e308, 1e-320, 1e-300, 1e300, 2**63, 10**30, 0.0, -0.0]),
    st.floats(allow_nan=False, allow_infinity=False),
    st.integers(min_value=-(2**70), max_value=2**70),
)


def _paths(node, where=()):
    """Every place in a document: (path, container) pairs, the document itself first."""
    yield where
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, (*where, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, (*where, i))


def _is_expression_field(path) -> bool:
    """A parameter's value, an element's parameter or initial value, an observer's integrand or
    initial value, an output's expression (also inside modules)."""
    tail = [k for k in path if isinstance(k, str)][-3:]
    return (
        (tail[-2:-1] == ["parameters"] and "elements" in path)
        or tail[-1:] in (["initial"], ["integrand"], ["expression"])
        or (len(tail) >= 2 and tail[-1] == "value" and "parameters" in tail)
    )


def _at(doc, path):
    for key in path:
        doc = doc[key]
    return doc


#: What the engine reads; most mutations land there (the rest anywhere, the envelope included).
ENGINE_FIELDS = {"parameters", "elements", "bonds", "observers", "outputs", "modules", "simulation"}


@st.composite
def mutated_documents(draw):
    doc = copy.deepcopy(draw(st.sampled_from(MODELS)))
    for _ in range(draw(st.integers(min_value=1, max_value=3))):
        paths = list(_paths(doc))[1:]
        values = [p for p in paths if _is_expression_field(p)]
        if values and draw(st.integers(0, 9)) < 4:  # an expression or number the engine parses
            path = draw(st.sampled_from(values))
            _at(doc, path[:-1])[path[-1]] = draw(st.one_of(HOSTILE_TEXT, HOSTILE_NUMBERS))
            continue
        engine = [p for p in paths if p[0] in ENGINE_FIELDS and len(p) > 1]
        path = draw(st.sampled_from(engine if engine and draw(st.integers(0, 9)) < 8 else paths))
        parent, key = _at(doc, path[:-1]), path[-1]
        action = draw(st.sampled_from(["same-kind", "same-kind", "same-kind", "replace", "replace", "delete", "add"]))
        if action == "same-kind" and isinstance(parent[key], str):
            parent[key] = draw(HOSTILE_TEXT)
        elif action == "same-kind" and isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
            parent[key] = draw(HOSTILE_NUMBERS)
        elif action in ("replace", "same-kind"):
            parent[key] = draw(HOSTILE)
        elif action == "delete":
            del parent[key]
        elif isinstance(parent, dict):
            parent[draw(st.sampled_from(["extra", "__proto__", "constructor", "id", "é"]))] = draw(HOSTILE)
        else:
            parent.append(draw(HOSTILE))
    return doc


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("fuzz")
    # a short time budget: a mutated tolerance (rtol 1e-300) must stop soon, not slow the test
    settings = Settings(
        data_dir=tmp / "data",
        models_dir=ROOT / "models",
        frontend_dir=tmp / "none",
        allowed_hosts=("testserver",),
        time_budget=1.0,
        analysis_budget=5.0,
    )
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        yield c


def assert_clean(response, route: str) -> None:
    assert response.status_code < 500 or response.status_code == 503, (
        route,
        response.status_code,
        response.text[:2000],
    )
    body = response.json()
    if response.status_code >= 400:
        assert set(body) == {"detail"} and body["detail"], body
        for p in body["detail"]:
            assert {"code", "message", "field", "elements", "bonds", "hint", "severity"} <= set(p), p
            assert p["message"] and "Traceback" not in p["message"]
    elif route == "/api/simulate":
        assert {"t", "series", "stats"} <= set(body)
    else:
        assert "ok" in body or "diagnostics" in body, body


@pytest.mark.filterwarnings("ignore::SyntaxWarning")
@FUZZ
@given(doc=mutated_documents(), method=st.sampled_from(["LSODA", "Radau", "BDF", "RK45", "DOP853"]))
def test_mutated_documents_never_answer_500(client, doc, method):
    for route, body in [
        ("/api/validate", {"model": doc}),
        ("/api/analyze", {"model": doc}),
        ("/api/simulate", {"model": doc, "t_end": 0.02, "points": 5, "method": method}),
    ]:
        assert_clean(client.post(route, json=body), route)


@pytest.mark.filterwarnings("ignore::SyntaxWarning")
@FUZZ
@given(doc=mutated_documents())
def test_mutated_documents_as_raw_json_never_answer_500(client, doc):
    """The same through the raw body, with the numbers JSON cannot carry written in anyway."""
    text = json.dumps({"model": doc, "t_end": 0.02, "points": 5})
    for route in ("/api/validate", "/api/simulate"):
        response = client.post(
            route, content=text.replace("1e+308", "1e999"), headers={"content-type": "application/json"}
        )
        assert_clean(response, route)
