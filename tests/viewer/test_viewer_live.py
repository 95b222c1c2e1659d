"""The 3D view end to end: the app on 127.0.0.1, viser behind its /viser/ proxy, a real
WebSocket viser client (tests/viewer/viser_client.py) and the editor's /api/viewer calls."""

from __future__ import annotations

import math
import re
import time
import uuid

import msgspec
import numpy as np
import zstandard
from viewer_helpers import MODELS, model
from viser_client import SUBPROTOCOL, ViserTestClient

import bondstudio as bs
from bondstudio.viewer import page
from bondstudio.viewer.kinematics import axis_angle, quaternion_wxyz


def _session() -> str:
    return "tab-" + uuid.uuid4().hex  # as the editor makes them: 128 random bits


def _socket(live, session, **kw) -> ViserTestClient:
    return ViserTestClient(f"{live.ws_url}/viser", session, **kw)


def _index_wxyz(theta_a: float) -> np.ndarray:
    return quaternion_wxyz(axis_angle([0, 1, 0], np.array([math.pi - theta_a]))[0])


def _same_rotation(q1, q2, tol=1e-6) -> bool:
    return abs(abs(float(np.dot(q1, q2))) - 1.0) < tol


def test_proxy_serves_viser_page_with_no_inline_script(http):
    """viser's self-extracting page is served unpacked: every script is a file of /viser/_bs/,
    the session script first, each answer with the page's policy and nosniff."""
    r = http.get("/viser/?session=abc")
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("text/html")
    assert "content-encoding" not in r.headers  # the page is sent uncompressed
    policy = r.headers["content-security-policy"]
    script_src = next(d for d in policy.split(";") if d.strip().startswith("script-src"))
    assert script_src.split() == ["script-src", "'self'", "'wasm-unsafe-eval'"]
    assert "frame-ancestors 'self'" in policy and r.headers["x-content-type-options"] == "nosniff"
    scripts = re.findall(r"<script\b([^>]*)>(.*?)</script>", r.text, re.S)
    assert len(scripts) == 2 and all('src="_bs/' in attrs and not body.strip() for attrs, body in scripts)
    assert r.text.index("_bs/session.js") < r.text.index("_bs/boot.js")  # the session is read first
    assert "data-p=" not in r.text and len(r.content) < 10_000
    files = {}
    for src in re.findall(r'(?:src|href)="(_bs/[^"]+)"', r.text) + ["_bs/client.js", "_bs/zstd.wasm"]:
        f = http.get("/viser/" + src)
        assert f.status_code == 200, src
        assert f.headers["x-content-type-options"] == "nosniff" and "content-security-policy" in f.headers
        files[src.split("?")[0]] = f
    assert "viser-user:bondstudio-session" in files["_bs/session.js"].text
    assert "viser-user:bondstudio-panel" in files["_bs/session.js"].text
    assert files["_bs/client.js"].headers["content-type"].startswith("text/javascript")
    assert len(files["_bs/client.js"].content) > 1_000_000  # viser's whole bundled client
    assert files["_bs/zstd.wasm"].content[:4] == b"\0asm"
    # the splat sorter (embind: Function(), refused by the policy) starts on first use, not at load
    assert not page._EAGER_SORTER.search(files["_bs/client.js"].text)
    assert ".then(e=>e.arrayBuffer()).then(e=>" in files["_bs/client.js"].text
    assert "immutable" in files["_bs/client.css"].headers["cache-control"]  # tagged ?v=: cached
    r = http.get("/viser?session=abc", follow_redirects=False)
    assert r.status_code == 307 and r.headers["location"] == "/viser/?session=abc"
    r = http.get("/viser/no-such-file.js")
    assert r.status_code == 404 and r.json()["detail"][0]["field"] == "path"
    # a HEAD (some health checks use it) is answered here; viser itself would drop the connection
    r = http.head("/viser/")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")


def test_socket_through_the_proxy_needs_the_viser_subprotocol(live):
    with _socket(live, "x") as c:
        assert c.accepted_subprotocol == SUBPROTOCOL
        c.wait_for(lambda c: c.storage_requests, what="the session question")
    with _socket(live, "x", subprotocol="viser-v0.0.1") as c:
        c.wait_for(lambda c: c.close_code is not None, what="the close")
        assert c.close_code == 1002  # viser's version-mismatch close, relayed


