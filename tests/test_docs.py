"""The documentation stays true: the exported schema and the worked example of docs/model-format.md."""

import json
import math
import re
from pathlib import Path

import bondstudio as bs
from bondstudio.model import json_schema

DOCS = Path(__file__).resolve().parent.parent / "docs"


def test_exported_schema_matches_the_code():
    on_disk = json.loads((DOCS / "model.schema.json").read_text())
    assert on_disk == json_schema(), "run: bondstudio schema > docs/model.schema.json"


def test_worked_example_runs_and_matches_the_analytic_charge_curve():
    text = (DOCS / "model-format.md").read_text()
    example = re.search(r"```json\n(.*?)```", text, re.S).group(1)
    doc = bs.parse_document(example)
    analysis = bs.analyze(doc)
    assert analysis.ok
    assert analysis.causality == {"b1": "to", "b2": "to", "b3": "from"}
    for line in analysis.to_dict()["equations"]:
        assert line["latex"] in text
    result = bs.simulate(doc, rtol=1e-10, atol=1e-13)
    rc = 1000 * 1e-3
    expected = [1 - math.exp(-t / rc) for t in result.t]
    assert max(abs(a - b) for a, b in zip(result["uC"], expected)) < 1e-6
