"""The viser server of the app: editor sessions, their playback state and each browser's scene.

One :class:`Viewer` runs per process (start it in the app's lifespan). It owns a
``viser.ViserServer`` bound to 127.0.0.1 on a port of its own (the app proxies it under
``/viser/``), a table of editor *sessions* and an animation thread.

- A session is one editor tab, named by an id the editor makes up (at random: 128 bits, so no
  one guesses another tab's id). The editor pushes the latest
  result into it (:meth:`Viewer.show`), scrubs it (:meth:`Viewer.set_time`) and plays it
  (:meth:`Viewer.set_playback`); it reads the playback time back (:meth:`Viewer.state`) to move
  its plot cursor.
- A browser's viser client is tied to a session by the localStorage item
  ``viser-user:bondstudio-session`` of its page, read when the client connects (the page that
  the app serves at ``/viser/?session=ID`` answers that item from its own URL, so two tabs of
  one browser never mix their sessions). Every client gets its own scene (``client.scene``) and
  its own controls (``client.gui``); all clients of one session show the same time. A browser
  never creates a session: it waits for the editor's first result (a library preview of
  ``/viser/?model=`` without ``session`` gets a session of its own, under a random id, dropped
  when the browser leaves).
- Sessions are kept per *owner* (the client address that posted the first result): one owner
  keeps at most :attr:`Viewer.sessions_per_client`, its own unused-longest going first, so one
  client cannot push out the others' sessions; past :data:`MAX_SESSIONS` in all, the owner with
  the most sessions loses its oldest. A session a browser shows is never dropped.
- Every piece of user text put into viser's markdown (the model's name, series names, units,
  string labels) goes through :func:`bondstudio.viewer.text.markdown_text`.
- The animation thread ticks ``fps`` times a second and sleeps between ticks (a busy loop would
  starve viser's network thread); each tick advances the playing sessions and sends each client
  whose frame changed one atomic batch of poses.
- Each client's camera is placed to fit its scene (:mod:`bondstudio.viewer.framing`: every link,
  pulley and string at every frame of the run in view, with a margin, for the client's own
  width/height) when it first draws a scene or is shown another one, and again when its view
  changes shape (the editor's Enlarge) while nobody has moved the camera; the same pose is the
  target of viser's *Reset View*.
- :meth:`Viewer.export` bakes a session into a self-contained ``.viser`` recording or HTML page
  (viser's own player; no server needed to watch it).
"""

from __future__ import annotations

import contextlib
import io
import logging
import math
import re
import secrets
import threading
from collections import OrderedDict
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from time import monotonic
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from bondstudio.model.scene import Scene
from bondstudio.viewer.framing import CameraPose, frame_scene
from bondstudio.viewer.kinematics import Motion, SceneError, motion
from bondstudio.viewer.text import markdown_text

if TYPE_CHECKING:  # drawing is imported where a view is drawn
    from bondstudio.viewer.drawing import Drawing

log = logging.getLogger("bondstudio.viewer")

