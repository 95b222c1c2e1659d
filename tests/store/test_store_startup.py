"""Several server processes starting at once on one new store (``bondstudio serve --workers N``
after a restart, or several machines on one PostgreSQL): each creates or migrates the tables it
needs (the models', and the job records of services/shared_jobs.py), and none fails or finds
them half made."""

from __future__ import annotations

import subprocess
import sys
import time

OPEN = """
import sys, time
start = float(sys.argv[2])
while time.time() < start:
    time.sleep(0.001)
from bondstudio.services.broker import Broker
from bondstudio.services.shared_jobs import JobRecords
from bondstudio.store import open_store
store = open_store(sys.argv[1])
records = JobRecords(store.tables, Broker())
model, _ = store.create("from " + sys.argv[3], {"format": "bondstudio-model", "version": 1, "name": "x"})
print(model.id, records.unfinished(["grid"]))
records.close()
store.close()
"""


def test_four_processes_open_one_new_store_at_once(store_url):
    # the imports take seconds on a busy machine: every process waits for the same moment
    start = time.time() + 8
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", OPEN, store_url, str(start), str(i)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for i in range(4)
    ]
    outs = [p.communicate(timeout=120) for p in procs]
    for p, (out, err) in zip(procs, outs, strict=True):
        assert p.returncode == 0, err[-2000:]
        assert out.split()[1] == "0"
    from bondstudio.store import open_store

    store = open_store(store_url)
    try:
        names = sorted(m.name for m in store.list())
        assert names == [f"from {i}" for i in range(4)]
    finally:
        store.close()
