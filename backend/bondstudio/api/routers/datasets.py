"""``/api/datasets``: reading measured data (CSV) into a data set a model can carry (issue #16).

The editor uploads or pastes a file; the answer is the data set as the document's ``datasets``
section holds it (time in seconds, named columns with units), or a 422 whose message names the
row and column at fault (``row 17, column 'tau': 'abc' is not a number``). Past the numbers one
model may hold (``BONDSTUDIO_MAX_DATA_VALUES``) it is a 413; the body limit stays the outer bound.
Nothing of the file is evaluated: cells are read as numbers, headers become identifiers.
"""

from __future__ import annotations

from fastapi import APIRouter

from bondstudio.api.deps import SettingsDep
from bondstudio.api.errors import ERROR_RESPONSES, ApiError, problems_from_diagnostics
from bondstudio.api.http import StrictJSONRoute
from bondstudio.api.schemas_datasets import DatasetParseRequest
from bondstudio.core.diagnostics import ModelError
from bondstudio.model.csvdata import TOO_MANY_ROWS, parse_csv
from bondstudio.model.datasets import Dataset

router = APIRouter(
    prefix="/api/datasets",
    tags=["data"],
    route_class=StrictJSONRoute,
    responses={k: ERROR_RESPONSES[k] for k in (413, 422)},
)


@router.post("/parse", response_model=Dataset, summary="Read a CSV file as a data set")
def parse_dataset(body: DatasetParseRequest, settings: SettingsDep) -> Dataset:
    """A data set from CSV text: comma, semicolon or tab separated, a header row (units as
    ``angle [rad]`` or ``angle (rad)``), the time column named ``time``/``t`` or given by
    ``time`` (ms converted to s). A bad file answers 422 naming the row (the header is row 1) and
    column (``field`` is ``csv``, or ``time``/``units.COLUMN`` for a column the file lacks); more
    numbers than one model may hold answer 413."""
    rows = settings.max_data_values  # (a row holds at least two numbers: refused before it is read whole)
    try:
        dataset = parse_csv(body.csv, body.name, body.time, body.units, source=body.source, max_rows=max(1, rows // 2))
    except ModelError as exc:
        too_many = any(d.code == TOO_MANY_ROWS for d in exc.diagnostics)
        raise ApiError(413 if too_many else 422, problems_from_diagnostics(exc.diagnostics)) from None
    if dataset.value_count() > settings.max_data_values:
        raise ApiError.one(
            413,
            "too-much-data",
            f"the file holds {dataset.value_count()} numbers (times and values), more than the {settings.max_data_values} "
            "one model may hold",
            field="csv",
            hint="resample it more coarsely or keep fewer columns, or raise BONDSTUDIO_MAX_DATA_VALUES",
        )
    return dataset.model_copy(update={"interpolation": body.interpolation, "outside": body.outside})