def test_scene_has_the_links_and_follows_the_result(live, http):
    session = _session()
    doc = model()
    result = bs.simulate(bs.load_document(MODELS / "string_tube_unlike.json"))
    with _socket(live, session) as c:
        c.wait_for(lambda c: c.storage_requests, what="the session question")
        r = http.post(f"/api/viewer/{session}/result", json={"model": doc})
        assert r.status_code == 200, r.text
        state = r.json()
        assert state["frames"] == 401 and state["t_end"] == 2.0 and state["clients"] == 1
        assert set(state["series"]) == {"thetaA", "thetaP", "F1", "F2"}
        expected = {
            "/bs/links/index_proximal",
            "/bs/links/index",
            "/bs/links/thumb_proximal",
            "/bs/links/thumb",
            "/bs/links/index/pulley_pA1",
            "/bs/links/thumb/pulley_pP2",
            "/bs/links/index_proximal/axis_index",
            "/bs/links/thumb_proximal/axis_thumb",
            "/bs/tubes/s1",
            "/bs/tubes/s2",
            "/bs/strings/s1",
            "/bs/strings/s2",
        }
        # the scene's nodes arrive one message at a time: wait for the whole scene, not its first link
        c.wait_for(lambda c: expected <= set(c.nodes), what=f"the scene's nodes {sorted(expected)}")
        # at t = 0 the index link is as thetaA(0) says
        c.wait_for(
            lambda c: _same_rotation(c.wxyz["/bs/links/index"], _index_wxyz(result["thetaA"][0])),
            what="the initial pose",
        )
        # scrub to t = 0.5 s: the index link turns to thetaA(0.5)
        r = http.post(f"/api/viewer/{session}/time", json={"time": 0.5})
        assert r.status_code == 200 and r.json()["time"] == 0.5 and not r.json()["playing"]
        i = int(np.searchsorted(result.t, 0.5))
        c.wait_for(
            lambda c: _same_rotation(c.wxyz["/bs/links/index"], _index_wxyz(result["thetaA"][i])),
            what="the pose at t = 0.5 s",
        )
        # string 1 is taut then (red-ish), its points moved
        c.wait_for(lambda c: c.props["/bs/strings/s1"].get("points") is not None, what="string points")
        pts = np.asarray(c.props["/bs/strings/s1"]["points"]).reshape(-1, 2, 3)
        assert len(pts) > 40
        # string 1 pulls while the hand opens (Fig. 9): at t = 0.5 s it is taut, string 2 slack (grey)
        assert result["F1"][i] > 0.01 and result["F2"][i] <= 1e-9
        c1 = np.asarray(c.props["/bs/strings/s1"]["colors"]).reshape(-1, 3)
        c2 = np.asarray(c.props["/bs/strings/s2"]["colors"]).reshape(-1, 3)
        assert c1[0, 0] > 200 and c1[0, 1] < 150  # red-ish
        assert tuple(c2[0]) == (150, 150, 150)


def test_playing_moves_the_links_and_the_time(live, http):
    session = _session()
    with _socket(live, session) as c:
        c.wait_for(lambda c: c.storage_requests, what="the session question")
        assert http.post(f"/api/viewer/{session}/result", json={"model": model()}).status_code == 200
        c.wait_for(lambda c: "/bs/links/index" in c.wxyz, what="the index pose")
        first = c.wxyz["/bs/links/index"].copy()
        r = http.post(f"/api/viewer/{session}/playback", json={"playing": True, "speed": 1.0})
        assert r.json()["playing"]
        time.sleep(0.6)
        state = http.get(f"/api/viewer/{session}").json()
        assert 0.3 < state["time"] < 1.5 and state["playing"]
        c.wait_for(lambda c: not _same_rotation(c.wxyz["/bs/links/index"], first, 1e-4), what="motion")
        n_updates = c.types.count("SetOrientationMessage")
        time.sleep(0.5)
        # about 30 ticks a second, each one batch of poses: not a busy loop, not stalled
        assert 5 < c.types.count("SetOrientationMessage") - n_updates < 4 * 2 * 30
        r = http.post(f"/api/viewer/{session}/playback", json={"playing": False})
        assert not r.json()["playing"]
        t_paused = r.json()["time"]
        time.sleep(0.2)
        assert http.get(f"/api/viewer/{session}").json()["time"] == t_paused