#: The localStorage key (without viser's ``viser-user:`` prefix) naming the editor session.
SESSION_KEY = "bondstudio-session"
#: The key naming a library model to show when the session has no result yet (``/viser/?model=``).
MODEL_KEY = "bondstudio-model"
#: The key asking for the control panel folded to its title bar (``/viser/?panel=minimized``: the
#: editor's presenter mode, whose own Play button is beside the view, so nothing covers the links).
PANEL_KEY = "bondstudio-panel"
SESSION_ID = re.compile(r"^[A-Za-z0-9_-]{1,64}$")
SPEEDS = ("0.05", "0.1", "0.25", "0.5", "1", "2")
#: Seconds a browser has to answer which session it belongs to.
HANDSHAKE_TIMEOUT = 5.0
#: At most this many sessions are kept (a session holds up to MAX_FRAMES poses: ~1 MB for the
#: string-tube scenes); a session without browsers is dropped after IDLE_SECONDS unused.
MAX_SESSIONS = 128
IDLE_SECONDS = 4 * 3600.0
#: Sessions one client address keeps (its own unused-longest goes first); the app sets
#: :attr:`Viewer.sessions_per_client` from ``BONDSTUDIO_MAX_VIEWER_SESSIONS_PER_CLIENT``.
MAX_SESSIONS_PER_CLIENT = 16
#: Frames of one exported recording: 3000 is 100 s of playback at 30 fps. Each frame is one
#: ``drawing.show`` and a pause in viser's serializer (measured on the string-tube scene with a
#: 1000-frame result: 6000 frames took 4.1 s of CPU and made 0.7 MB); ``speed=1e-5`` asked for
#: 6 million frames (13 s of CPU), ``speed=1e-9`` for 6e10 (a 500: no memory for the times).
MAX_EXPORT_FRAMES = 3000
#: Frames per second of an exported recording.
EXPORT_FPS = 30.0
#: A result with more output points is shown with this many frames, evenly spread.
MAX_FRAMES = 1000
#: Read-outs and the time slider are refreshed at most this often (Hz) while playing.
GUI_RATE = 10.0
#: A client's view whose width/height changes by more than this share is framed again (when its
#: camera is still where the framing put it).
REFRAME_ASPECT = 0.03
#: The width/height an exported recording is framed for (a browser window, wider than high).
EXPORT_ASPECT = 1.4


def valid_session(session: str) -> bool:
    return bool(SESSION_ID.match(session or ""))


@dataclass
class Session:
    """One editor tab's view: the latest result's motion and the playback state."""

    id: str
    name: str = ""
    scene: Scene | None = None
    motion: Motion | None = None
    revision: int = 0
    time: float = 0.0
    playing: bool = False
    speed: float = 1.0
    loop: bool = True
    used: float = field(default_factory=monotonic)
    #: the client address that made the session ("" for one made by a browser's library preview)
    owner: str = ""
    #: units of the series, for the read-outs (e.g. thetaA: rad)
    units: dict[str, str] = field(default_factory=dict)
    #: bumped on every change of time or playback, for the editor's change stream
    version: int = 0

    @property
    def t_end(self) -> float:
        return float(self.motion.t[-1]) if self.motion is not None else 0.0

    def frame(self) -> int:
        return self.motion.index(self.time) if self.motion is not None else 0

    def state(self) -> dict[str, Any]:
        return {
            "session": self.id,
            "revision": self.revision,
            "name": self.name,
            "time": self.time,
            "t_end": self.t_end,
            "playing": self.playing,
            "speed": self.speed,
            "loop": self.loop,
            "frames": len(self.motion) if self.motion is not None else 0,
            "version": self.version,
        }


class _ClientView:
    """What one connected browser shows: its drawing and its controls."""

    def __init__(self, client, session: Session | None, key: str | None = None):
        self.client = client
        self.session = session
        #: the session id the page named (its ``?session=``), shown once the editor posts to it
        self.key = key
        #: the id of a library preview's session made for this browser alone (dropped with it)
        self.own_session: str | None = None
        self.drawing: Drawing | None = None
        self.revision = -1
        self.gui: dict[str, Any] = {}
        self.gui_time = 0.0
        self.lock = threading.Lock()
        #: the scene the camera was last framed for, the pose and the view's width/height then
        self.framed_scene: Scene | None = None
        self.framed: CameraPose | None = None
        self.framed_aspect = 0.0
        #: the page asked for the control panel folded, and the fold is to be sent once more
        self.fold = False


