"""Helpers of the API tests (a module of its own so that test files can import it)."""

from __future__ import annotations

import json
from pathlib import Path

FIXTURES = Path(__file__).parent / "fixtures"

#: The host names test apps answer: the loopback names and Starlette's TestClient ("testserver").
TEST_HOSTS = ("127.0.0.1", "localhost", "::1", "testserver")


def fixture_model(name: str = "oscillator") -> dict:
    return json.loads((FIXTURES / f"{name}.json").read_text())


def assert_problem(
    response,
    status: int,
    *,
    field: str | None = None,
    code: str | None = None,
    element: str | None = None,
    bond: str | None = None,
) -> dict:
    """The response is an error in the one shape, and some problem names what is expected."""
    assert response.status_code == status, response.text
    body = response.json()
    assert set(body) == {"detail"} and body["detail"], body
    for p in body["detail"]:
        assert {"code", "message", "field", "elements", "bonds", "hint"} <= set(p), p
        assert p["message"]
    matches = [
        p
        for p in body["detail"]
        if (field is None or p["field"] == field or (p["field"] or "").startswith(field))
        and (code is None or p["code"] == code)
        and (element is None or element in p["elements"])
        and (bond is None or bond in p["bonds"])
    ]
    assert matches, f"no problem with field={field} code={code} element={element} bond={bond}: {body}"
    return matches[0]


# -- a real server process ---------------------------------------------------------------------

import os
import signal
import socket
import subprocess
import sys
import time

import httpx


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class ServerProcess:
    """``python -m bondstudio.api.server`` in its own process, on 127.0.0.1."""

    def __init__(
        self, data_dir, models_dir=None, env: dict | None = None, port: int | None = None, host: str | None = None
    ):
        self.port = port or free_port()
        self.host = host
        self.url = f"http://127.0.0.1:{self.port}"
        self.env = {**os.environ, "BONDSTUDIO_LOG_LEVEL": "warning", **(env or {})}
        self.env["BONDSTUDIO_FRONTEND"] = str(data_dir) + "-no-frontend"
        if models_dir is not None:
            self.env["BONDSTUDIO_MODELS"] = str(models_dir)
        self.data_dir = data_dir
        self.proc: subprocess.Popen | None = None
        self.log = None

    def start(self, timeout: float = 90) -> ServerProcess:
        cmd = [sys.executable, "-m", "bondstudio.api.server", "--port", str(self.port), "--data", str(self.data_dir)]
        if self.host:
            cmd += ["--host", self.host]
        self.log = open(f"{self.data_dir}-server-{self.port}.log", "ab")
        self.proc = subprocess.Popen(cmd, env=self.env, stdout=self.log, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"server exited with {self.proc.returncode}: {self.read_log()}")
            try:
                if httpx.get(self.url + "/api/health", timeout=1).status_code == 200:
                    return self
            except httpx.HTTPError:
                pass
            time.sleep(0.05)
        self.kill()
        raise RuntimeError(f"server did not come up in {timeout} s: {self.read_log()}")

    def read_log(self) -> str:
        try:
            with open(f"{self.data_dir}-server-{self.port}.log", "rb") as f:
                return f.read().decode(errors="replace")[-4000:]
        except OSError:
            return ""

    def kill(self) -> None:
        """kill -9: no cleanup of any kind."""
        if self.proc and self.proc.poll() is None:
            os.kill(self.proc.pid, signal.SIGKILL)
            self.proc.wait(10)
        if self.log:
            self.log.close()

    def stop(self) -> None:
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.kill()
        if self.log:
            self.log.close()

    def __enter__(self) -> ServerProcess:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()
