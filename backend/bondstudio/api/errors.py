"""One error shape for every 4xx and 5xx answer of the API.

Every error body is ``{"detail": [Problem, ...]}``, where each problem names what is at fault
(the request field as a dotted path like ``model.elements[2].type``, the element and bond ids)
and, where it can, says what to do. Model diagnostics (:class:`bondstudio.core.diagnostics.ModelError`),
request validation errors (pydantic), store errors and HTTP errors all come out in this shape;
an unexpected exception is logged and answered with a bare ``internal-error`` (never a trace).
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from typing import Any

import orjson
from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException

from bondstudio.core.diagnostics import ModelError
from bondstudio.model.settings import BAD_SETTING
from bondstudio.services.problems import (  # noqa: F401  (re-exported: the routers raise these)
    ApiError,
    ErrorBody,
    Problem,
    merge_union_branches,
    model_error,
    problems_from_diagnostics,
)
from bondstudio.store import Conflict, Deleted, NotFound, StoreError

log = logging.getLogger("bondstudio.api")


#: For ``responses=`` of routes: the error shape documented in the OpenAPI schema.
ERROR_RESPONSES: dict[int | str, dict[str, Any]] = {
    code: {"model": ErrorBody, "description": text}
    for code, text in [
        (400, "Bad request"),
        (404, "Not found"),
        (409, "Conflict"),
        (413, "Request too large"),
        (422, "The request or its model is invalid; each problem names the field or element at fault"),
    ]
}

#: The error answers of a route whose work runs on the heavy-work pool (simulate, power, linearize;
#: 409: a run of the request's ``run`` id is in flight already).
HEAVY_RESPONSES: dict[int | str, dict[str, Any]] = {
    **{k: ERROR_RESPONSES[k] for k in (409, 413, 422)},
    503: {"model": ErrorBody, "description": "Every simulation slot is busy"},
}


def _dotted(loc: Iterable[Any]) -> str:
    out = ""
    for key in loc:
        if isinstance(key, int):
            out += f"[{key}]"
        else:
            out += f".{key}" if out else str(key)
    return out


def _ids_on_path(body: Any, loc: tuple[Any, ...]) -> tuple[list[str], list[str]]:
    """The element and bond ids a request location goes through (``model.elements[3]`` -> id)."""
    elements: list[str] = []
    bonds: list[str] = []
    node = body
    for i, key in enumerate(loc):
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            break
        if isinstance(key, int) and i > 0 and isinstance(node, dict) and isinstance(node.get("id"), str):
            if loc[i - 1] == "elements":
                elements.append(node["id"])
            elif loc[i - 1] == "bonds":
                bonds.append(node["id"])
    return elements, bonds


#: Validation errors raised with a problem code of their own (an unknown integrator is the
#: ``bad-setting`` it is when ``simulate`` finds it), passed on as that code.
_OWN_CODES = frozenset({BAD_SETTING})


def problems_from_validation(errors: Iterable[dict[str, Any]], body: Any = None) -> list[Problem]:
    """pydantic/FastAPI request errors as problems naming the field (and element, bond) at fault."""
    out = []
    for err in errors:
        loc = tuple(err.get("loc") or ())
        kind = err.get("type", "invalid")
        if kind == "json_invalid":
            reason = (err.get("ctx") or {}).get("error", "")
            out.append(
                Problem(
                    code="invalid-json",
                    field="body",
                    message=f"the request body is not valid JSON: {reason} (at character {loc[-1] if loc else 0})",
                    hint="send a JSON object with Content-Type: application/json",
                )
            )
            continue
        where = loc[1:] if loc and loc[0] in ("body", "query", "path", "header", "cookie") else loc
        elements, bonds = _ids_on_path(body, where) if loc and loc[0] == "body" else ([], [])
        field = _dotted(where) or (loc[0] if loc else None)
        msg = err.get("msg", "invalid value")
        who = f"element {elements[-1]}: " if elements else f"bond {bonds[-1]}: " if bonds else ""
        out.append(
            Problem(
                code="missing-field" if kind == "missing" else kind if kind in _OWN_CODES else "invalid-field",
                message=f"{who}{field or 'request'}: {msg}",
                field=field,
                elements=elements,
                bonds=bonds,
            )
        )
    return merge_union_branches(out) or [Problem(code="invalid-request", message="the request is invalid")]


def _response(status: int, problems: list[Problem], headers: dict[str, str] | None = None) -> JSONResponse:
    return JSONResponse({"detail": [p.model_dump() for p in problems]}, status_code=status, headers=headers)


_HTTP_CODES = {
    400: "bad-request",
    404: "not-found",
    405: "method-not-allowed",
    413: "too-large",
    415: "unsupported-media-type",
    422: "invalid-request",
    429: "too-many-requests",
    503: "busy",
}


def install(app: FastAPI) -> None:
    """Register the handlers that give every error the one shape."""

    @app.exception_handler(ApiError)
    async def _api_error(request: Request, exc: ApiError) -> JSONResponse:
        return _response(exc.status, exc.problems, exc.headers)

    @app.exception_handler(ModelError)
    async def _model_error(request: Request, exc: ModelError) -> JSONResponse:
        err = model_error(exc)
        return _response(err.status, err.problems)

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError) -> JSONResponse:
        return _response(422, problems_from_validation(exc.errors(), getattr(exc, "body", None)))

    @app.exception_handler(StoreError)
    async def _store(request: Request, exc: StoreError) -> JSONResponse:
        status = 404 if isinstance(exc, (NotFound, Deleted)) else 409 if isinstance(exc, Conflict) else exc.status
        return _response(status, [Problem(code=exc.code, message=exc.message, field=exc.field, hint=exc.hint)])

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        detail = exc.detail
        if isinstance(detail, list) and all(isinstance(p, Problem) for p in detail):
            problems = detail
        else:
            code = _HTTP_CODES.get(exc.status_code, f"http-{exc.status_code}")
            text = detail if isinstance(detail, str) else "request failed"
            if exc.status_code == 404 and text == "Not Found":
                text = f"no such address: {request.url.path}"
                problems = [Problem(code=code, message=text, field="path", hint="see /docs for the API")]
            elif exc.status_code == 405:
                allowed = (getattr(exc, "headers", None) or {}).get("Allow", "")
                problems = [
                    Problem(
                        code=code,
                        message=f"{request.method} is not allowed on {request.url.path}",
                        field="path",
                        hint=f"allowed: {allowed}" if allowed else None,
                    )
                ]
            else:
                problems = [Problem(code=code, message=text, field="body" if exc.status_code == 400 else None)]
        return _response(exc.status_code, problems, getattr(exc, "headers", None))

    @app.exception_handler(Exception)
    async def _unexpected(request: Request, exc: Exception) -> JSONResponse:
        log.exception("unexpected error on %s %s", request.method, request.url.path)
        return _response(
            500,
            [
                Problem(
                    code="internal-error",
                    message="the server failed on this request; it has been logged",
                    hint="please report it with the request that caused it",
                )
            ],
        )


# -- strict JSON -------------------------------------------------------------------------------


def loads_strict(data: bytes | str) -> Any:
    """JSON as the standard says: no NaN, Infinity or numbers that overflow to infinity.

    orjson is strict by itself (and about 3x faster than ``json`` with hooks); its errors are
    ``json.JSONDecodeError``, which FastAPI answers as an invalid body.
    """
    return orjson.loads(data)
