"""Session bookkeeping of the viewer, without a viser server."""

from __future__ import annotations

import numpy as np
from viewer_helpers import MODELS

import bondstudio as bs
from bondstudio.solving.simulate import parameter_values
from bondstudio.viewer import service
from bondstudio.viewer.service import Viewer, start_viewer, valid_session


def _show(viewer: Viewer, session: str, points: int = 401):
    doc = bs.load_document(MODELS / "string_tube_unlike.json")
    r = bs.simulate(doc, points=points)
    return viewer.show(session, doc.scene, r.t, r.series, parameter_values(doc, list(doc.parameters)), name=doc.name)


def test_long_results_are_shown_with_at_most_max_frames():
    v = Viewer()
    s = _show(v, "a", points=5001)
    assert len(s.motion) == service.MAX_FRAMES and s.motion.t[-1] == 2.0
    assert s.motion.strings["s1"].points.dtype == np.float32


def test_time_and_playback_state():
    v = Viewer()
    _show(v, "a")
    assert v.set_time("a", 5.0).time == 2.0  # clamped to the result
    assert v.set_time("a", -1).time == 0.0
    s = v.set_playback("a", playing=True, speed=0.25, loop=False)
    assert s.playing and s.speed == 0.25 and not s.loop
    v.set_time("a", 2.0)
    assert v.set_playback("a", playing=True).time == 0.0  # play again from the start
    assert v.state("nobody") is None


def test_sessions_are_bounded(monkeypatch):
    monkeypatch.setattr(service, "MAX_SESSIONS", 3)
    v = Viewer()
    for k in "abcd":
        v.session(k)
    assert list(v.sessions) == ["b", "c", "d"]
    monkeypatch.setattr(service, "IDLE_SECONDS", 0.0)
    v.session("e")
    assert list(v.sessions) == ["e"]


def test_session_ids_and_switch():
    assert valid_session("tab-1_A") and not valid_session("") and not valid_session("a b")
    assert not valid_session("x" * 65)
    assert start_viewer({"BONDSTUDIO_VIEWER": "off"}) is None
