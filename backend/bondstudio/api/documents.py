"""Reading the model document of a request: validate, migrate, check the size limits."""

from __future__ import annotations

from typing import Any

from bondstudio.api.errors import ApiError, Problem, model_error
from bondstudio.core.diagnostics import ModelError
from bondstudio.model import ModelDocument, parse_document
from bondstudio.model.datasets import Dataset, value_count
from bondstudio.pipeline.flatten import expansion, needs_flattening
from bondstudio.settings import Settings


def read_model(data: dict[str, Any], settings: Settings, field: str = "model") -> ModelDocument:
    """The request's document as a ModelDocument, or a 422 naming each field at fault."""
    try:
        doc = parse_document(data)
    except ModelError as exc:
        raise model_error(exc, prefix=field) from None
    check_size(doc, settings, field)
    return doc


def check_data_size(datasets: dict[str, Dataset], settings: Settings, field: str) -> None:
    """A 413 naming the data set with which the numbers of ``datasets`` pass the limit."""
    total, limit = 0, settings.max_data_values
    for name, dataset in datasets.items():
        total += dataset.value_count()
        if total > limit:
            raise ApiError.one(
                413,
                "too-much-data",
                f"data set {name}: the data sets hold {value_count(datasets)} numbers (times and values), more "
                f"than the limit of {limit}",
                field=f"{field}.{name}",
                hint="resample the data more coarsely or keep fewer columns, or raise BONDSTUDIO_MAX_DATA_VALUES",
            )


def check_size(doc: ModelDocument, settings: Settings, field: str = "model") -> None:
    """A 422 when the model has, or its modules and vector bonds expand to, more elements or
    bonds than the limits allow (naming the module and instance that blow up); a 413 when its
    data sets hold more numbers than ``BONDSTUDIO_MAX_DATA_VALUES``."""
    problems = []
    if len(doc.elements) > settings.max_elements:
        problems.append(
            Problem(
                code="too-many-elements",
                field=f"{field}.elements",
                message=f"the model has {len(doc.elements)} elements, more than the limit of {settings.max_elements}",
                hint="split the model, or raise BONDSTUDIO_MAX_ELEMENTS",
            )
        )
    if len(doc.bonds) > settings.max_bonds:
        problems.append(
            Problem(
                code="too-many-bonds",
                field=f"{field}.bonds",
                message=f"the model has {len(doc.bonds)} bonds, more than the limit of {settings.max_bonds}",
                hint="split the model, or raise BONDSTUDIO_MAX_BONDS",
            )
        )
    if problems:
        raise ApiError(422, problems)
    check_data_size(doc.datasets, settings, f"{field}.datasets")
    if doc.modules or needs_flattening(doc):  # what nested modules expand to, counted, not expanded
        try:
            expansion(doc).check(settings.max_elements, settings.max_bonds)
        except ModelError as exc:
            raise model_error(exc, prefix=field) from None
