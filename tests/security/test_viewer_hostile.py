"""The 3D view played by a hostile user: script in every text it shows, odd paths, results and
exports that ask for unbounded work, and guessed or evicted sessions.

The app runs in uvicorn on 127.0.0.1 with viser behind its ``/viser`` proxy (as in
``tests/viewer``); the markdown viser would render is checked with a CommonMark renderer that,
like viser's, passes raw HTML through.
"""

from __future__ import annotations

import math
import re
import sys
import time
import uuid
from html.parser import HTMLParser
from pathlib import Path

import httpx
import pytest
from hypothesis import given
from hypothesis import settings as hypothesis_settings
from hypothesis import strategies as st
from markdown_it import MarkdownIt

import bondstudio as bs
from bondstudio.settings import Settings
from bondstudio.viewer import service
from bondstudio.viewer.service import Session, Viewer, _ClientView, _readout
from bondstudio.viewer.text import markdown_text

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "viewer"))

from viewer_helpers import MODELS, LiveServer, model  # noqa: E402
from viser_client import ViserTestClient  # noqa: E402

PAYLOADS = [
    '<iframe srcdoc="<script>alert(1)</script>">',
    "<img src=x onerror=alert(1)>",
    "[x](javascript:alert(1))",
    '![x](x" onerror="alert(1))',
    "<script>alert(1)</script>",
    '<a href="javascript:alert(1)">x</a>',
    "<svg onload=alert(1)>",
    "[x]: javascript:alert(1)\n\n[x]",
    "<javascript:alert(1)>",
    "![x](/etc/hostname)",
    "&lt;script&gt;alert(1)&lt;/script&gt;",
    "line\n\n<div onclick=alert(1)>x</div>",
    "**bold** _em_ `code` ~~del~~ | a | b |",
    "http://evil.example www.evil.example",
    "\\<img src=x onerror=alert(1)>",
]

#: Raw HTML on (as viser's rehypeRawDom): a tag that survived escaping would come out as a tag.
RENDER = MarkdownIt("commonmark", {"html": True})


class _Tags(HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.tags: list[tuple[str, dict]] = []
        self.text = ""

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))

    def handle_data(self, data):
        self.text += data


def rendered(markdown: str) -> _Tags:
    parser = _Tags()
    parser.feed(RENDER.render(markdown))
    return parser


def as_shown(text: str) -> str:
    """The text a person should see: each run of line breaks or control characters one space."""
    return re.sub(r"[\x00-\x1f\x7f\u2028\u2029]+", " ", text).strip()


def assert_inert(markdown: str) -> None:
    """No raw tag in the markdown, and what it renders to is text in paragraphs and bold only."""
    assert "<" not in markdown, markdown
    tags = rendered(markdown).tags
    assert {t for t, _ in tags} <= {"p", "strong", "br"}, tags
    assert not any(attrs for _, attrs in tags), tags


@pytest.mark.parametrize("payload", PAYLOADS)
def test_markdown_text_renders_as_exactly_the_text(payload):
    md = markdown_text(payload)
    assert_inert(md)
    assert rendered(md).text.strip() == as_shown(payload)


@hypothesis_settings(max_examples=300, deadline=None)
@given(st.text(max_size=80))
def test_any_text_renders_as_itself(text):
    """Whatever the text, the markdown shows it verbatim (control characters as spaces)."""
    md = markdown_text(text)
    assert_inert(md)
    assert rendered(md).text.strip() == as_shown(text)


def test_viser_never_reads_a_server_file_for_an_image_in_user_text():
    """viser's markdown handle turns ![a](path) into a data: URL of the server's file at path:
    escaped text never has that shape."""
    from viser._gui_handles import _parse_markdown

    for payload in ("![x](/etc/hostname)", "![x](../../../etc/passwd)", "![](x.png)"):
        md = markdown_text(payload)
        assert _parse_markdown(md, None) == md and "data:" not in _parse_markdown(md, None)


class _Content:
    content = ""


