"""User text made safe for viser's markdown: one function, used for every string we put there.

viser 1.1.1 renders a GUI markdown element with react-markdown *and raw HTML* (its
``rehypeRawDom`` plugin), so a model named ``<iframe srcdoc="<script>...">`` would run script in
the app's origin the moment a browser shows it; ``[x](javascript:...)`` would be a link that
runs script on a click. On the server, viser's ``GuiMarkdownHandle.content`` also rewrites
every ``![alt](path)`` into a ``data:`` URL of the *server's* file at ``path`` (it reads it with
imageio), so a model name could read images off the server's disk.

:func:`markdown_text` turns any string into markdown that shows exactly that string as text:

- ``& < > " '`` become character references (``&lt;`` ...): no raw HTML tag can start;
- every other ASCII punctuation character is backslash-escaped (CommonMark allows it for all
  of them): no link, image, emphasis, code span, autolink, table or heading can form, and
  viser's ``![...](...)`` rewrite never matches (``!``, ``[`` and ``(`` are never adjacent);
- line breaks, tabs and other control characters become one space: no new block starts.

What we put into markdown around such text (``**name**``, the read-outs' line breaks) is our
own. Scene labels (``add_label``) are drawn by viser as glyphs in WebGL, not as HTML, and the
scene tree shows node names as React text: those need no escaping (node names are link and
string ids, identifiers by the scene schema).
"""

from __future__ import annotations

import re
import string

#: HTML's five special characters, as character references (markdown decodes them back to text).
_ENTITIES = {"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;"}
#: Every ASCII punctuation character CommonMark lets a backslash escape.
_PUNCTUATION = frozenset(string.punctuation) - set(_ENTITIES)
_CONTROL = re.compile(r"[\x00-\x1f\x7f\u2028\u2029]+")
#: Longer user text is cut (a model name in the panel's title needs no more).
MAX_CHARS = 200


def markdown_text(text: object, max_chars: int = MAX_CHARS) -> str:
    """``text`` as markdown that renders as exactly that text (cut to ``max_chars``, with ``…``)."""
    value = _CONTROL.sub(" ", str(text)).strip()
    if len(value) > max_chars:
        value = value[: max_chars - 1] + "…"
    out = []
    for ch in value:
        if ch in _ENTITIES:
            out.append(_ENTITIES[ch])
        elif ch in _PUNCTUATION:
            out.append("\\" + ch)
        else:
            out.append(ch)
    return "".join(out)


__all__ = ["MAX_CHARS", "markdown_text"]
