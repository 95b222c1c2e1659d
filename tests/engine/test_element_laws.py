"""The table of element laws (bondstudio.pipeline.laws) agrees with the element library.

Every element type of the library has its entry, every entry names a library type and carries
the library's causality rule, and the import refuses a table that disagrees (checked in a fresh
interpreter, so this process keeps its modules).
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace

from engine_helpers import bond, el, model

import bondstudio as bs
from bondstudio.elements.types import ELEMENT_TYPES
from bondstudio.pipeline.laws import ELEMENT_LAWS, INDIFFERENT, check_laws


def test_every_library_type_has_its_laws_and_every_entry_a_type():
    assert set(ELEMENT_LAWS) == set(ELEMENT_TYPES)
    assert check_laws(ELEMENT_LAWS, ELEMENT_TYPES) == []


def test_each_entry_carries_the_rule_the_library_declares():
    for name, laws in ELEMENT_LAWS.items():
        assert laws.causality.name == ELEMENT_TYPES[name].causality, name


def test_storage_laws_name_the_parameters_of_their_type_and_return_what_the_state_gives():
    storage = {name for name, spec in ELEMENT_TYPES.items() if spec.category == "storage"}
    assert {name for name, laws in ELEMENT_LAWS.items() if laws.storage is not None} == storage == {"I", "C"}
    for name in storage:
        laws = ELEMENT_LAWS[name].storage
        assert laws is not None
        spec = ELEMENT_TYPES[name]
        choice = {p.name for p in spec.parameters if p.choice == "law"}
        assert {*laws.linear, laws.nonlinear} == choice, name
        # an inertia's momentum gives its flow (it receives effort), a capacitor's displacement its effort
        assert laws.returns == {"p": "f", "q": "e"}[spec.state or ""]
        assert ELEMENT_LAWS[name].receives_effort is (laws.returns == "f")


def test_sources_and_junctions_entries_match_their_categories():
    assert ELEMENT_LAWS["Se"].receives_effort is False and ELEMENT_LAWS["Sf"].receives_effort is True
    assert {n for n, laws in ELEMENT_LAWS.items() if laws.common} == {"0", "1"}
    assert ELEMENT_LAWS["0"].common == "e" and ELEMENT_LAWS["1"].common == "f"
    delivers = {n for n, laws in ELEMENT_LAWS.items() if laws.work == "delivers"}
    assert delivers == {"Se", "Sf", "NCTF"} and ELEMENT_LAWS["R"].work == "absorbs"


def test_check_laws_names_each_disagreement():
    missing = {k: v for k, v in ELEMENT_LAWS.items() if k != "GY"}
    assert check_laws(missing, ELEMENT_TYPES) == ["element type 'GY' has no entry in ELEMENT_LAWS"]
    extra = {**ELEMENT_LAWS, "Q": ELEMENT_LAWS["R"]}
    assert check_laws(extra, ELEMENT_TYPES) == ["ELEMENT_LAWS entry 'Q' names no element type of the library"]
    wrong_rule = {**ELEMENT_LAWS, "C": replace(ELEMENT_LAWS["C"], causality=INDIFFERENT)}
    assert check_laws(wrong_rule, ELEMENT_TYPES) == [
        "C: ELEMENT_LAWS rule 'indifferent', library rule 'preferred-integral'"
    ]
    storage = ELEMENT_LAWS["I"].storage
    assert storage is not None
    wrong_law = {**ELEMENT_LAWS, "I": replace(ELEMENT_LAWS["I"], storage=replace(storage, nonlinear="effort_law"))}
    assert check_laws(wrong_law, ELEMENT_TYPES) == ["I: ELEMENT_LAWS storage law 'effort_law' is not a parameter of I"]


def test_the_import_refuses_a_library_type_without_laws():
    # (importing any bondstudio module imports the package, and with it the pipeline: the
    # table is checked again by running its module once more after the library changed)
    code = (
        "import importlib\n"
        "import bondstudio.elements.types as t\n"
        "import bondstudio.pipeline.laws as laws\n"
        "t.ELEMENT_TYPES['Q'] = t.ELEMENT_TYPES['R']\n"
        "try:\n"
        "    importlib.reload(laws)\n"
        "except ImportError as exc:\n"
        "    print(exc)\n"
        "else:\n"
        "    print('imported')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert out.stdout.strip() == (
        "element laws disagree with the element library: element type 'Q' has no entry in ELEMENT_LAWS"
    )


def test_the_table_drives_the_equations_of_each_element():
    """A driven mass-spring-damper on a 1-junction: each element's equations come from its entry."""
    doc = model(
        [
            el("F", "Se", effort="sin(t)"),
            el("m", "I", inertance=2.0),
            el("k", "C", stiffness=4.0),
            el("c", "R", resistance=0.5),
            el("J", "1"),
        ],
        [bond("b1", "F", "J"), bond("b2", "J", "m"), bond("b3", "J", "k"), bond("b4", "J", "c")],
    )
    a = bs.analyze(doc, use_cache=False, energy=True)
    assert a.ok and a.system is not None
    system = a.system
    assert [(s.name, s.kind) for s in system.states] == [
        ("m.p", "p"),
        ("k.q", "q"),
        ("F.W", "work"),
        ("c.W", "work"),
    ]
    by_element: dict[str, list[str]] = {}
    for key, element in system.origins.items():
        by_element.setdefault(element, []).append(key)
    # the source sets its effort (and, asked for works, the work it delivers); the inertia returns
    # its flow and integrates its effort, the spring the reverse; the damper, given the common
    # flow, returns its effort; the junction shares the flow and sums the efforts
    assert by_element == {
        "F": ["e:b1", "dw:F"],
        "m": ["f:b2", "dx:m", "E:m"],
        "k": ["e:b3", "dx:k", "E:k"],
        "c": ["e:b4", "dw:c"],
        "J": ["f:b1", "f:b3", "f:b4", "e:b2"],
    }
    assert system.energies == {"m": "E:m", "k": "E:k"}