def _hostile_session(payload: str) -> Session:
    doc = bs.load_document(MODELS / "string_tube_unlike.json")
    r = bs.simulate(doc)
    from bondstudio.solving.simulate import parameter_values

    v = Viewer()
    for st_ in doc.scene.strings:
        st_.label = payload
    s = v.show(
        "tab-" + uuid.uuid4().hex,
        doc.scene,
        r.t,
        r.series,
        parameter_values(doc, list(doc.parameters)),
        name=payload,
        units={"thetaA": payload, "F1": payload},
    )
    s.time = 0.5  # string 2 is slack then: its label is in the read-out
    return s


@pytest.mark.parametrize("payload", PAYLOADS[:6])
def test_the_panel_markdown_of_a_hostile_model_is_inert(payload):
    """The model's name (the panel's title), the units and the string labels (the read-out), as
    the viewer service writes them."""
    s = _hostile_session(payload)
    view = _ClientView(None, s)
    view.gui["message"] = _Content()
    Viewer()._message(view)
    title = view.gui["message"].content
    assert_inert(title)
    assert rendered(title).text.strip() == as_shown(payload)
    readout = _readout(s)
    assert_inert(readout)
    assert readout.count(markdown_text(payload)) >= 3  # two units and the slack string's label


# -- through the app and a real viser client --------------------------------------------------


