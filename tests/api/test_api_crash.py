"""A server killed (kill -9) in the middle of a save loses no earlier revision and leaves the
database readable. Real server processes on 127.0.0.1, a real SQLite file."""

from __future__ import annotations

import hashlib
import json
import sqlite3
import threading
import time

import httpx
from api_helpers import ServerProcess, fixture_model


def revision_doc(k: float) -> dict:
    doc = fixture_model()
    doc["parameters"]["k"]["value"] = k
    return doc


def integrity(db) -> str:
    conn = sqlite3.connect(db)
    try:
        return conn.execute("PRAGMA integrity_check").fetchone()[0]
    finally:
        conn.close()


def test_kill_during_a_save_keeps_earlier_revisions(tmp_path):
    data = tmp_path / "data"
    pause = 1.0
    server = ServerProcess(data, env={"BONDSTUDIO_TEST_SAVE_PAUSE": str(pause)}).start()
    try:
        r = httpx.post(server.url + "/api/models", json={"model": revision_doc(1), "message": "r1"}, timeout=10)
        assert r.status_code == 201, r.text
        mid = r.json()["id"]
        for n in range(2, 5):
            r = httpx.put(
                f"{server.url}/api/models/{mid}", json={"model": revision_doc(n), "message": f"r{n}"}, timeout=10
            )
            assert r.status_code == 200 and r.json()["revision"] == n
        saved = {n: httpx.get(f"{server.url}/api/models/{mid}/revisions/{n}").json()["document"] for n in range(1, 5)}

        # The fifth save holds its transaction open for `pause` seconds: kill the server inside it.
        outcome: dict = {}

        def fifth_save():
            try:
                outcome["response"] = httpx.put(
                    f"{server.url}/api/models/{mid}", json={"model": revision_doc(5), "message": "r5"}, timeout=10
                )
            except httpx.HTTPError as exc:
                outcome["error"] = exc

        t = threading.Thread(target=fifth_save)
        t.start()
        time.sleep(pause / 2)  # the request is in, its transaction open (pause is long, even on a busy machine)
        server.kill()
        t.join(10)
        assert "error" in outcome, "the save finished before the kill: the test proves nothing"
    finally:
        server.kill()

    db = data / "bondstudio.sqlite"
    assert integrity(db) == "ok"  # readable straight after the crash (WAL recovery on open)

    with ServerProcess(data) as again:
        revs = httpx.get(f"{again.url}/api/models/{mid}/revisions").json()
        assert [r["number"] for r in revs] == [1, 2, 3, 4]  # the interrupted save is simply not there
        assert [r["message"] for r in revs] == ["r1", "r2", "r3", "r4"]
        for n, doc in saved.items():
            assert httpx.get(f"{again.url}/api/models/{mid}/revisions/{n}").json()["document"] == doc
        r = httpx.put(f"{again.url}/api/models/{mid}", json={"model": revision_doc(6), "message": "after"})
        assert r.status_code == 200 and r.json()["revision"] == 5
        assert httpx.get(f"{again.url}/api/health").json()["store"] == "ok"
    assert integrity(db) == "ok"


def test_kills_at_random_moments_under_concurrent_saves_lose_nothing_acknowledged(tmp_path):
    data = tmp_path / "data"
    big = revision_doc(0)
    big["description"] = "x" * 100_000  # large revisions: more time spent inside each write
    acknowledged: dict[tuple[str, int], str] = {}
    lock = threading.Lock()

    with ServerProcess(data) as server:
        ids = [httpx.post(server.url + "/api/models", json={"model": big}, timeout=30).json()["id"] for _ in range(3)]
    for m in ids:
        acknowledged[(m, 1)] = None  # checked for presence only

    for round_ in range(2):
        server = ServerProcess(data).start()
        stop = threading.Event()

        def saver(mid: str, worker: int):
            client = httpx.Client(timeout=10)
            i = 0
            while not stop.is_set():
                i += 1
                # (each save told apart by its description: a save's answer names its document
                # as the model is named, whatever name the document itself has)
                doc = dict(big, description=f"{big['description']} round {round_} worker {worker} save {i}")
                try:
                    r = client.put(f"{server.url}/api/models/{mid}", json={"model": doc})
                except httpx.HTTPError:
                    return
                if r.status_code == 200:
                    body = r.json()
                    digest = hashlib.sha256(json.dumps(body["document"], sort_keys=True).encode()).hexdigest()
                    with lock:
                        acknowledged[(mid, body["revision"])] = digest

        threads = [threading.Thread(target=saver, args=(ids[w % 3], w)) for w in range(4)]
        for t in threads:
            t.start()
        time.sleep(0.5 + 0.5 * round_)
        server.kill()
        stop.set()
        for t in threads:
            t.join(10)
        assert integrity(data / "bondstudio.sqlite") == "ok"

    assert len(acknowledged) > 10
    with ServerProcess(data) as server:
        for mid in ids:
            numbers = [r["number"] for r in httpx.get(f"{server.url}/api/models/{mid}/revisions").json()]
            assert numbers == list(range(1, len(numbers) + 1))  # no gaps, no torn revision
        # every acknowledged revision opens; spot-check some through the API, all in the file
        for mid, n in list(acknowledged)[::25]:
            assert httpx.get(f"{server.url}/api/models/{mid}/revisions/{n}").status_code == 200, (mid, n)
    conn = sqlite3.connect(data / "bondstudio.sqlite")
    stored = {(m, n): doc for m, n, doc in conn.execute("SELECT model_id, number, document FROM revisions")}
    conn.close()
    for key, digest in acknowledged.items():
        assert key in stored, key
        if digest is not None:
            got = hashlib.sha256(json.dumps(json.loads(stored[key]), sort_keys=True).encode()).hexdigest()
            assert got == digest, key


def test_two_server_processes_on_one_file_number_revisions_without_gaps(tmp_path):
    data = tmp_path / "data"
    with ServerProcess(data) as a, ServerProcess(data) as b:
        mid = httpx.post(a.url + "/api/models", json={"model": revision_doc(0)}, timeout=30).json()["id"]
        acked: list[int] = []
        lock = threading.Lock()

        def saver(url: str, k: int):
            with httpx.Client(timeout=30) as c:
                for i in range(15):
                    r = c.put(f"{url}/api/models/{mid}", json={"model": revision_doc(k * 100 + i)})
                    assert r.status_code == 200, r.text
                    with lock:
                        acked.append(r.json()["revision"])

        threads = [threading.Thread(target=saver, args=(s.url, k)) for k, s in enumerate([a, b, a, b])]
        for t in threads:
            t.start()
        for t in threads:
            t.join(120)
        assert sorted(acked) == list(range(2, 62))  # every save got its own number
        revs = httpx.get(f"{b.url}/api/models/{mid}/revisions", timeout=30).json()
        assert [r["number"] for r in revs] == list(range(1, 62))
    assert integrity(data / "bondstudio.sqlite") == "ok"