class Viewer:
    """The app's viser server, its sessions and its animation loop."""

    def __init__(self, host: str = "127.0.0.1", port: int = 0, fps: float = 30.0):
        self.host = host
        self.requested_port = port
        self.fps = fps
        self.server = None
        self.sessions: OrderedDict[str, Session] = OrderedDict()
        self.views: dict[int, _ClientView] = {}
        self._lock = threading.RLock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        #: name -> keyword arguments of :meth:`show` for a library model (set by the app's router);
        #: lets ``/viser/?model=NAME`` show a library model with no editor at all.
        self.loader: Callable[[str], dict[str, Any]] | None = None
        #: sessions one owner (client address) keeps; see MAX_SESSIONS_PER_CLIENT
        self.sessions_per_client = MAX_SESSIONS_PER_CLIENT

    # -- lifecycle -----------------------------------------------------------------------------

    def start(self) -> Viewer:
        import viser

        from bondstudio.viewer.limits import quiet_repeats

        quiet_repeats()  # no log line repeats in a tight loop, whatever floods the sockets
        self.server = viser.ViserServer(host=self.host, port=self.requested_port, verbose=False)
        self.server.gui.configure_theme(show_share_button=False, show_logo=False, control_width="small")
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)
        self._stop.clear()
        self._thread = threading.Thread(target=self._animate, name="bondstudio-viewer", daemon=True)
        self._thread.start()
        log.info("3D viewer (viser) on %s:%d", self.host, self.port)
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2)
            self._thread = None
        if self.server is not None:
            self.server.stop()
            self.server = None

    @property
    def port(self) -> int:
        """The port viser really bound (it takes the next free one if the asked one is busy)."""
        assert self.server is not None, "the viewer is not running"
        return self.server.get_port()

    # -- sessions (called by the API) -----------------------------------------------------------

    def session(self, session_id: str, create: bool = True, owner: str = "") -> Session | None:
        """The session named ``session_id``; made for ``owner`` (a client address) when missing
        and ``create``. Making one may drop the owner's own oldest unwatched session."""
        with self._lock:
            now = monotonic()
            watched = self._watched()
            for old_id, old in list(self.sessions.items()):
                if now - old.used > IDLE_SECONDS and id(old) not in watched:
                    del self.sessions[old_id]
            s = self.sessions.get(session_id)
            if s is None and create:
                s = self.sessions[session_id] = Session(session_id, owner=owner)
                for view in self.views.values():  # browsers waiting for this session
                    if view.session is None and view.key == session_id:
                        view.session = s
                self._evict(s)
            if s is not None:
                s.used = monotonic()
                self.sessions.move_to_end(session_id)
            return s

    def _watched(self) -> set[int]:
        return {id(v.session) for v in self.views.values() if v.session is not None}

    def _evict(self, new: Session) -> None:
        """Past the caps, drop unwatched sessions: first the new session's owner's own oldest,
        then (past MAX_SESSIONS in all) the oldest of whichever owner has the most."""
        watched = self._watched()

        def droppable(owner: str | None = None) -> list[Session]:  # least recently used first
            return [
                s
                for s in self.sessions.values()
                if s is not new and id(s) not in watched and (owner is None or s.owner == owner)
            ]

        def drop(s: Session, why: str) -> None:
            del self.sessions[s.id]
            log.info("3D view: dropped session %s of %s (%s)", s.id, s.owner or "a browser", why)

        own = droppable(new.owner)
        count = sum(1 for s in self.sessions.values() if s.owner == new.owner)
        while count > self.sessions_per_client and own:
            drop(own.pop(0), "its owner's oldest")
            count -= 1
        while len(self.sessions) > MAX_SESSIONS:
            candidates = droppable()
            if not candidates:
                return
            counts: dict[str, int] = {}
            for s in self.sessions.values():
                counts[s.owner] = counts.get(s.owner, 0) + 1
            top = max(counts[s.owner] for s in candidates)  # of the heaviest owners, the LRU session
            drop(next(s for s in candidates if counts[s.owner] == top), "the most sessions")

    def show(
        self,
        session_id: str,
        scene: Scene,
        t,
        series: Mapping[str, np.ndarray],
        parameters: Mapping[str, float],
        name: str = "",
        units: Mapping[str, str] | None = None,
        owner: str = "",
    ) -> Session:
        """Give a session a new result to show; every client of the session redraws at once.
        A new session belongs to ``owner`` (the client address that posted it).

        Raises :class:`SceneError` naming the scene field at fault (e.g. an angle expression that
        names no series of the result)."""
        t = np.asarray(t, dtype=float)
        if len(t) > MAX_FRAMES:  # an animation needs no more frames; keeps a session's memory small
            keep = np.unique(np.linspace(0, len(t) - 1, MAX_FRAMES).round().astype(int))
            t, series = t[keep], {k: np.asarray(v)[keep] for k, v in series.items()}
        m = motion(scene, t, series, parameters)  # outside the lock: it may take a few ms
        s = self.session(session_id, owner=owner)
        assert s is not None  # create=True: made when missing
        with self._lock:
            s.scene, s.motion, s.name, s.units = scene, m, name, dict(units or {})
            s.revision += 1
            s.time = min(s.time, s.t_end)
            s.version += 1
        self._redraw(s)
        return s

    def set_time(self, session_id: str, t: float, playing: bool | None = None) -> Session | None:
        """Show the session at time ``t`` (clamped to its result); None: no such session."""
        s = self.session(session_id, create=False)
        if s is None:
            return None
        with self._lock:
            s.time = min(max(float(t), 0.0), s.t_end) if s.motion is not None else 0.0
            if playing is not None:
                s.playing = playing
            s.version += 1
        self._refresh(s)
        return s

    def set_playback(
        self, session_id: str, playing: bool | None = None, speed: float | None = None, loop: bool | None = None
    ) -> Session | None:
        """Play, pause, set the speed or the loop of a session; None: no such session."""
        s = self.session(session_id, create=False)
        if s is None:
            return None
        with self._lock:
            if playing is not None:
                if playing and s.motion is not None and s.time >= s.t_end:
                    s.time = 0.0  # play again from the start
                s.playing = playing
            if speed is not None:
                s.speed = float(speed)
            if loop is not None:
                s.loop = loop
            s.version += 1
        self._refresh(s)
        return s

    def state(self, session_id: str) -> dict[str, Any] | None:
        s = self.session(session_id, create=False)
        if s is None:
            return None
        state = s.state()
        state["clients"] = sum(1 for v in list(self.views.values()) if v.session is s)
        return state

    # -- export --------------------------------------------------------------------------------

    def export(
        self,
        session_id: str,
        kind: Literal["viser", "html"] = "viser",
        fps: float = EXPORT_FPS,
        speed: float | None = None,
    ) -> bytes:
        """The session's animation as a ``.viser`` recording or a self-contained HTML page.

        Raises ``ValueError`` when ``speed`` makes more than MAX_EXPORT_FRAMES frames."""
        s = self.session(session_id, create=False)
        if s is None or s.motion is None or s.scene is None:
            raise LookupError(f"session {session_id!r} has no result to export")
        return export_recording(s.scene, s.motion, kind=kind, fps=fps, speed=speed or s.speed)

    # -- viser clients -------------------------------------------------------------------------

    def _connect(self, client) -> None:
        """A browser came: build its controls, tie it to the session its page names (which the
        editor may post to later: a browser never makes a session) and draw."""
        try:
            key = client.local_storage.get_item(SESSION_KEY, timeout=HANDSHAKE_TIMEOUT)
        except (TimeoutError, RuntimeError) as exc:
            log.info("3D view: client %d did not say its session (%s)", client.client_id, exc)
            key = None
        view = _ClientView(client, None, key if key and valid_session(key) else None)
        self._build_gui(view)
        client.camera.on_update(lambda camera: self._camera_changed(view))
        with self._lock:
            self.views[client.client_id] = view
            if view.key is not None and view.session is None:
                view.session = self.sessions.get(view.key)
        if view.session is None or view.session.motion is None:
            shown = self._preview(client, view.key)
            if shown is not None:
                with self._lock:
                    view.session = shown
                    view.own_session = None if view.key else shown.id
        try:
            folded = client.local_storage.get_item(PANEL_KEY, timeout=HANDSHAKE_TIMEOUT) == "minimized"
        except (TimeoutError, RuntimeError):
            folded = False
        view.fold = folded
        self._draw(view)
        if folded:
            client.gui.main_panel.minimize()

    def _preview(self, client, key: str | None) -> Session | None:
        """For ``/viser/?model=NAME``: simulate a library model into the client's session ``key``
        (or a session of its own, under a random id, when the page names none), so the view
        works without the editor."""
        if self.loader is None:
            return None
        try:
            name = client.local_storage.get_item(MODEL_KEY, timeout=HANDSHAKE_TIMEOUT)
        except (TimeoutError, RuntimeError):
            return None
        if not name or not valid_session(name):
            return None
        try:
            shown = self.loader(name)
        except Exception as exc:  # an unknown or broken model: say so in the panel, draw nothing
            log.info("3D view: cannot show library model %r: %s", name, exc)
            return None
        sid = key if key is not None else "preview-" + secrets.token_urlsafe(16)
        return self.show(sid, **shown)

    def _disconnect(self, client) -> None:
        with self._lock:
            view = self.views.pop(client.client_id, None)
            if view is not None and view.own_session is not None:
                self.sessions.pop(view.own_session, None)

    def _views_of(self, s: Session) -> list[_ClientView]:
        with self._lock:
            return [v for v in self.views.values() if v.session is s]

    def _redraw(self, s: Session) -> None:
        for view in self._views_of(s):
            self._draw(view)

    def _refresh(self, s: Session) -> None:
        for view in self._views_of(s):
            self._tick_view(view, gui=True)

    def _draw(self, view: _ClientView) -> None:
        """(Re)build a client's drawing for its session's latest result."""
        from bondstudio.viewer.drawing import Drawing

        s = view.session
        client = view.client
        with view.lock:
            try:
                with client.atomic():
                    if view.drawing is not None:
                        view.drawing.remove()
                        view.drawing = None
                    if s is None or s.motion is None or s.scene is None:
                        self._message(view)
                        return
                    view.drawing = Drawing(client.scene, s.scene, s.motion, frame=s.frame())
                    view.revision = s.revision
                    if view.framed_scene != s.scene:  # its first scene, or another model's
                        self._frame(view)
                    self._message(view)
                    self._update_gui(view, force=True)
            except Exception:  # a client that left while being drawn
                log.debug("3D view: could not draw for client %d", client.client_id, exc_info=True)

    def _frame(self, view: _ClientView) -> None:
        """Place a client's camera so its whole scene is in view (caller holds ``view.lock``)."""
        s, client = view.session, view.client
        if s is None or s.scene is None or s.motion is None:
            return
        aspect = _aspect(client)
        try:
            pose = frame_scene(s.scene, s.motion, aspect=aspect)
            _apply_camera(client, pose)
        except (ValueError, FloatingPointError):  # a camera viser refuses: keep the one it has, draw on
            log.info("3D view: could not frame the scene for client %d", client.client_id, exc_info=True)
            return
        view.framed_scene, view.framed, view.framed_aspect = s.scene, pose, aspect

    def _camera_changed(self, view: _ClientView) -> None:
        """A client's camera moved or its view changed shape: frame again when the shape changed
        and the camera is still where the framing put it (nobody turned or zoomed it)."""
        if view.fold:  # viser's client may drop a fold that comes before its panel is placed: again,
            view.fold = False  # now that the browser has drawn (it reports its camera after that)
            view.client.gui.main_panel.minimize()
        pose = view.framed
        if pose is None or abs(_aspect(view.client) / view.framed_aspect - 1) < REFRAME_ASPECT:
            return
        if not _camera_at(view.client, pose) or not view.lock.acquire(blocking=False):
            return
        try:
            with view.client.atomic():
                self._frame(view)
        except Exception:  # a client that left meanwhile
            log.debug("3D view: could not frame client %d", view.client.client_id, exc_info=True)
        finally:
            view.lock.release()

    # -- controls (client.gui) ------------------------------------------------------------------

    def _build_gui(self, view: _ClientView) -> None:
        gui = view.client.gui
        g = view.gui
        g["message"] = gui.add_markdown("")
        g["play"] = gui.add_button("Play", icon=None)
        g["time"] = gui.add_slider("time (s)", min=0.0, max=1.0, step=0.001, initial_value=0.0)
        g["speed"] = gui.add_dropdown("speed", options=SPEEDS, initial_value="1")
        g["loop"] = gui.add_checkbox("loop", initial_value=True)
        g["readout"] = gui.add_markdown("")
        with gui.add_folder("Export", expand_by_default=False):
            g["export_viser"] = gui.add_button("Download .viser recording")
            g["export_html"] = gui.add_button("Download HTML page")

        def session() -> Session | None:
            return view.session

        @g["play"].on_click
        def _(event) -> None:
            s = session()
            if s is not None and event.client is not None:
                self.set_playback(s.id, playing=not s.playing)

        @g["time"].on_update
        def _(event) -> None:
            s = session()
            if s is not None and event.client is not None:  # None: set from here, not by a person
                self.set_time(s.id, float(g["time"].value), playing=False)

        @g["speed"].on_update
        def _(event) -> None:
            s = session()
            if s is not None and event.client is not None:
                self.set_playback(s.id, speed=float(g["speed"].value))

        @g["loop"].on_update
        def _(event) -> None:
            s = session()
            if s is not None and event.client is not None:
                self.set_playback(s.id, loop=bool(g["loop"].value))

        def download(kind: Literal["viser", "html"]):
            def handler(event) -> None:
                s = session()
                if s is None or s.motion is None or event.client is None:
                    return
                # the panel's export never asks for more frames than a recording may have
                data = self.export(s.id, kind, speed=max(s.speed, min_export_speed(s.t_end)))
                ext = "viser" if kind == "viser" else "html"
                event.client.send_file_download(f"{_slug(s.name) or 'bondstudio'}.{ext}", data)

            return handler

        g["export_viser"].on_click(download("viser"))
        g["export_html"].on_click(download("html"))

    def _message(self, view: _ClientView) -> None:
        s = view.session
        if s is None:
            text = (
                "**No editor session.** Open the 3D view from the BondStudio editor (it loads `/viser/?session=...`)."
            )
        elif s.motion is None:
            text = "Waiting for a simulation result from the editor..."
        elif s.scene is None:
            text = "This model has no `scene` section, so there is nothing to draw."
        else:
            text = f"**{markdown_text(s.name or 'model')}**"
        view.gui["message"].content = text

    def _update_gui(self, view: _ClientView, force: bool = False) -> None:
        s, g = view.session, view.gui
        if s is None or s.motion is None:
            return
        now = monotonic()
        if not force and now - view.gui_time < 1.0 / GUI_RATE:
            return
        view.gui_time = now
        slider = g["time"]
        t_end = s.t_end
        if force or slider.max != t_end:
            slider.max = t_end
            slider.step = float(max(t_end / 2000, 1e-6))
        slider.value = float(round(s.time, 6))
        label = "Pause" if s.playing else "Play"
        if g["play"].label != label:
            g["play"].label = label
        speed = _speed_option(s.speed)
        if g["speed"].value != speed:
            g["speed"].value = speed
        if g["loop"].value != s.loop:
            g["loop"].value = s.loop
        g["readout"].content = _readout(s)

    # -- animation -------------------------------------------------------------------------------

    def _animate(self) -> None:
        period = 1.0 / self.fps
        last = monotonic()
        while not self._stop.is_set():
            now = monotonic()
            dt = now - last
            last = now
            with self._lock:
                playing = [s for s in self.sessions.values() if s.playing and s.motion is not None]
                for s in playing:
                    s.time += dt * s.speed
                    if s.time >= s.t_end:
                        if s.loop:
                            s.time = s.time % s.t_end if s.t_end > 0 else 0.0
                        else:
                            s.time, s.playing = s.t_end, False
                    s.version += 1
                views = list(self.views.values())
            for view in views:
                if (
                    view.session is not None
                    and view.session.playing
                    or (
                        view.session is not None
                        and view.drawing is not None
                        and view.drawing.frame != view.session.frame()
                    )
                ):
                    self._tick_view(view, gui=False)
                elif view.session is not None and view.drawing is not None and not view.session.playing:
                    self._settle_gui(view)
            self._stop.wait(max(0.0, period - (monotonic() - now)))

    def _tick_view(self, view: _ClientView, gui: bool) -> None:
        s = view.session
        if s is None:
            return
        if view.revision != s.revision:
            self._draw(view)
            return
        if view.drawing is None or not view.lock.acquire(blocking=False):
            return
        try:
            with view.client.atomic():
                view.drawing.show(s.frame())
                self._update_gui(view, force=gui)
        except Exception:
            log.debug("3D view: client %d gone while animating", view.client.client_id, exc_info=True)
        finally:
            view.lock.release()

    def _settle_gui(self, view: _ClientView) -> None:
        """After playback stops, show the final time and the Play label once."""
        s = view.session
        if s is not None and view.gui.get("play") is not None and view.gui["play"].label != "Play":
            with view.lock:
                self._update_gui(view, force=True)


