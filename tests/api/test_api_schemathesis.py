"""A bounded schemathesis run against /openapi.json: no 500 for any generated input, and every
answer matches the documented schema (status codes, content types, bodies)."""

from __future__ import annotations

import tempfile
from pathlib import Path

import schemathesis
from hypothesis import HealthCheck, Phase, settings
from schemathesis.checks import not_a_server_error
from schemathesis.specs.openapi.checks import (
    content_type_conformance,
    response_schema_conformance,
    status_code_conformance,
)

from bondstudio.api import create_app
from bondstudio.settings import REPO_ROOT, Settings

_DATA = Path(tempfile.mkdtemp(prefix="bondstudio-schemathesis-"))
app = create_app(Settings(
    data_dir=_DATA, models_dir=REPO_ROOT / "models", frontend_dir=_DATA / "no-frontend",
    time_budget=2.0, max_points=2001, max_t_end=100.0,
))
schema = schemathesis.openapi.from_asgi("/openapi.json", app)


@schema.parametrize()
@settings(
    max_examples=10, derandomize=True, deadline=None, database=None,
    phases=[Phase.explicit, Phase.generate],
    suppress_health_check=list(HealthCheck),
)
def test_no_server_error_for_any_input(case):
    case.call_and_validate(checks=[
        not_a_server_error, status_code_conformance, content_type_conformance, response_schema_conformance,
    ])
