"""A chain of N mass-spring-damper cells as a model document (for benchmarks and tests).

Cell i: a 1-junction (velocity of mass i) carrying I: m and R: b (damping to ground), then a
0-junction (force in spring i) carrying C: 1/k, joined to the next cell. A force source drives the
first mass. Each cell has 2 states and 5 bonds.
"""

from __future__ import annotations


def chain_document(n: int) -> dict:
    elements = [{"id": "F", "type": "Se", "parameters": {"effort": "F0*sin(2*t)"}}]
    bonds = []
    prev = "F"
    for i in range(n):
        v, s = f"v{i}", f"s{i}"
        elements += [
            {"id": v, "type": "1"},
            {"id": f"m{i}", "type": "I", "parameters": {"inertance": "m"}},
            {"id": f"d{i}", "type": "R", "parameters": {"resistance": "b"}},
            {"id": s, "type": "0"},
            {"id": f"k{i}", "type": "C", "parameters": {"stiffness": "k"}},
        ]
        bonds += [
            {"id": f"a{i}", "from": prev, "to": v},
            {"id": f"bm{i}", "from": v, "to": f"m{i}"},
            {"id": f"bd{i}", "from": v, "to": f"d{i}"},
            {"id": f"bs{i}", "from": v, "to": s},
            {"id": f"bk{i}", "from": s, "to": f"k{i}"},
        ]
        prev = s
    return {
        "format": "bondstudio-model",
        "version": 1,
        "name": f"chain of {n} mass-spring-damper cells",
        "parameters": {
            "m": {"value": 1.0, "unit": "kg"},
            "b": {"value": 0.5, "unit": "N s/m"},
            "k": {"value": 100.0, "unit": "N/m"},
            "F0": {"value": 1.0, "unit": "N"},
        },
        "elements": elements,
        "bonds": bonds,
        "simulation": {"t_end": 5.0, "points": 201, "rtol": 1e-6, "atol": 1e-9},
    }
