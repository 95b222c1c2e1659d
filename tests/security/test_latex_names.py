"""User text in the equations' LaTeX: a junction's label is printed, never read as commands.

The editor renders the equations with KaTeX. A label is free text, so ``\\href{javascript:...}``,
``\\def`` loops, ``\\htmlClass`` or a ``}`` that closes the group early must arrive as the
characters themselves (``\\text{...}`` with every active character escaped), whatever the label.
"""

from __future__ import annotations

import re

from hypothesis import given
from hypothesis import settings as hsettings
from hypothesis import strategies as st

from bondstudio.core.expressions import MAX_LATEX_TEXT, latex_name, latex_text

#: The escapes latex_text writes, each of which prints one character.
ESCAPES = re.compile(r"\\(?:textbackslash\{\}|textasciicircum\{\}|textasciitilde\{\}|[{}$&#%_])")

PAYLOADS = [
    r"\href{javascript:alert(1)}{x}",
    r"x}\href{javascript:alert(1)}{y",
    r"\url{javascript:alert(1)}",
    r"\htmlClass{x}{y}",
    r"\includegraphics{x.png}",
    r"\def\a{\a\a}\a",
    "<img src=x onerror=alert(1)>",
    "$\\$%&#^~_{}",
]


def assert_only_prints(latex: str) -> None:
    """``latex`` is one ``\\text{...}`` group whose body has only escapes and plain characters."""
    assert latex.startswith(r"\text{") and latex.endswith("}"), latex
    body = ESCAPES.sub("", latex[len(r"\text{") : -1])
    assert not set(body) & set("\\{}"), f"an active character is left in {latex!r}"


def test_each_payload_label_becomes_plain_text():
    for label in PAYLOADS:
        assert_only_prints(latex_name(label))
    assert latex_name(PAYLOADS[0]) == r"\text{\textbackslash{}href\{javascript:alert(1)\}\{x\}}"


@hsettings(max_examples=300, deadline=None)
@given(st.text(max_size=80))
def test_any_label_becomes_plain_text(label):
    out = latex_text(label)
    assert_only_prints(out)
    assert "\n" not in out and "\x00" not in out


def test_identifiers_keep_their_symbols():
    assert latex_name("thetaA") == r"\theta_{A}"
    assert latex_name("link1__R31") == r"R_{31}^{\mathrm{link1}}"


def test_a_long_label_is_cut():
    assert latex_text("a b" * 200).count("a") <= MAX_LATEX_TEXT


def test_an_analysed_junction_label_arrives_escaped(client, oscillator):
    label = PAYLOADS[1]
    next(e for e in oscillator["elements"] if e["id"] == "J")["label"] = label
    res = client.post("/api/analyze", json={"model": oscillator})
    assert res.status_code == 200, res.text
    texts = [eq["latex"] for eq in res.json()["equations"]] + [d["latex"] for d in res.json()["definitions"]]
    shown = [t for t in texts if "javascript" in t]
    assert shown, f"the label should be shown in an equation: {texts}"
    for t in shown:
        assert r"\text{x\}\textbackslash{}href\{javascript:alert(1)\}\{y}" in t
        assert r"\href" not in t.replace(r"\textbackslash{}href", "")
