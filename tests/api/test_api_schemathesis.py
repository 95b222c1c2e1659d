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
app = create_app(
    Settings(
        data_dir=_DATA,
        models_dir=REPO_ROOT / "models",
        frontend_dir=_DATA / "no-frontend",
        # small limits: a generated request may ask for the most the server allows, and
        # sensitivities (2n + 1 runs), studies and fits multiply it; the background work a
        # request starts (a fit, a Monte Carlo study) ends soon rather than taking the machine
        # from the requests after it
        time_budget=0.5,
        fit_budget=1.0,
        study_budget=2.0,
        max_study_runs=8,
        max_points=501,
        max_t_end=10.0,
        allowed_hosts=("testserver", "localhost"),
    )
)
schema = schemathesis.openapi.from_asgi("/openapi.json", app)


@schemathesis.check
def errors_name_the_fault(ctx, response, case):
    """Every 4xx body is {"detail": [problem, ...]}, each problem naming a field, element or bond
    (429, too many at once, is about the server's load, not the request)."""
    if not 400 <= response.status_code < 500 or response.status_code == 429:
        return None
    body = response.json()
    assert isinstance(body, dict) and isinstance(body.get("detail"), list) and body["detail"], body
    for problem in body["detail"]:
        assert problem.get("message"), problem
        assert problem.get("field") or problem.get("elements") or problem.get("bonds"), (
            f"{case.method} {case.formatted_path}: {response.status_code} names nothing at fault: {problem}"
        )
    return None


@schema.parametrize()
@settings(
    max_examples=10,
    derandomize=True,
    deadline=None,
    database=None,
    phases=[Phase.explicit, Phase.generate],
    suppress_health_check=list(HealthCheck),
)
def test_no_server_error_for_any_input(case):
    case.call_and_validate(
        checks=[
            not_a_server_error,
            status_code_conformance,
            content_type_conformance,
            response_schema_conformance,
            errors_name_the_fault,
        ]
    )
