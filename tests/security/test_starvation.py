"""Starvation: runaway simulations must not keep the health check and cheap reads waiting.

Every route was a sync function on one 40-thread pool: with runaway simulations and a queue,
``/api/health`` took 8 s (Docker's health check gives 4). Heavy work now has its own bounded
pool and queue (``bondstudio.services.running.HeavyWork``), so the default pool stays free.
"""

from __future__ import annotations

import copy
import threading
import time

import httpx
from api_helpers import ServerProcess

#: More runaways than the default pool has threads (40): before, they took every one.
RUNAWAYS = 48


def _runaway(oscillator: dict) -> dict:
    """A stiff oscillator under an explicit method: it burns its whole time budget."""
    doc = copy.deepcopy(oscillator)
    doc["parameters"]["k"]["value"] = 1e12
    doc["simulation"].update({"method": "RK45", "t_end": 1000.0, "points": 11})
    return doc


def test_health_and_cheap_reads_answer_while_runaways_fill_the_heavy_pool(tmp_path, models_dir, oscillator):
    env = {
        "BONDSTUDIO_TIME_BUDGET": "6",
        "BONDSTUDIO_MAX_SIMULATIONS": "2",
        "BONDSTUDIO_MAX_QUEUE": "4",
        "BONDSTUDIO_VIEWER": "0",
    }
    answers: list[httpx.Response | Exception] = []
    with ServerProcess(tmp_path / "data", models_dir, env=env) as server:
        body = {"model": _runaway(oscillator)}

        def post() -> None:
            try:
                answers.append(httpx.post(server.url + "/api/simulate", json=body, timeout=120))
            except Exception as exc:  # reported below
                answers.append(exc)

        threads = [threading.Thread(target=post) for _ in range(RUNAWAYS)]
        for t in threads:
            t.start()
        # the queue fills at once: the requests beyond it are refused at once (503)
        deadline = time.monotonic() + 60
        while len(answers) < RUNAWAYS - 6 and time.monotonic() < deadline:
            time.sleep(0.1)
        assert len(answers) >= RUNAWAYS - 6, "the requests beyond the queue were not refused"
        refused = [a for a in answers if isinstance(a, httpx.Response) and a.status_code == 503]
        assert len(refused) >= RUNAWAYS - 6, answers
        assert all(r.headers.get("retry-after") and r.json()["detail"][0]["code"] == "busy" for r in refused)

        # 2 runaways run and 4 wait: health and the cheap reads still answer at once
        for path in ("/api/health", "/api/elements", "/api/library", "/api/models", "/api/health"):
            start = time.perf_counter()
            r = httpx.get(server.url + path, timeout=30)
            elapsed = time.perf_counter() - start
            assert r.status_code == 200, (path, r.text)
            assert elapsed < 1.5, f"{path} took {elapsed:.1f} s while the runaways ran"
        assert sum(t.is_alive() for t in threads) >= 4  # the runaways were still in flight

        for t in threads:
            t.join(60)
    over = [a for a in answers if isinstance(a, httpx.Response) and a.status_code == 422]
    assert over and all(a.json()["detail"][0]["code"] == "time-budget" for a in over), answers
    assert not [a for a in answers if isinstance(a, Exception)], answers
