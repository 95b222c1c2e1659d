"""Saves and opens per second of the two stores, side by side: SQLite (a file, WAL,
synchronous=FULL) and PostgreSQL (a throwaway server started here from the system's initdb and
pg_ctl, as the tests start it; skipped when there are none).

    .venv/bin/python bench/store_bench.py [--saves 200] [--threads 4] [--kb 20] [--rounds 3]

Each round runs the stores one after the other on the same work: ``--saves`` saves of a
``--kb`` kB document from ``--threads`` threads (each on its own model), then as many opens of
the latest revision. Prints the best round of each and the ratio PostgreSQL / SQLite, with the
load average (the machine may be shared).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "store"))

from pg_cluster import Cluster, find_bin_dir  # noqa: E402

from bondstudio.store import open_store  # noqa: E402


def run(url: str, saves: int, threads: int, kb: int) -> tuple[float, float]:
    store = open_store(url)
    try:
        pad = "x" * (kb * 1000)
        ids = [store.create(f"m{t}", {"t": t, "pad": pad})[0].id for t in range(threads)]
        per = saves // threads

        def saver(t: int) -> None:
            for j in range(per):
                store.save(ids[t], {"t": t, "j": j, "pad": pad})

        def opener(t: int) -> None:
            for _ in range(per):
                store.revision(ids[t])

        rates = []
        for work in (saver, opener):
            ts = [threading.Thread(target=work, args=(t,)) for t in range(threads)]
            t0 = time.perf_counter()
            for th in ts:
                th.start()
            for th in ts:
                th.join()
            rates.append(per * threads / (time.perf_counter() - t0))
        return rates[0], rates[1]
    finally:
        store.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--saves", type=int, default=200)
    ap.add_argument("--threads", type=int, default=4)
    ap.add_argument("--kb", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    bin_dir = find_bin_dir()
    cluster = Cluster(bin_dir).start() if bin_dir else None
    best: dict[str, tuple[float, float]] = {}
    try:
        with tempfile.TemporaryDirectory() as tmp:
            for r in range(a.rounds):
                urls = {"sqlite": f"sqlite:///{tmp}/round{r}.sqlite"}
                if cluster:
                    urls["postgres"] = cluster.new_database()
                for name, url in urls.items():
                    s, o = run(url, a.saves, a.threads, a.kb)
                    b = best.get(name, (0.0, 0.0))
                    best[name] = (max(b[0], s), max(b[1], o))
    finally:
        if cluster:
            cluster.stop()
    print(f"{a.saves} saves and opens of {a.kb} kB from {a.threads} threads, best of {a.rounds}")
    for name, (s, o) in best.items():
        print(f"  {name:8s}  saves/s {s:8.0f}   opens/s {o:8.0f}")
    if "postgres" in best:
        (ps, po), (ss, so) = best["postgres"], best["sqlite"]
        print(f"  postgres / sqlite: saves {ps / ss:.2f}x, opens {po / so:.2f}x")
    else:
        print("  (no PostgreSQL binaries: only SQLite measured)")
    print(f"  load average {' '.join(f'{x:.1f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
