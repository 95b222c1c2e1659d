"""Request model of reading a measured data set (part of the wire schema): ``POST /api/datasets/parse``.

The answer is a :class:`~bondstudio.model.datasets.Dataset` itself, as a document's ``datasets``
section holds it, so what the editor uploads or pastes goes into the model unchanged.
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from bondstudio.model.datasets import Interpolation, Outside
from bondstudio.model.document import Identifier

#: A small CSV for the examples of the OpenAPI page: a torque measured at 4 instants, in ms.
EXAMPLE_CSV = "time [ms], tau [N m]\n0, 0\n250, 0.00035\n500, 0.0005\n750, 0.00035\n"


class DatasetParseRequest(BaseModel):
    """CSV text (uploaded or pasted) to read as a data set: which column is time, and units."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={
            "examples": [
                {"csv": EXAMPLE_CSV, "name": "torque"},
                {"csv": "t;angle\n0;0,1\n0,5;0,2\n", "name": "motion", "time": "t", "units": {"angle": "rad"}},
            ]
        },
    )

    csv: str = Field(
        min_length=1,
        description="The file's text: a header row (units as 'angle [rad]' or 'angle (rad)'), then one row per "
        "sample, separated by commas, semicolons or tabs.",
    )
    name: Identifier = Field(description="The data set's name, as expressions read it (NAME.COLUMN).")
    time: str | None = Field(
        default=None,
        max_length=200,
        description="The time column (by its header). Left out: the one named time or t, else the first.",
    )
    units: dict[str, str] | None = Field(
        default=None,
        max_length=64,
        description="Units by column, given or replacing the header's ({'tau': 'N m'}); a time in ms is converted.",
    )
    source: str = Field(default="", max_length=2000, description="Where the data came from (a file name, say).")
    interpolation: Interpolation = Field(default="linear", description="Between samples: 'linear' or 'hold'.")
    outside: Outside = Field(default="hold", description="Outside the span: 'hold', 'zero' or 'refuse'.")


__all__ = ["EXAMPLE_CSV", "DatasetParseRequest"]
