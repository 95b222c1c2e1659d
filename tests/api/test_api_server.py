"""The real server process: loopback by default, `bondstudio serve`, a runaway simulation does
not stop it serving others, and the latency benchmark runs."""

from __future__ import annotations

import subprocess
import sys
import threading
import time
from pathlib import Path

import httpx
import pytest
from api_helpers import ServerProcess, fixture_model, free_port

from bondstudio.settings import REPO_ROOT


def listening(port: int) -> set[str]:
    """Local addresses (hex, as in /proc/net/tcp) with a listening socket on ``port``."""
    out = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            local, state = line.split()[1], line.split()[3]
            addr, p = local.rsplit(":", 1)
            if state == "0A" and int(p, 16) == port:
                out.add(addr)
    return out


def test_binds_loopback_only_by_default(tmp_path):
    with ServerProcess(tmp_path / "data") as server:
        addrs = listening(server.port)
        assert addrs == {"0100007F"}, addrs  # 127.0.0.1, and not 0.0.0.0 or ::
        assert httpx.get(server.url + "/api/health").json()["ok"] is True


class BondstudioServe:
    """``bondstudio serve`` as a user starts it, on a free port, with a bare environment; its
    printed output is ``out`` once the block ends."""

    def __init__(self, tmp_path: Path, log_level: str):
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.data = tmp_path / "data"
        self.out = ""
        self._env = {
            "PATH": "/usr/bin:/bin",
            "BONDSTUDIO_LOG_LEVEL": log_level,
            "BONDSTUDIO_FRONTEND": str(tmp_path / "none"),
        }

    def __enter__(self) -> BondstudioServe:
        exe = Path(sys.executable).with_name("bondstudio")
        self.proc = subprocess.Popen(
            [str(exe), "serve", "--port", str(self.port), "--data", str(self.data)],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            env=self._env,
        )
        for _ in range(600):
            try:
                if httpx.get(self.url + "/api/health", timeout=1).status_code == 200:
                    break
            except httpx.HTTPError:
                time.sleep(0.05)
        return self

    def __exit__(self, *_exc) -> None:
        self.proc.terminate()
        self.out, _ = self.proc.communicate(timeout=10)


def test_bondstudio_serve_starts_the_whole_app(tmp_path):
    with BondstudioServe(tmp_path, "warning") as server:
        health = httpx.get(server.url + "/api/health").json()
        assert health["ok"] and health["library"] >= 1  # the repository's models/ by default
        assert "string_tube_unlike" in httpx.get(server.url + "/").text
        assert (server.data / "bondstudio.sqlite").exists()
    assert server.url in server.out  # the address is printed


def test_the_apps_own_log_lines_are_written_at_info(tmp_path):
    """``BONDSTUDIO_LOG_LEVEL=info`` writes the app's own loggers (``bondstudio.*``: sign-ins,
    workers, the 3D view) beside uvicorn's, each naming its logger; before, none of them came out
    (no handler: Python's last resort writes warnings only)."""
    with BondstudioServe(tmp_path, "info") as server:
        assert httpx.get(server.url + "/api/health").json()["ok"]
    assert "bondstudio.viewer: 3D viewer (viser) on 127.0.0.1:" in server.out, server.out


def test_runaway_simulation_is_stopped_while_others_are_served(tmp_path):
    runaway = {
        "model": fixture_model(),
        "parameters": {"k": 1e9, "b": 0},
        "method": "RK45",
        "rtol": 1e-12,
        "atol": 1e-14,
        "t_end": 1000,
        "points": 11,
    }
    with ServerProcess(
        tmp_path / "data", env={"BONDSTUDIO_TIME_BUDGET": "6", "BONDSTUDIO_MAX_SIMULATIONS": "2"}
    ) as server:
        outcome = {}

        def run():
            t0 = time.monotonic()
            outcome["response"] = httpx.post(server.url + "/api/simulate", json=runaway, timeout=30)
            outcome["seconds"] = time.monotonic() - t0

        t = threading.Thread(target=run)
        t.start()
        time.sleep(0.5)
        assert t.is_alive()  # the runaway is running now
        ok = httpx.post(server.url + "/api/simulate", json={"model": fixture_model(), "points": 101}, timeout=30)
        assert ok.status_code == 200
        assert httpx.get(server.url + "/api/elements").status_code == 200
        assert t.is_alive()  # both were served while the runaway still ran
        t.join(30)
        r = outcome["response"]
        assert r.status_code == 422 and r.json()["detail"][0]["code"] == "time-budget"
        assert outcome["seconds"] < 15


def test_latency_benchmark_runs(tmp_path):
    out = subprocess.run(
        [
            sys.executable,
            str(REPO_ROOT / "bench" / "api_latency.py"),
            "--requests",
            "5",
            "--clients",
            "2",
            "--seconds",
            "0.5",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0, out.stderr
    assert "median" in out.stdout and "simulations/s" in out.stdout and "0 errors" in out.stdout
    assert "live channel" in out.stdout and "ratio" in out.stdout


def test_live_channel_over_a_real_socket(tmp_path):
    import json

    from websockets.exceptions import InvalidStatus
    from websockets.sync.client import connect

    with ServerProcess(tmp_path / "data") as server:
        ws_url = server.url.replace("http://", "ws://") + "/api/live"
        with connect(ws_url, origin=server.url, open_timeout=30) as ws:  # as the editor's page does
            # the client offers permessage-deflate, as browsers do; the server declines by default
            assert ws.protocol.extensions == []
            ws.send(
                json.dumps({"type": "simulate", "id": 1, "model": fixture_model(), "points": 11, "series": ["K.q"]})
            )
            answer = json.loads(ws.recv(timeout=30))
            assert answer["type"] == "result" and answer["id"] == 1 and len(answer["series"]["K.q"]) == 11
            ws.send(json.dumps({"type": "simulate", "id": 2, "parameters": {"k": 500}, "points": 11}))
            assert json.loads(ws.recv(timeout=30))["id"] == 2
        with pytest.raises(InvalidStatus) as refused:  # another site's page
            with connect(ws_url, origin="http://evil.example", open_timeout=30):
                pass
        assert refused.value.response.status_code == 403


def test_websocket_compression_is_a_setting(tmp_path):
    from websockets.sync.client import connect

    with ServerProcess(tmp_path / "data", env={"BONDSTUDIO_WS_COMPRESSION": "1"}) as server:
        with connect(server.url.replace("http://", "ws://") + "/api/live", open_timeout=30) as ws:
            assert [e.name for e in ws.protocol.extensions] == ["permessage-deflate"]
