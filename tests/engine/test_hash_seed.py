"""The same model derives the same equations in every process, whatever Python's hash seed.

A set of strings iterates in an order that ``PYTHONHASHSEED`` decides (random per process by
default), so a walk over one that decides an order made two workers (``serve --workers N``) or
two servers order a torn loop differently: another printed source, other ``value_keys``,
another Jacobian's source (the native code, whose disk cache is keyed by its source, refuses a
model with a loop, so that cache was not hit; a short run's values were the same: a loop's
members in another dependency order compute the same numbers). Each model here is
derived in child processes under several seeds, and everything the derivation gives is compared,
with a short run's values bit for bit. The models: the library's finger (its stops are held
relations) and models with algebraic loops: the finger without its joints' compliance (its
translational inertias in derivative causality: a loop of 90 members, 6 of them tears), the RR
loop, a nonlinear resistor loop, three inertias on one 1-junction (two in derivative causality)
and a 1-junction of nonlinear laws. The loops of the rigid finger, the three inertias and the
nonlinear junction were ordered differently under different seeds before ``equations._tear``
walked by position.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

import bondstudio as bs
from bondstudio.core import expressions as ex
from bondstudio.pipeline.analysis import analyze
from bondstudio.pipeline.equations import Loop
from tests.engine.engine_helpers import FIXTURES, bond, el, model, paper_data, resistor_loop

#: Seeds of the children; "random" is Python's default (a new one in each process).
SEEDS = ["0", "1", "2", "12345", "random"]

#: Seconds a child may take (a budget, not a measured speed).
BUDGET = 300

#: The child: reads ``[[name, document, energy, simulate], ...]`` on stdin and prints, for each,
#: everything its analysis derives (and a short run's values, bit for bit, where asked).
CHILD = r"""
import json, sys
import numpy as np
import bondstudio as bs
from bondstudio.pipeline import native
from bondstudio.pipeline.analysis import analyze
from bondstudio.pipeline.equations import Loop
from bondstudio.pipeline.jacobian import jacobian_code

native.ENABLED = False  # (its source is printed below; nothing is compiled)
out = {}
for name, data, energy, run in json.load(sys.stdin):
    doc = bs.parse_document(data)
    a = analyze(doc, use_cache=False, energy=energy)
    s, c = a.system, a.compiled
    got = {
        "order": [b if isinstance(b, str) else [b.tears, b.order, b.linear] for b in s.order],
        "assignments": list(s.assignments),
        "value_keys": c.value_keys,
        "source": c.source,
        "analysis": json.dumps(a.to_dict(latex=True), sort_keys=True, default=str),
    }
    try:
        got["native_source"] = c.native_source()
    except native.NotCompilable as exc:
        got["native_source"] = "not compilable: " + str(exc)
    code = jacobian_code(c, False)
    got["jacobian_source"] = code.source if code is not None else None
    if run:
        r = bs.simulate(doc, t_end=0.5, points=11, analysis=a)
        got["run"] = {k: np.asarray(v, dtype=float).tobytes().hex() for k, v in [("t", r.t), *sorted(r.series.items())]}
    out[name] = got
