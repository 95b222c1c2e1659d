"""kill -9 of a service process in the middle of a burst of saves loses no acknowledged save, on
each store (SQLite, PostgreSQL: see conftest.py). The worker is a real child process: it saves
from three threads and prints each save only after the store has committed it; the test kills
it once enough saves are acknowledged, then reopens the store and looks for every one."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import threading
import time

from bondstudio.store import open_store, path_from_url

CHILD = r"""
import sys, threading
from bondstudio.store import open_store

url = sys.argv[1]
store = open_store(url, save_pause=0.01)  # each save holds its transaction a little: kills land inside
ids = [store.create(f"m{i}", {"i": i, "k": 0})[0].id for i in range(3)]
out = threading.Lock()

def burst(w):
    for j in range(1, 100000):
        doc = {"i": w, "k": j, "pad": "x" * 20000}
        with out:
            print("begin", ids[w], j, flush=True)
        _, rev = store.save(ids[w], doc, f"w{w} s{j}")
        with out:  # only now, after the commit, is the save acknowledged
            print("saved", ids[w], rev.number, rev.sha256, j, flush=True)

print("ready", *ids, flush=True)
for w in range(3):
    threading.Thread(target=burst, args=(w,), daemon=True).start()
threading.Event().wait()
"""

#: Acknowledged saves to wait for before the kill.
ACKS = 40
#: Seconds the child may take to reach them (a budget, not a measured speed).
BUDGET = 120


def test_kill_9_during_a_burst_of_saves_loses_no_acknowledged_save(store_url):
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, store_url], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    lines: list[str] = []
    enough = threading.Event()

    def reader():
        assert child.stdout is not None
        for line in child.stdout:  # complete lines only: a line cut by the kill has no newline
            if line.endswith("\n"):
                lines.append(line.split())
                if sum(1 for w in lines if w[0] == "saved") >= ACKS:
                    enough.set()

    t = threading.Thread(target=reader, daemon=True)
    t.start()
    try:
        assert enough.wait(BUDGET), f"the child made too few saves: {lines[-3:]} {child.stderr and child.stderr.read()}"
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait(30)
        t.join(30)
    assert child.returncode == -signal.SIGKILL

    acked = [(w[1], int(w[2]), w[3], int(w[4])) for w in lines if w[0] == "saved"]
    ids = lines[0][1:]
    assert lines[0][0] == "ready" and len(acked) >= ACKS

    if store_url.startswith("sqlite"):
        conn = sqlite3.connect(path_from_url(store_url))
        assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        conn.close()
    deadline = time.monotonic() + 30
    store = open_store(store_url)
    try:
        for mid, number, sha, j in acked:
            rev = store.revision(mid, number)
            assert rev.sha256 == sha and rev.message.endswith(f"s{j}") and rev.document
            assert rev.document["k"] == j
        for mid in ids:  # numbered without gaps, and every stored save is whole
            revs = store.revisions(mid)
            head = store.get(mid).revision
            assert [r.number for r in revs] == list(range(1, head + 1))
            assert head >= max((n for m, n, _, _ in acked if m == mid), default=1)
        assert store.check(deep=True) == "ok"
        # the killed worker's open transaction is rolled back, not left holding its model
        while True:
            try:
                _, rev = store.save(ids[0], {"after": True})
                break
            except Exception:  # pragma: no cover - the server may take a moment to notice the kill
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.2)
        assert rev.number == store.get(ids[0]).revision
    finally:
        store.close()
