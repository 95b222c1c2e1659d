"""The topology key's JSON (``pipeline.analysis._sorted_json``): orjson's with sorted keys, the
standard library's where orjson refuses; the key itself is tested with the equations
(``test_equations.py``: parameter numbers stay out of it, laws and bonds are in it)."""

from __future__ import annotations

import json

import bondstudio as bs
from bondstudio.pipeline.analysis import _sorted_json, topology_key
from tests.engine.engine_helpers import paper, paper_data


def test_the_keys_json_is_the_same_whatever_the_order_of_the_keys():
    one = {"b": [1, {"y": 2.5, "x": "a"}], "a": None}
    two = {"a": None, "b": [1, {"x": "a", "y": 2.5}]}
    assert _sorted_json(one) == _sorted_json(two)
    assert json.loads(_sorted_json(one)) == one


def test_an_integer_orjson_refuses_is_printed_by_the_standard_library():
    data = {"n": 2**70, "m": [1, 2]}
    assert _sorted_json(data) == b'{"m":[1,2],"n":1180591620717411303424}'
    assert _sorted_json({"n": 2**70 + 1}) != _sorted_json({"n": 2**70})


def test_a_parameter_change_keeps_the_key_and_a_law_change_does_not():
    base = topology_key(paper("string_tube_unlike"))
    data = paper_data("string_tube_unlike")
    data["parameters"]["Ks1"]["value"] = 2e5
    data["elements"][0]["description"] = "<b>another text</b>"
    assert topology_key(bs.parse_document(data)) == base
    data["elements"][0]["parameters"]["effort"] = "tau0*sin(2*pi*t)"
    assert topology_key(bs.parse_document(data)) != base