def test_two_tabs_get_different_scenes(live, http):
    a, b = _session(), _session()
    with _socket(live, a) as ca, _socket(live, b) as cb:
        for c in (ca, cb):
            c.wait_for(lambda c: c.storage_requests, what="the session question")
        assert http.post(f"/api/viewer/{a}/result", json={"model": model()}).status_code == 200
        assert (
            http.post(f"/api/viewer/{b}/result", json={"model": model(), "parameters": {"tau0": 0.001}}).status_code
            == 200
        )
        for s in (a, b):
            http.post(f"/api/viewer/{s}/time", json={"time": 0.8})
        for c in (ca, cb):
            c.wait_for(lambda c: "/bs/links/index" in c.wxyz, what="poses")
        time.sleep(0.3)
        assert not _same_rotation(ca.wxyz["/bs/links/index"], cb.wxyz["/bs/links/index"], 1e-3)
        # a third tab with no result yet sees no links at all
        with _socket(live, _session()) as cc:
            cc.wait_for(lambda c: c.storage_requests, what="the session question")
            time.sleep(0.3)
            assert not [n for n in cc.nodes if n.startswith("/bs/links")]
        assert http.get(f"/api/viewer/{a}").json()["clients"] == 1


def test_a_new_result_redraws_and_the_pulley_follows_its_radius(live, http):
    session = _session()
    with _socket(live, session) as c:
        c.wait_for(lambda c: c.storage_requests, what="the session question")
        http.post(f"/api/viewer/{session}/result", json={"model": model()})
        c.wait_for(lambda c: c.props.get("/bs/links/index/pulley_pA1", {}).get("radius") == 0.01, what="r1A")
        r = http.post(f"/api/viewer/{session}/result", json={"model": model(), "parameters": {"r1A": 0.015}})
        assert r.json()["revision"] == 2
        c.wait_for(lambda c: c.props.get("/bs/links/index/pulley_pA1", {}).get("radius") == 0.015, what="new r1A")


def test_the_editor_may_send_the_result_it_has(live, http):
    session = _session()
    doc = bs.load_document(MODELS / "string_tube_unlike.json")
    res = bs.simulate(doc, points=101)
    body = {
        "model": model(),
        "result": {"t": res.t.tolist(), "series": {k: res[k].tolist() for k in ("thetaA", "thetaP", "F1", "F2")}},
    }
    r = http.post(f"/api/viewer/{session}/result", json=body)
    assert r.status_code == 200, r.text
    assert r.json()["frames"] == 101
    body["result"]["series"].pop("F2")
    r = http.post(f"/api/viewer/{session}/result", json=body)
    assert r.status_code == 422
    problem = r.json()["detail"][0]
    assert problem["field"] == "model.scene.strings[1].tension" and "'F2'" in problem["message"]


def test_errors_name_the_field(http):
    doc = model()
    doc.pop("scene")
    r = http.post("/api/viewer/s1/result", json={"model": doc})
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "model.scene"
    doc = model()
    doc["scene"]["links"][1]["joint"]["angle"] = "pi - thetaX"
    r = http.post("/api/viewer/s1/result", json={"model": doc})
    assert r.status_code == 422
    assert r.json()["detail"][0]["field"] == "model.scene.links[1].joint.angle"
    assert http.get("/api/viewer/never-seen").status_code == 404
    assert http.post("/api/viewer/bad%20id/time", json={"time": 0}).status_code == 422
    r = http.post("/api/viewer/s1/result", json={"model": model(), "parameters": {"nope": 1}})
    assert r.status_code == 422


