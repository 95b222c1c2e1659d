"""An unknown name in a value (``F0`` typed before the parameter exists): causality is still
assigned (it does not depend on values), the name is reported as a diagnostic naming the element
and the field, and the model cannot run until the parameter exists (issue #13)."""

from __future__ import annotations

import pytest
from engine_helpers import bond, el, model

from bondstudio.pipeline.analysis import analyze
from bondstudio.services.problems import ApiError
from bondstudio.services.running import analysis_of


def _drive(effort="F0", parameters=None):
    return model(
        [el("S", "Se", effort=effort), el("J", "1"), el("m", "I", inertance=2.0), el("d", "R", resistance=0.5)],
        [bond("b1", "S", "J"), bond("b2", "J", "m"), bond("b3", "J", "d")],
        parameters=parameters,
    )


def test_unknown_name_keeps_every_stroke_and_names_the_field():
    a = analysis_of(_drive())
    assert a.ok is False
    assert a.causality == {"b1": "to", "b2": "to", "b3": "from"}  # as with the parameter defined
    [d] = a.errors
    assert d.code == "unknown-name" and d.elements == ("S",)
    assert d.field == "elements[0].parameters.effort" and "'F0'" in d.message
    assert d.hint and "add a model parameter named F0" in d.hint


def test_the_same_strokes_once_the_parameter_exists():
    defined = analyze(_drive(parameters={"F0": 1.0}))
    assert defined.ok and defined.causality == analysis_of(_drive()).causality


def test_a_broken_expression_is_still_refused():
    with pytest.raises(ApiError) as exc:
        analysis_of(_drive(effort="F0*("))
    assert exc.value.status == 422