def _aspect(client) -> float:
    """A client's view width over height (4/3 until its browser has said)."""
    try:
        aspect = float(client.camera.aspect)
    except (AssertionError, ZeroDivisionError, ValueError):
        return 4 / 3
    return aspect if math.isfinite(aspect) and aspect > 0 else 4 / 3


def _camera_at(client, pose: CameraPose) -> bool:
    """Is the client's camera where ``pose`` put it (to a thousandth of the viewing distance)?"""
    try:
        position, look_at = np.asarray(client.camera.position), np.asarray(client.camera.look_at)
    except AssertionError:
        return False
    tol = 1e-3 * pose.distance
    return bool(np.linalg.norm(position - pose.position) < tol and np.linalg.norm(look_at - pose.look_at) < tol)


def _apply_camera(client, pose: CameraPose) -> None:
    """Move a client's camera to ``pose`` (viser's per-client camera API: up, then position, then
    look-at, as the position setter drags the look-at along) and make it the client's *Reset View*
    target (viser's initial-camera messages, sent to this client alone)."""
    cam = client.camera
    cam.fov = pose.fov
    cam.near, cam.far = pose.near, pose.far
    cam.up_direction = pose.up
    cam.position = pose.position
    cam.look_at = pose.look_at
    try:
        from viser import _messages as msgs

        for message in (
            msgs.SetCameraUpDirectionMessage(pose.up, initial=True),
            msgs.SetCameraPositionMessage(pose.position, initial=True),
            msgs.SetCameraLookAtMessage(pose.look_at, initial=True),
            msgs.SetCameraFovMessage(pose.fov, initial=True),
        ):
            # viser's buffer keeps one message per key (the class name): give these keys of their
            # own, or each would replace the live message of its kind queued just before.
            object.__setattr__(message, "_cached_redundancy_key", f"bondstudio-reset:{type(message).__name__}")
            client._websock_connection.queue_message(message)
    except (AttributeError, ImportError, TypeError):  # another viser: Reset View keeps its default
        log.debug("3D view: cannot set the Reset View target", exc_info=True)


