"""What counting a limit in the store costs (``services/shared_limits.py``) against counting it in
the process's memory (``services/limits.py``), on the default store (SQLite, WAL, synchronous=FULL):

    .venv/bin/python bench/shared_limits_bench.py [--requests 300] [--rounds 3]

Two figures, each side by side in one run (rounds alternate the two, so a noisy machine weighs
on both alike): one ``take`` alone (a write transaction with one upsert, against a lock and a
dict), and a whole ``GET /api/shared/{token}`` through the app (TestClient, in process) with
the share-read limit in the store and with it in memory. Prints the medians, the ratios and the
load average. (Why share-link reads stay counted per process: ``services/workers.py``.)
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from fastapi.testclient import TestClient

ROOT = Path(__file__).resolve().parents[1]

from bondstudio.api import create_app  # noqa: E402
from bondstudio.services.limits import ClientRate  # noqa: E402
from bondstudio.services.shared_limits import SharedRate  # noqa: E402
from bondstudio.settings import Settings  # noqa: E402

BIG = 10**9  # a limit never reached: every take is let through


def _median_us(fn, n: int) -> float:
    times = []
    for i in range(n):
        t = time.perf_counter()
        fn(i)
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1e6


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--requests", type=int, default=300)
    p.add_argument("--rounds", type=int, default=3)
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        settings = Settings(
            data_dir=Path(tmp) / "data",
            models_dir=ROOT / "models",
            frontend_dir=Path(tmp) / "none",
            allowed_hosts=("testserver",),
            auth="off",
        )
        app = create_app(settings)
        with TestClient(app) as client:
            services = app.state.services
            model = client.get("/api/library").json()[0]
            document = client.get(f"/api/library/{model['name']}").json()
            saved = client.post("/api/models", json={"name": "bench", "model": document}).json()
            token = client.post(f"/api/models/{saved['id']}/shares", json={}).json()["token"]
            shared = SharedRate(services.store.tables, "bench", BIG, "takes", "BENCH")
            memory = ClientRate(BIG, "takes", "BENCH")
            in_store = SharedRate(services.store.tables, "shared-read", BIG, "shared models opened", "BENCH")
            in_memory = ClientRate(BIG, "shared models opened", "BENCH")

            def read(_: int) -> None:
                assert client.get(f"/api/shared/{token}").status_code == 200

            takes: dict[str, list[float]] = {"store": [], "memory": []}
            reads: dict[str, list[float]] = {"store": [], "memory": []}
            for _ in range(a.rounds):
                takes["store"].append(_median_us(lambda i: shared.take(f"10.0.{i % 250}.1"), a.requests))
                takes["memory"].append(_median_us(lambda i: memory.take(f"10.0.{i % 250}.1"), a.requests))
                services.shared_reads = in_store
                reads["store"].append(_median_us(read, a.requests))
                services.shared_reads = in_memory
                reads["memory"].append(_median_us(read, a.requests))
    take_s, take_m = statistics.median(takes["store"]), statistics.median(takes["memory"])
    read_s, read_m = statistics.median(reads["store"]), statistics.median(reads["memory"])
    print(f"one take:            in the store {take_s:8.1f} us   in memory {take_m:6.1f} us")
    print(f"GET /api/shared/...: limit in the store {read_s:8.1f} us   in memory {read_m:8.1f} us")
    print(f"ratio store/memory: GET {read_s / read_m:.2f}x (the take adds {read_s - read_m:.0f} us)")
    print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    sys.exit(main())
