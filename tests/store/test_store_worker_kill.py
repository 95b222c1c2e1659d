"""kill -9 of one of ``bondstudio serve --workers 2``'s worker processes during a burst of saves
through the API loses no acknowledged save, on each store (SQLite, PostgreSQL: see conftest.py).

Six clients save revisions over keep-alive connections (so each stays with one worker); once
both workers have acknowledged saves, one worker is killed (SIGKILL: no cleanup of any kind)
while its saves are in flight, each save holding its transaction a little
(``BONDSTUDIO_TEST_SAVE_PAUSE``). The burst goes on through the other worker (and the one
uvicorn starts in place of the killed one). Then the server stops and the store is opened
directly: every save answered 200 is there, with its message and document, and the revisions of
each model are numbered 1, 2, 3... with no gap. (tests/store/test_store_durability.py kills a
process using the store directly; this one kills a server worker between HTTP and the store.)"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import httpx

from bondstudio.store import open_store

ROOT = Path(__file__).resolve().parents[2]
WORKER = "x-bondstudio-worker"
#: Acknowledged saves from each worker before the kill, and after it in all.
BEFORE, AFTER = 10, 20
#: Seconds for the server to come up and for the burst (budgets, not measured speeds).
BUDGET = 120
CLIENTS = 6


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _worker_pids(parent: int) -> list[int]:
    """The uvicorn worker processes of the server ``parent`` (spawned children)."""
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            cmdline = (entry / "cmdline").read_bytes()
        except OSError:  # gone meanwhile
            continue
        ppid = int(stat.rsplit(")", 1)[1].split()[1])
        if ppid == parent and b"spawn_main" in cmdline:
            pids.append(int(entry.name))
    assert len(pids) == 2, f"worker processes of {parent}: {pids}"
    return sorted(pids)


def _model() -> dict:
    return json.loads((ROOT / "tests" / "api" / "fixtures" / "oscillator.json").read_text())


def test_kill_9_of_a_worker_during_a_burst_of_saves_loses_no_acknowledged_save(store_url, tmp_path):
    port = _free_port()
    env = {
        **os.environ,
        "BONDSTUDIO_WORKERS": "2",
        "BONDSTUDIO_VIEWER": "0",
        "BONDSTUDIO_LOG_LEVEL": "warning",
        "BONDSTUDIO_SAVES_PER_MINUTE": "1000000",
        "BONDSTUDIO_TEST_SAVE_PAUSE": "0.01",
        "BONDSTUDIO_FRONTEND": str(tmp_path / "no-frontend"),
        "BONDSTUDIO_DATABASE_URL": store_url,
    }
    log = open(tmp_path / "server.log", "wb")
    server = subprocess.Popen(
        [sys.executable, "-m", "bondstudio.api.server", "--port", str(port), "--data", str(tmp_path / "data")],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    url = f"http://127.0.0.1:{port}"
    acked: list[tuple[str, int, str, str]] = []  # (model, revision, message, worker)
    lock = threading.Lock()
    stop = threading.Event()
    errors: list[str] = []
    try:
        deadline = time.monotonic() + BUDGET
        while True:
            assert server.poll() is None and time.monotonic() < deadline, (tmp_path / "server.log").read_text()
            try:
                if httpx.get(url + "/api/health", timeout=1).status_code == 200:
                    break
            except httpx.HTTPError:
                time.sleep(0.1)
        model = _model()
        with httpx.Client(base_url=url, timeout=30) as c:
            ids = [c.post("/api/models", json={"name": f"m{i}", "model": model}).json()["id"] for i in range(CLIENTS)]

        def burst(i: int) -> None:
            try:
                save(i)
            except Exception as exc:  # seen by the test, not lost in the thread
                errors.append(repr(exc))

        def save(i: int) -> None:
            client = httpx.Client(base_url=url, timeout=30)
            k = 0
            while not stop.is_set():
                k += 1
                message = f"c{i} s{k}"
                try:
                    r = client.put(f"/api/models/{ids[i]}", json={"model": model, "message": message})
                except httpx.HTTPError:  # the worker died under this connection: a new one
                    client.close()
                    client = httpx.Client(base_url=url, timeout=30)
                    continue
                if r.status_code == 200:
                    with lock:  # acknowledged: the store committed it before answering
                        acked.append((ids[i], r.json()["revision"], message, r.headers[WORKER]))
                elif r.status_code not in (503,):
                    errors.append(f"{r.status_code} {r.text[:300]}")
            client.close()

        threads = [threading.Thread(target=burst, args=(i,), daemon=True) for i in range(CLIENTS)]
        for t in threads:
            t.start()
        while True:  # both workers acknowledging saves
            assert time.monotonic() < deadline and not errors, f"acknowledged: {len(acked)}, errors: {errors[:3]}"
            with lock:
                per_worker: dict[str, int] = {}
                for a in acked:
                    per_worker[a[3]] = per_worker.get(a[3], 0) + 1
            if len(per_worker) >= 2 and min(per_worker.values()) >= BEFORE:
                break
            time.sleep(0.01)
        # (the header names a worker by a random id, not its pid: kill one of the worker processes)
        os.kill(_worker_pids(server.pid)[0], signal.SIGKILL)
        at_kill = len(acked)
        while len(acked) < at_kill + AFTER:  # the burst goes on through the other worker
            assert time.monotonic() < deadline, f"acknowledged after the kill: {len(acked) - at_kill}"
            time.sleep(0.01)
        stop.set()
        for t in threads:
            t.join(timeout=30)
    finally:
        stop.set()
        server.send_signal(signal.SIGTERM)
        try:
            server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()
        log.close()
    assert not errors, errors[:5]
    # (the victim had acknowledged saves: both workers had BEFORE of them when it was killed)
    store = open_store(store_url)
    try:
        assert store.check() == "ok"
        for model_id, number, message, _ in acked:
            rev = store.revision(model_id, number)
            assert rev.message == message, (model_id, number, rev.message, message)
            assert rev.document == store.revision(model_id, 1).document  # the same document each time
        for model_id in ids:
            numbers = [r.number for r in store.revisions(model_id)]
            assert sorted(numbers) == list(range(1, len(numbers) + 1))
    finally:
        store.close()