def _speed_option(speed: float) -> str:
    return min(SPEEDS, key=lambda o: abs(float(o) - speed))


def _readout(s: Session) -> str:
    m, scene = s.motion, s.scene
    if m is None or scene is None:
        return ""
    i = m.index(s.time)
    rows = [f"t = {m.t[i]:.3f} s of {s.t_end:g} s"]  # user text below: markdown_text
    shown = scene.readouts if scene.readouts is not None else list(m.values)
    for name in shown:
        values = m.values.get(name)
        if values is None:
            continue
        unit = s.units.get(name, "")
        rows.append(f"{markdown_text(name)} = {float(values[i]):.4g}" + (f" {markdown_text(unit)}" if unit else ""))
    for st in scene.strings:
        if m.strings[st.id].tension[i] <= m.strings[st.id].slack_below:
            rows.append(f"{markdown_text(st.label or st.id)}: slack")
    return "  \n".join(rows)


def _slug(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "-", name).strip("-").lower()[:60]


def export_frames(t_end: float, speed: float, fps: float = EXPORT_FPS) -> int:
    """Frames of a recording of ``t_end`` simulated seconds played at ``speed``."""
    from bondstudio.viewer.drawing import frame_count

    return frame_count(t_end, speed, fps)


def min_export_speed(t_end: float, fps: float = EXPORT_FPS) -> float:
    """The smallest speed whose recording has at most MAX_EXPORT_FRAMES frames."""
    return max(t_end, 0.0) * fps / (MAX_EXPORT_FRAMES - 1) * (1 + 1e-9)


