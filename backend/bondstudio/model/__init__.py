"""The model document: schema, migrations and loading."""

from bondstudio.model.document import (
    FORMAT,
    VERSION,
    Bond,
    Element,
    ModelDocument,
    Observer,
    Output,
    Parameter,
    Plot,
    Simulation,
    json_schema,
)
from bondstudio.model.load import load_document, parse_document

__all__ = [
    "FORMAT",
    "VERSION",
    "Bond",
    "Element",
    "ModelDocument",
    "Observer",
    "Output",
    "Parameter",
    "Plot",
    "Simulation",
    "json_schema",
    "load_document",
    "parse_document",
]