print(json.dumps(out))
"""


def rigid_finger() -> dict:
    """The two-link finger with its joints' compliance taken out (as in the vector bond graph
    tests): its translational inertias take derivative causality and form one torn loop."""
    data = paper_data("two_link_finger")
    data["elements"] = [e for e in data["elements"] if e["id"] not in ("j1", "j2", "ground_w")]
    data["bonds"] = [
        {"id": "g1", "from": "ground_v", "to": "link1", "to_port": "O1", "dimension": 3},
        {"id": "c3", "from": "link1", "from_port": "O2", "to": "link2", "to_port": "O2", "dimension": 3},
        {"id": "c7", "from": "tip", "to": "link2", "to_port": "O3", "dimension": 3},
    ]
    data["outputs"] = {}
    return data


def three_inertias() -> dict:
    """Three inertias on one 1-junction (two in derivative causality), a resistor, a spring and
    a transformer to a 0-junction's resistor: a linear loop through the inertias' rates."""
    return model(
        [
            el("J0", "0"),
            el("J1", "1"),
            el("T1", "TF", modulus=2.0),
            el("R0", "R", resistance=1.0),
            el("I1", "I", initial=0.3, inertance=0.5),
            el("R2", "R", resistance=1.0),
            el("I3", "I", initial=0.3, inertance=0.5),
            el("I4", "I", initial=0.3, inertance=0.5),
            el("C5", "C", initial=0.3, stiffness=4.0),
        ],
        [
            bond("b1", "T1", "J0", from_port="p1"),
            bond("b2", "J1", "T1", to_port="p2"),
            bond("b3", "R0", "J1"),
            bond("b4", "J1", "I1"),
            bond("b5", "R2", "J0"),
            bond("b6", "I3", "J1"),
            bond("b7", "I4", "J1"),
            bond("b8", "J1", "C5"),
        ],
        raw=True,
    )


def nonlinear_junction() -> dict:
    """One 1-junction of two resistors, a conductance law, a cubic resistor and two springs (one
    nonlinear, in derivative causality): a nonlinear loop solved by Newton."""
    return model(
        [
            el("J0", "1"),
            el("R0", "R", resistance=1.0),
            el("C1", "C", initial=0.3, stiffness=4.0),
            el("C2", "C", initial=0.3, effort_law="q + q**3"),
            el("R3", "R", effort_law="2*f + f**3"),
            el("R4", "R", resistance=1.0),
            el("R5", "R", flow_law="0.5*e"),
        ],
        [
            bond("b1", "R0", "J0"),
            bond("b2", "J0", "C1"),
            bond("b3", "C2", "J0"),
            bond("b4", "J0", "R3"),
            bond("b5", "J0", "R4"),
            bond("b6", "J0", "R5"),
        ],
        raw=True,
    )


def documents() -> list[tuple[str, dict, bool, bool]]:
    """(name, document, energy, run it) of the models with algebraic loops."""
    finger = paper_data("two_link_finger")
    rr = json.loads((FIXTURES / "rr_loop.json").read_text())
    nonlinear_loop = resistor_loop(r1_law="2*f + f**3")
    return [
        ("finger", finger, False, False),
        ("rigid finger", rigid_finger(), False, False),
        ("rigid finger, energy", rigid_finger(), True, False),
        ("rr loop", rr, False, True),
        ("rr loop, energy", rr, True, False),
        ("nonlinear resistor loop", nonlinear_loop.to_json_dict(), False, True),
        ("three inertias", three_inertias(), False, True),
        ("three inertias, energy", three_inertias(), True, False),
        ("nonlinear junction", nonlinear_junction(), False, True),
    ]


def derive_in_child(seed: str, docs: list[tuple[str, dict, bool, bool]]) -> dict:
    env = {**os.environ, "PYTHONHASHSEED": seed}
    backend = os.path.dirname(os.path.dirname(bs.__file__))
    env["PYTHONPATH"] = os.pathsep.join(p for p in (backend, env.get("PYTHONPATH")) if p)
    done = subprocess.run(
        [sys.executable, "-c", CHILD],
        input=json.dumps(docs),
        capture_output=True,
        text=True,
        env=env,
        timeout=BUDGET,
        check=False,
    )
    assert done.returncode == 0, f"child under PYTHONHASHSEED={seed} failed:\n{done.stderr[-3000:]}"
    return json.loads(done.stdout)


def test_every_hash_seed_derives_the_same_equations_source_and_run():
    docs = documents()
    for name, data, _, _ in docs[1:]:  # (each but the compliant finger has a loop: where the order was the seed's)
        assert analyze(bs.parse_document(data), use_cache=False).system.loops, name
    derived = {seed: derive_in_child(seed, docs) for seed in SEEDS}
    first = derived[SEEDS[0]]
    assert set(first) == {name for name, *_ in docs}
    for seed in SEEDS[1:]:
        for name, got in derived[seed].items():
            for part, value in got.items():
                assert value == first[name][part], f"{name}: {part} under PYTHONHASHSEED={seed} is not seed 0's"


@pytest.mark.parametrize("make", [rigid_finger, three_inertias, nonlinear_junction], ids=lambda f: f.__name__)
def test_a_loops_members_come_after_what_they_read_in_the_assignments_order(make):
    """The order inside a torn loop is a dependency order of its members (the tears known), and
    it starts from the member placed first in the assignments (the document's order of
    elements) among those that read no other member: positions decide, not a set's order."""
    system = analyze(bs.parse_document(make()), use_cache=False).system
    position = {k: i for i, k in enumerate(system.assignments)}
    for loop in system.loops:
        assert isinstance(loop, Loop)
        members = set(loop.tears) | set(loop.order)
        known = set(loop.tears)
        reads = {k: {v for v in ex.variables(system.assignments[k]) if v in members} for k in loop.order}
        for k in loop.order:
            assert reads[k] <= known, f"{k} is computed before {sorted(reads[k] - known)} it reads"
            known.add(k)
        # the first member is the earliest-placed one that reads only tears
        free = [k for k in loop.order if reads[k] <= set(loop.tears)]
        assert loop.order[0] == min(free, key=position.__getitem__)