def test_export_recording_and_html(http):
    session = _session()
    assert http.post(f"/api/viewer/{session}/result", json={"model": model()}).status_code == 200
    r = http.get(f"/api/viewer/{session}/export", params={"format": "viser", "speed": 1})
    assert r.status_code == 200 and 'filename="string-tube' in r.headers["content-disposition"]
    raw = r.content
    size = int.from_bytes(raw[:8], "little")
    inner = zstandard.ZstdDecompressor().decompress(raw[8:], max_output_size=size)
    n = int.from_bytes(inner[:8], "little")
    rec = msgspec.msgpack.decode(inner[8 : 8 + n])
    assert rec["viserVersion"] and 1.9 < rec["durationSeconds"] < 2.2
    kinds = {m["type"] for _, m in rec["messages"]}
    assert {"FrameMessage", "CylinderMessage", "SetOrientationMessage", "LineSegmentsMessage"} <= kinds
    turns = [m for _, m in rec["messages"] if m["type"] == "SetOrientationMessage" and m["name"] == "/bs/links/index"]
    assert len(turns) > 30  # the index link moves through the recording
    r = http.get(f"/api/viewer/{session}/export", params={"format": "html"})
    assert r.status_code == 200 and "__VISER_EMBED_DATA__" in r.text
    assert http.get("/api/viewer/nobody/export").status_code == 404


def test_state_events_stream(live, http):
    session = _session()
    http.post(f"/api/viewer/{session}/result", json={"model": model()})
    http.post(f"/api/viewer/{session}/playback", json={"playing": True})
    seen = []
    with http.stream("GET", f"/api/viewer/{session}/events") as r:
        assert r.headers["content-type"].startswith("text/event-stream")
        for line in r.iter_lines():
            if line.startswith("data: "):
                seen.append(msgspec.json.decode(line[6:]))
                if len(seen) == 3:
                    break
    assert seen[0]["session"] == session and seen[-1]["time"] > seen[0]["time"]
    http.post(f"/api/viewer/{session}/playback", json={"playing": False})


def test_viewer_can_be_switched_off(tmp_path, monkeypatch):
    from fastapi.testclient import TestClient

    from bondstudio.api import create_app
    from bondstudio.settings import Settings

    monkeypatch.setenv("BONDSTUDIO_VIEWER", "0")
    app = create_app(
        Settings(data_dir=tmp_path, models_dir=MODELS, frontend_dir=tmp_path / "none", allowed_hosts=("testserver",))
    )
    with TestClient(app) as client:
        assert app.state.services.viewer is None
        r = client.get("/viser/")
        assert r.status_code == 503 and r.json()["detail"][0]["code"] == "viewer-off"