@pytest.fixture(scope="module")
def live(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.delenv("BONDSTUDIO_VIEWER", raising=False)
    tmp = tmp_path_factory.mktemp("viewer-hostile")
    settings = Settings(
        data_dir=tmp / "data", models_dir=MODELS, frontend_dir=tmp / "no-frontend", max_viewer_sessions_per_client=3
    )
    with LiveServer(settings) as server:
        yield server
    mp.undo()


@pytest.fixture(scope="module")
def http(live):
    with httpx.Client(base_url=live.url, timeout=30) as client:
        yield client


def _hostile_model(payload: str) -> dict:
    doc = model()
    doc["name"] = payload
    for o in doc["observers"]:
        o["unit"] = payload
    for o in doc["outputs"].values():
        o["unit"] = payload
    for s in doc["scene"]["strings"]:
        s["label"] = payload
    for link in doc["scene"]["links"]:
        if link.get("joint"):
            link["joint"]["label"] = payload
    return doc


def _markdowns(c: ViserTestClient) -> list[str]:
    with c._lock:
        return [p["_markdown"] for p in c.gui.values() if isinstance(p.get("_markdown"), str)]


def test_a_hostile_model_reaches_the_browser_as_text(live, http):
    """A share link or a saved model with script in its name, units and labels, shown through
    /viser/?session=: every markdown the browser gets is inert and still says the text."""
    payload = PAYLOADS[0]
    session = "tab-" + uuid.uuid4().hex
    with ViserTestClient(f"{live.ws_url}/viser", session) as c:
        c.wait_for(lambda c: c.storage_requests, what="the session question")
        r = http.post(f"/api/viewer/{session}/result", json={"model": _hostile_model(payload)})
        assert r.status_code == 200, r.text
        c.wait_for(lambda c: any("alert" in m for m in _markdowns(c)), what="the title")
        http.post(f"/api/viewer/{session}/time", json={"time": 0.5})  # string 2 slack: its label shows
        c.wait_for(lambda c: any("slack" in m for m in _markdowns(c)), what="the read-out")
        for md in _markdowns(c):
            assert_inert(md)
        assert any(rendered(md).text.strip() == payload for md in _markdowns(c))
        labels = [p.get("text") for p in c.props.values() if "text" in p]
        assert any(payload in (t or "") for t in labels)  # scene labels are glyphs, shown as typed


# -- odd paths, unbounded exports and results ---------------------------------------------------


@pytest.mark.parametrize(
    "path",
    [
        "a%20b",
        "%00",
        "..%2F..%2Fetc%2Fpasswd",
        "_bs/",
        "_bs/nope.js",
        "%ff",
        "x" * 3000,
        "index.html/x",
        "_bs/client.js/",
    ],
)
def test_odd_viser_paths_are_a_404_in_the_error_shape(http, path):
    r = http.get("/viser/" + path)
    assert r.status_code == 404, (path, r.status_code, r.text[:200])
    assert r.json()["detail"][0]["code"] == "not-found" and r.json()["detail"][0]["field"] == "path"
    assert r.headers["x-content-type-options"] == "nosniff"
    assert "frame-ancestors 'self'" in r.headers["content-security-policy"]


def _result_body(t, series=None) -> dict:
    return {"model": model(), "result": {"t": t, "series": series if series is not None else {}}}


def _post_raw(http, session: str, raw: str):
    return http.post(f"/api/viewer/{session}/result", content=raw, headers={"content-type": "application/json"})


def test_a_posted_result_must_have_finite_bounded_times(http):
    import json

    session = "tab-" + uuid.uuid4().hex
    doc = json.dumps(model())
    cases = {
        "[0, 1e400]": ("result.t", "body"),  # infinite (the JSON reader may refuse it first)
        "[0, 2, 1]": "result.t",  # decreasing
        "[0, 2000000.0]": "result.t",  # past max_t_end
        "[-1, 1]": "result.t",
        "[1, 1]": "result.t",  # no span
    }
    for t, field in cases.items():
        r = _post_raw(http, session, f'{{"model": {doc}, "result": {{"t": {t}, "series": {{}}}}}}')
        assert r.status_code == 422, (t, r.text[:300])
        assert r.json()["detail"][0]["field"] in ((field,) if isinstance(field, str) else field), (t, r.json())
    r = http.post(f"/api/viewer/{session}/result", json=_result_body([0.0] * 20002))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "result.t"
    r = http.post(f"/api/viewer/{session}/result", json=_result_body([0.0, 1.0, 2.0], {"thetaA": [0.0, 1.0]}))
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "result.series.thetaA"
    r = _post_raw(http, session, f'{{"model": {doc}, "result": {{"t": [0, 1], "series": {{"F1": [0, 1e400]}}}}}}')
    assert r.status_code == 422 and r.json()["detail"][0]["field"] in ("result.series.F1", "body")
    assert http.get(f"/api/viewer/{session}").status_code == 404  # nothing was shown


def test_non_finite_results_are_refused_even_past_the_json_reader():
    """inf and nan that reach the result (a JSON reader that lets them through) name the field."""
    from bondstudio.api.errors import ApiError
    from bondstudio.api.routers.viewer import ResultIn, _series_of

    for t, series, field in [
        ([0.0, math.inf], {}, "result.t"),
        ([0.0, math.nan], {}, "result.t"),
        ([0.0, 1.0], {"F1": [0.0, -math.inf]}, "result.series.F1"),
    ]:
        with pytest.raises(ApiError) as err:
            _series_of(ResultIn(t=t, series=series), 20001, 1e6)
        assert err.value.status == 422 and err.value.problems[0].field == field
    t, series = _series_of(ResultIn(t=[0.0, 1.0], series={"F1": [0.0, None]}), 20001, 1e6)
    assert math.isnan(series["F1"][1])  # null is a gap, drawn as such


def test_a_tiny_export_speed_is_a_422_naming_speed(http):
    """speed=1e-9 was a 500 (no memory for 6e10 frame times), 1e-5 took 13 s of CPU."""
    session = "tab-" + uuid.uuid4().hex
    assert http.post(f"/api/viewer/{session}/result", json={"model": model()}).status_code == 200
    for speed in (1e-9, 1e-5, 0.015):
        t0 = time.process_time()
        r = http.get(f"/api/viewer/{session}/export", params={"format": "viser", "speed": speed})
        assert r.status_code == 422 and r.json()["detail"][0]["field"] == "speed", r.text
        assert "at least" in r.json()["detail"][0]["hint"]
        assert time.process_time() - t0 < 5  # refused before any frame is made
    # a session played slowly exports at the slowest speed a recording may have, or says so
    http.post(f"/api/viewer/{session}/playback", json={"speed": 1e-9})
    r = http.get(f"/api/viewer/{session}/export", params={"format": "html"})
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "speed"
    for bad in ("nan", "inf", "-1", "0"):
        r = http.get(f"/api/viewer/{session}/export", params={"speed": bad})
        assert r.status_code == 422, bad


# -- sessions: unguessable, and no client evicts another's -----------------------------------


def _given_result() -> dict:
    doc = bs.load_document(MODELS / "string_tube_unlike.json")
    r = bs.simulate(doc, points=51)
    return {
        "t": [float(x) for x in r.t],
        "series": {k: [float(x) for x in r[k]] for k in ("thetaA", "thetaP", "F1", "F2")},
    }


def test_one_client_cannot_evict_anothers_session(live, http):
    """The server caps sessions per client address (3 here): a client making many drops its own
    oldest; another address's session stays."""
    body = {"model": model(), "result": _given_result()}
    with httpx.Client(base_url=live.url, timeout=30, transport=httpx.HTTPTransport(local_address="127.0.0.2")) as other:
        theirs = "tab-" + uuid.uuid4().hex
        assert other.post(f"/api/viewer/{theirs}/result", json=body).status_code == 200
    mine = ["tab-" + uuid.uuid4().hex for _ in range(8)]
    for s in mine:
        assert http.post(f"/api/viewer/{s}/result", json=body).status_code == 200
    assert http.get(f"/api/viewer/{theirs}").status_code == 200
    kept = [s for s in mine if http.get(f"/api/viewer/{s}").status_code == 200]
    assert kept == mine[-3:]
    assert live.viewer.sessions[theirs].owner == "127.0.0.2"


def test_a_browser_makes_no_session_and_a_preview_gets_a_random_one(live, http):
    """A socket naming a session it guessed does not create (or evict) anything; it is drawn
    once the editor posts. A library preview without a session gets an unguessable id of its
    own, gone when the browser leaves."""
    guessed = "tab-" + uuid.uuid4().hex
    with ViserTestClient(f"{live.ws_url}/viser", guessed) as c:
        c.wait_for(lambda c: c.storage_requests, what="the session question")
        time.sleep(0.3)
        assert guessed not in live.viewer.sessions  # nothing made for a socket
        assert http.get(f"/api/viewer/{guessed}").status_code == 404
        assert http.post(f"/api/viewer/{guessed}/result", json={"model": model()}).status_code == 200
        c.wait_for(lambda c: "/bs/links/thumb" in c.nodes, what="the links, once posted")
    ids = []
    for _ in range(2):
        with ViserTestClient(f"{live.ws_url}/viser", None, model="string_tube_like") as c:
            c.wait_for(lambda c: "/bs/links/thumb" in c.nodes, what="the preview")
            new = [k for k in live.viewer.sessions if k.startswith("preview-")]
            assert len(new) == 1
            ids.append(new[0])
        deadline = time.monotonic() + 10
        while any(k.startswith("preview-") for k in live.viewer.sessions) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not any(k.startswith("preview-") for k in live.viewer.sessions)  # gone with its browser
    assert ids[0] != ids[1]
    for sid in ids:
        assert len(sid) >= len("preview-") + 20 and "string_tube" not in sid  # 128 random bits


def test_sessions_per_owner_in_the_service(monkeypatch):
    """Service level: past its cap an owner loses its own oldest unwatched session; past
    MAX_SESSIONS the owner with the most loses its oldest; a watched session is never dropped."""
    monkeypatch.setattr(service, "MAX_SESSIONS", 6)
    v = Viewer()
    v.sessions_per_client = 3
    v.session("b1", owner="B")
    v.session("a1", owner="A")
    v.views[1] = _ClientView(None, v.sessions["a1"], key="a1")  # a browser shows a1
    for k in ("a2", "a3", "a4", "a5"):
        v.session(k, owner="A")
    assert [k for k in v.sessions if k.startswith("a")] == ["a1", "a4", "a5"]  # a1 is watched
    for k in ("c1", "c2", "d1"):
        v.session(k, owner=k[0].upper())
    # d1 made 7 > 6: A, with the most (3), lost its oldest unwatched
    assert list(v.sessions) == ["b1", "a1", "a5", "c1", "c2", "d1"]
    v.session("e1", owner="E")  # A and C have 2 each: the one unused longest of theirs goes
    assert list(v.sessions) == ["b1", "a1", "c1", "c2", "d1", "e1"]
