"""Measured data sets carried by a model document (issue #16).

A data set is a table: one time column (strictly increasing, finite, in seconds once read) and
named columns of the same length, each with a unit, plus where the data came from. A law or an
output reads a column at the current time as ``NAME.COLUMN`` (``torque.tau``): linearly
interpolated between samples unless the data set says ``hold`` (zero-order hold: the last sample
at or before t), and outside the measured span by its ``outside`` rule (``hold`` the first or
last value, ``zero``, or ``refuse`` a run that goes past it).

The values travel inside the document, so saving, loading and every revision keep them; how
many a document may hold is a limit of the service (``BONDSTUDIO_MAX_DATA_VALUES``), counted by
:func:`value_count`.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, FiniteFloat, model_validator

#: How a column is read between samples: straight lines, or the last sample held.
Interpolation = Literal["linear", "hold"]
#: How a column is read outside the measured span: its first/last value held, zero, or a run
#: that would need it refused.
Outside = Literal["hold", "zero", "refuse"]

#: A column's name: an identifier that starts with a letter (``NAME.COLUMN`` reads no ``_x``).
_COLUMN = r"^[A-Za-z][A-Za-z0-9_]*$"
ColumnName = Annotated[
    str,
    Field(
        min_length=1,
        max_length=64,
        pattern=_COLUMN,
        description="A column name usable in expressions as NAME.COLUMN: a letter, then letters, digits or _.",
    ),
]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class DataColumn(_Strict):
    """One measured column: its unit, what it is and one value per sample time."""

    unit: str = Field(default="", max_length=64, description="SI unit, e.g. 'N m', 'rad'.")
    description: str = Field(default="", max_length=2000)
    values: list[FiniteFloat] = Field(description="One finite value per sample time.")


class Dataset(_Strict):
    """A named table of measurements: a time column and named columns of the same length."""

    description: str = Field(default="", max_length=2000)
    source: str = Field(
        default="", max_length=2000, description="Where the data came from: a file name, an instrument, a paper."
    )
    time: list[FiniteFloat] = Field(min_length=1, description="Sample times in seconds, strictly increasing.")
    time_unit: Literal["s"] = Field(
        default="s", description="The unit of time: seconds (a CSV's ms are converted when read)."
    )
    columns: dict[ColumnName, DataColumn] = Field(
        min_length=1, description="The measured columns, each with one value per sample time."
    )
    interpolation: Interpolation = Field(
        default="linear",
        description="Between samples: 'linear' (straight lines) or 'hold' (the last sample at or before t).",
    )
    outside: Outside = Field(
        default="hold",
        description="Outside the measured span: 'hold' (the first or last value), 'zero', or 'refuse' "
        "(a run past the span is refused).",
    )

    @model_validator(mode="after")
    def _a_table(self) -> Dataset:
        for i in range(1, len(self.time)):
            if not self.time[i] > self.time[i - 1]:
                raise ValueError(
                    f"time[{i}]: {self.time[i]:g} is not after {self.time[i - 1]:g} (times must increase strictly)"
                )
        for name, column in self.columns.items():
            if len(column.values) != len(self.time):
                raise ValueError(
                    f"columns.{name}: {len(column.values)} values for {len(self.time)} sample times "
                    "(each column has one value per time)"
                )
        return self

    @property
    def span(self) -> tuple[float, float]:
        """The first and last sample times."""
        return self.time[0], self.time[-1]

    def value_count(self) -> int:
        """Numbers held: the times and every column's values."""
        return len(self.time) * (1 + len(self.columns))


def value_count(datasets: dict[str, Dataset]) -> int:
    """Numbers held by all the data sets of a document (what ``BONDSTUDIO_MAX_DATA_VALUES`` bounds)."""
    return sum(d.value_count() for d in datasets.values())


__all__ = ["DataColumn", "Dataset", "Interpolation", "Outside", "value_count"]