def test_ten_playing_viewers_leave_the_api_responsive(live, http):
    """Ten browsers, each its own session playing: API requests are still answered quickly
    (the animation loop sleeps between ticks and batches each client's frame)."""
    sessions = [_session() for _ in range(10)]
    clients = [_socket(live, s) for s in sessions]
    try:
        for c in clients:
            c.__enter__()
        for c in clients:
            c.wait_for(lambda c: c.storage_requests, what="the session question")
        doc = model()
        for s in sessions:
            assert http.post(f"/api/viewer/{s}/result", json={"model": doc}).status_code == 200
            http.post(f"/api/viewer/{s}/playback", json={"playing": True, "speed": 0.5})
        time.sleep(0.5)
        latencies = []
        for _ in range(30):
            t0 = time.perf_counter()
            assert http.get("/api/health").status_code == 200
            latencies.append(time.perf_counter() - t0)
            time.sleep(0.02)
        latencies.sort()
        # generous bounds (2 cores shared with other work): before the animation loop slept
        # between ticks, requests waited for seconds; Docker's health check gives 4 s
        assert latencies[len(latencies) // 2] < 0.5, latencies
        assert latencies[int(len(latencies) * 0.95)] < 2.0, latencies
        # and every client really is animating
        for c in clients:
            c.wait_for(lambda c: c.types.count("SetOrientationMessage") > 20, what="animation")
    finally:
        for s in sessions:
            http.post(f"/api/viewer/{s}/playback", json={"playing": False})
        for c in clients:
            c.__exit__(None, None, None)


def test_the_panel_controls_drive_the_session(live, http):
    """Play in the 3D panel moves the session's time (so the editor's cursor follows), the
    panel's slider scrubs, and its Export button sends the browser a file."""
    session = _session()
    with _socket(live, session) as c:
        c.wait_for(lambda c: c.storage_requests, what="the session question")
        http.post(f"/api/viewer/{session}/result", json={"model": model()})
        c.wait_for(lambda c: c.gui_by_label("Play") is not None, what="the Play button")
        c.set_gui("Play", True)
        c.wait_for(lambda c: http.get(f"/api/viewer/{session}").json()["playing"], what="playing")
        time.sleep(0.3)
        assert http.get(f"/api/viewer/{session}").json()["time"] > 0.1
        c.wait_for(lambda c: c.gui_by_label("Pause") is not None, what="the button to say Pause")
        c.set_gui("time (s)", 1.25)
        c.wait_for(lambda c: http.get(f"/api/viewer/{session}").json()["time"] == 1.25, what="the scrub")
        assert not http.get(f"/api/viewer/{session}").json()["playing"]
        c.set_gui("Download HTML page", True)
        c.wait_for(lambda c: "FileTransferStartDownload" in c.types, timeout=20, what="a download")


def test_a_library_model_can_be_shown_without_the_editor(live, http):
    """/viser/?model=NAME (a teacher's link, a preview): the library model is simulated with its
    own settings into the page's session, or into one of the page's own."""
    with _socket(live, None, model="string_tube_like") as c:
        c.wait_for(lambda c: "/bs/links/thumb" in c.nodes, what="the like model's links")
        c.wait_for(lambda c: c.gui_by_label("Play") is not None, what="the controls")
    session = _session()
    with _socket(live, session, model="string_tube_unlike") as c:
        c.wait_for(lambda c: "/bs/strings/s2" in c.nodes, what="the strings")
        state = http.get(f"/api/viewer/{session}").json()
        assert state["frames"] == 401 and state["name"].startswith("String-tube transmission I3")
    with _socket(live, _session(), model="no_such_model") as c:
        c.wait_for(lambda c: c.storage_requests >= 2, what="both questions")
        time.sleep(0.3)
        assert not [n for n in c.nodes if n.startswith("/bs/")]


def test_the_presenter_asks_for_the_control_panel_folded(live, http):
    """/viser/?session=ID&panel=minimized (the editor's presenter mode) folds the control panel to
    its title bar, so it covers none of the links; without it the panel stays open."""
    session = _session()
    http.post(f"/api/viewer/{session}/result", json={"model": model()})
    with _socket(live, session, panel="minimized") as c:
        c.wait_for(lambda c: c.panel_collapsed is True, what="the panel folded")
        c.wait_for(lambda c: c.gui_by_label("Play") is not None, what="the controls, still there")
    with _socket(live, session) as c:
        c.wait_for(lambda c: c.gui_by_label("Play") is not None, what="the controls")
        c.wait_for(lambda c: c.storage_requests >= 2, what="the panel question")
        time.sleep(0.3)
        assert c.panel_collapsed is not True


def test_the_page_keeps_notices_off_the_panel_and_folds_it_at_any_width(http):
    """viser's notices ("WebGL unavailable", ...) are moved to the bottom left under the control
    panel by the page's own stylesheet; with ?panel=minimized the page keeps viser's floating
    panel (which folds) instead of its phone layout's bottom sheet (which does not)."""
    r = http.get("/viser/?session=abc&panel=minimized")
    css_src = re.search(r'href="(_bs/bondstudio\.css\?v=[0-9a-f]+)"', r.text)
    assert css_src is not None and r.text.index("_bs/client.css") < css_src.start()  # after viser's own
    css = http.get("/viser/" + css_src.group(1))
    assert css.status_code == 200 and css.headers["content-type"].startswith("text/css")
    rule = css.text.split("}")[0]
    assert ".mantine-Notifications-root" in rule and "bottom:" in rule and "top:auto!important" in rule
    assert "z-index:5!important" in rule  # under the panel's z-index 10
    session_js = http.get("/viser/_bs/session.js").text
    assert page.MOBILE_QUERY == "(max-width:36em)" and page.MOBILE_QUERY in session_js
    assert "q.get('panel')==='minimized'&&window.matchMedia" in session_js
