"""A minimal viser client for tests: speaks viser's wire format over a real WebSocket.

It answers the server's localStorage request for the session key (as the browser page does),
decodes every batch the server sends (8-byte sizes, zstd-compressed msgpack, aligned binary
buffers) and keeps the latest state of each scene node: created nodes, positions,
orientations, property updates (with binary arrays decoded to numpy) and removals.
"""

from __future__ import annotations

import asyncio
import threading
import time
from typing import Any

import msgspec
import numpy as np
import viser
import websockets
import zstandard

SUBPROTOCOL = f"viser-v{viser.__version__}"


def decode_batch(raw: bytes) -> list[dict[str, Any]]:
    """The messages of one server->client frame, binary placeholders replaced by numpy arrays."""
    inner_len = int.from_bytes(raw[0:8], "little")
    comp_len = int.from_bytes(raw[8:16], "little")
    inner = zstandard.ZstdDecompressor().decompress(raw[16 : 16 + comp_len], max_output_size=inner_len)
    payload = msgspec.msgpack.decode(inner)
    offset = 16 + comp_len
    buffers = []
    for n in payload.get("binaryBufferLengths", ()):
        offset += (8 - offset % 8) % 8
        buffers.append(raw[offset : offset + n])
        offset += n

    def fill(v):
        if isinstance(v, dict):
            if "__binary_index" in v and "dtype" in v:
                return np.frombuffer(buffers[v["__binary_index"]], dtype=np.dtype(v["dtype"]))
            return {k: fill(x) for k, x in v.items()}
        if isinstance(v, list):
            return [fill(x) for x in v]
        return v

    return [fill(m) for m in payload["messages"]]


class ViserTestClient:
    """One viser client in a background thread; read its scene with :attr:`nodes` and friends."""

    def __init__(
        self,
        url: str,
        session: str | None,
        subprotocol: str | None = SUBPROTOCOL,
        model: str | None = None,
        panel: str | None = None,
        headers: dict[str, str] | None = None,
    ):
        self.url = url
        self.headers = headers  # sent with the handshake (Origin, Cookie)
        self.session = session
        self.model = model
        self.panel = panel
        self.subprotocol = subprotocol
        self.nodes: dict[str, str] = {}  # name -> message type that created it
        self.props: dict[str, dict[str, Any]] = {}
        self.position: dict[str, np.ndarray] = {}
        self.wxyz: dict[str, np.ndarray] = {}
        self.gui: dict[str, dict[str, Any]] = {}  # uuid -> props (label, value, ...)
        self.types: list[str] = []
        self.close_code: int | None = None
        self.accepted_subprotocol: str | None = None
        self.storage_requests = 0
        self.panel_collapsed: bool | None = None  # the last fold the server asked of a panel
        #: camera messages from the server, in order: (type, value, initial)
        self.camera: list[tuple[str, Any, bool]] = []
        self._lock = threading.RLock()
        self._ready = threading.Event()
        self._stop = threading.Event()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._thread = threading.Thread(target=self._run, daemon=True)

    def __enter__(self) -> ViserTestClient:
        self._thread.start()
        if not self._ready.wait(10):
            raise TimeoutError("the viser client did not connect")
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join(5)

    def _run(self) -> None:
        asyncio.run(self._main())

    async def _main(self) -> None:
        protocols = [self.subprotocol] if self.subprotocol else None
        try:
            async with websockets.connect(
                self.url, subprotocols=protocols, max_size=None, additional_headers=self.headers
            ) as ws:
                self._loop, self._ws = asyncio.get_running_loop(), ws
                self.accepted_subprotocol = ws.subprotocol
                # viser counts a client as connected at its first camera message (as a page sends)
                await ws.send(
                    msgspec.msgpack.encode(
                        {
                            "type": "ViewerCameraMessage",
                            "wxyz": [1.0, 0, 0, 0],
                            "position": [0.0, -0.2, 0],
                            "fov": 1.0,
                            "near": 0.01,
                            "far": 100.0,
                            "image_height": 480,
                            "image_width": 640,
                            "look_at": [0.0, 0, 0],
                            "up_direction": [0.0, 0, 1],
                        }
                    )
                )
                self._ready.set()
                while not self._stop.is_set():
                    try:
                        raw = await asyncio.wait_for(ws.recv(), 0.1)
                    except TimeoutError:
                        continue
                    for m in decode_batch(raw):
                        await self._handle(ws, m)
        except websockets.ConnectionClosed as exc:
            self.close_code = exc.rcvd.code if exc.rcvd else None
        except websockets.InvalidStatus as exc:  # refused before it opened (an HTTP status)
            self.close_code = exc.response.status_code
        finally:
            self._ready.set()

    async def _handle(self, ws, m: dict[str, Any]) -> None:
        kind = m.get("type", "")
        with self._lock:
            self.types.append(kind)
            name = m.get("name")
            if kind == "LocalStorageGetItemRequestMessage":
                self.storage_requests += 1
                value = {
                    "bondstudio-session": self.session,
                    "bondstudio-model": self.model,
                    "bondstudio-panel": self.panel,
                }.get(m["key"])
                await ws.send(
                    msgspec.msgpack.encode(
                        {
                            "type": "LocalStorageGetItemResponseMessage",
                            "value": value,
                            "error": None,
                            "request_uuid": m["request_uuid"],
                        }
                    )
                )
            elif kind == "SetPositionMessage":
                self.position[name] = np.asarray(m["position"], float)
            elif kind == "SetOrientationMessage":
                self.wxyz[name] = np.asarray(m["wxyz"], float)
            elif kind == "RemoveSceneNodeMessage":
                self.nodes.pop(name, None)
                self.props.pop(name, None)
            elif kind == "SceneNodeUpdateMessage":
                self.props.setdefault(name, {}).update(m["updates"])
            elif kind == "GuiUpdateMessage":
                self.gui.setdefault(m["uuid"], {}).update(m["updates"])
            elif kind == "GuiSetPanelCollapsedMessage":
                self.panel_collapsed = bool(m["collapsed"])
            elif kind.startswith("SetCamera"):
                value = next((m[k] for k in ("position", "look_at", "fov", "near", "far") if k in m), None)
                self.camera.append((kind, value, bool(m.get("initial"))))
            elif kind.endswith("Message") and name is not None and "props" in m:
                self.nodes[name] = kind
                self.props[name] = dict(m["props"])
            elif "uuid" in m and "props" in m and kind.startswith("Gui"):
                self.gui[m["uuid"]] = dict(m["props"])

    def wait_for(self, predicate, timeout: float = 10.0, what: str = "a condition"):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self._lock:
                try:
                    value = predicate(self)
                except (KeyError, IndexError):
                    value = None
            if value:
                return value
            time.sleep(0.02)
        raise AssertionError(f"timed out waiting for {what}; saw nodes {sorted(self.nodes)[:30]}")

    def send(self, message: dict[str, Any]) -> None:
        """Send one client->server message (msgpack, as the page does)."""
        asyncio.run_coroutine_threadsafe(self._ws.send(msgspec.msgpack.encode(message)), self._loop).result(5)

    def set_gui(self, label: str, value: Any) -> None:
        """Act on a control as a person would: press a button (True) or set a value."""
        with self._lock:
            uuid = next(u for u, p in self.gui.items() if p.get("label") == label)
        self.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}})

    def gui_by_label(self, label: str) -> dict[str, Any] | None:
        with self._lock:
            for props in self.gui.values():
                if props.get("label") == label:
                    return props
        return None