def export_recording(
    scene: Scene, m: Motion, kind: Literal["viser", "html"] = "viser", fps: float = EXPORT_FPS, speed: float = 1.0
) -> bytes:
    """Bake a motion into a recording viser plays back with no server.

    The scene is drawn once into a throw-away viser server bound to 127.0.0.1 (nobody connects
    to it), then posed frame by frame with a pause of ``1/fps`` between frames, so the
    recording lasts ``t_end / speed`` seconds."""
    import viser

    from bondstudio.viewer.drawing import Drawing, frame_times

    if not (speed > 0 and math.isfinite(speed)):
        raise ValueError("speed must be a positive number")
    if export_frames(float(m.t[-1]), speed, fps) > MAX_EXPORT_FRAMES:
        raise ValueError(
            f"speed {speed:g} makes more than {MAX_EXPORT_FRAMES} frames; "
            f"use at least {min_export_speed(float(m.t[-1]), fps):.3g}"
        )
    with contextlib.redirect_stdout(io.StringIO()):  # viser prints a banner for every server
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        server.gui.configure_theme(show_share_button=False)
        serializer = server.get_scene_serializer()
        drawing = Drawing(server.scene, scene, m, frame=0)
        pose = frame_scene(scene, m, aspect=EXPORT_ASPECT)
        server.initial_camera.up = pose.up
        server.initial_camera.position = pose.position
        server.initial_camera.look_at = pose.look_at
        server.initial_camera.fov = pose.fov
        for t in frame_times(float(m.t[-1]), speed, fps):
            drawing.show(m.index(float(t)))
            serializer.insert_sleep(float(1.0 / fps))
        if kind == "html":
            return serializer.as_html().encode("utf-8")
        return serializer.serialize()
    finally:
        with contextlib.redirect_stdout(io.StringIO()):
            server.stop()


__all__ = [
    "HANDSHAKE_TIMEOUT",
    "MAX_EXPORT_FRAMES",
    "MODEL_KEY",
    "PANEL_KEY",
    "SESSION_KEY",
    "SceneError",
    "Session",
    "Viewer",
    "export_frames",
    "export_recording",
    "min_export_speed",
    "start_viewer",
    "valid_session",
]


def start_viewer(environ: Mapping[str, str] | None = None) -> Viewer | None:
    """The app's viewer, started; None when ``BONDSTUDIO_VIEWER`` is 0, off, false or no.

    ``BONDSTUDIO_VIEWER_PORT`` picks viser's port on 127.0.0.1 (default 0: any free port; the
    browser never needs it, it goes through the app's ``/viser/`` proxy)."""
    import os

    env = os.environ if environ is None else environ
    if env.get("BONDSTUDIO_VIEWER", "1").strip().lower() in ("0", "off", "false", "no"):
        return None
    raw = env.get("BONDSTUDIO_VIEWER_PORT", "0") or "0"
    try:
        port = int(raw)
    except ValueError:
        raise ValueError(f"BONDSTUDIO_VIEWER_PORT={raw!r} is not a valid int") from None
    return Viewer(host="127.0.0.1", port=port).start()
