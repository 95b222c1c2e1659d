"""What accounts cost a signed-in request: 30 concurrent clients doing GET requests against a real
server with accounts off and one with accounts on, over loopback.

    .venv/bin/python bench/auth_bench.py [--clients 30] [--requests 40] [--rounds 3] [--path /api/models]

Starts two servers side by side on temporary SQLite stores (``BONDSTUDIO_AUTH=off`` and ``on``;
on the second a user made with ``bondstudio users add``, each client signed in with a session
of its own). Each round runs the clients against one server, then the other (alternating, so a
noisy machine weighs on both alike); each client sends ``--requests`` GETs one after another.
Prints p50/p95 per server, the ratio on/off and the load average. A signed-in request costs a
session look-up (a read-only transaction: ``accounts/sessions.py``) and, once a minute per
session, a write of its ``last_seen_at``.
"""

from __future__ import annotations

import argparse
import asyncio
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "api"))

from api_helpers import ServerProcess  # noqa: E402

PASSWORD = "bench password, long enough"
EMAIL = "reader@bench.test"


def add_user(data: Path) -> None:
    exe = Path(sys.executable).with_name("bondstudio")
    subprocess.run(
        [str(exe), "users", "--data", str(data), "add", "--role", "teacher", "--password-stdin", EMAIL],
        input=PASSWORD + "\n",
        text=True,
        check=True,
        capture_output=True,
        env={**os.environ, "BONDSTUDIO_DATABASE_URL": ""},
    )


async def signed_in_clients(url: str, n: int, auth: bool) -> list[httpx.AsyncClient]:
    clients = [httpx.AsyncClient(base_url=url, timeout=60) for _ in range(n)]
    if auth:
        for client in clients:  # one after another: sign-in is Argon2, one per core at once
            answer = await client.post("/api/auth/login", json={"email": EMAIL, "password": PASSWORD})
            answer.raise_for_status()
    return clients


async def one_round(clients: list[httpx.AsyncClient], path: str, requests: int) -> list[float]:
    latencies: list[float] = []

    async def client_loop(client: httpx.AsyncClient) -> None:
        for _ in range(requests):
            t0 = time.perf_counter()
            answer = await client.get(path)
            latencies.append(time.perf_counter() - t0)
            if answer.status_code != 200:
                raise SystemExit(f"GET {path}: {answer.status_code} {answer.text[:200]}")

    await asyncio.gather(*(client_loop(c) for c in clients))
    return latencies


def pct(values: list[float], q: float) -> float:
    return statistics.quantiles(values, n=100)[int(q) - 1] * 1000 if len(values) > 1 else values[0] * 1000


async def bench(urls: dict[str, str], clients_n: int, requests: int, rounds: int, path: str) -> dict[str, list[float]]:
    clients = {mode: await signed_in_clients(url, clients_n, mode == "on") for mode, url in urls.items()}
    for mode in urls:  # warm-up: connections open, first queries compiled
        await one_round(clients[mode], path, 2)
    results: dict[str, list[float]] = {mode: [] for mode in urls}
    for r in range(rounds):
        order = list(urls) if r % 2 == 0 else list(reversed(urls))
        for mode in order:
            results[mode] += await one_round(clients[mode], path, requests)
    for group in clients.values():
        for c in group:
            await c.aclose()
    return results


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--clients", type=int, default=30)
    ap.add_argument("--requests", type=int, default=40, help="GETs per client per round")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--path", default="/api/models")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="bondstudio-auth-bench-") as tmp:
        data_on, data_off = Path(tmp) / "on" / "data", Path(tmp) / "off" / "data"
        data_off.parent.mkdir()
        add_user(data_on)
        common = {
            "BONDSTUDIO_VIEWER": "0",
            "BONDSTUDIO_DATABASE_URL": "",
            "BONDSTUDIO_LOGINS_PER_MINUTE": "1000",
            "BONDSTUDIO_CLIENT_LOGINS_PER_MINUTE": "1000",
        }
        with (
            ServerProcess(data_off, env={**common, "BONDSTUDIO_AUTH": "off"}) as off,
            ServerProcess(data_on, env={**common, "BONDSTUDIO_AUTH": "on"}) as on,
        ):
            results = asyncio.run(
                bench({"off": off.url, "on": on.url}, args.clients, args.requests, args.rounds, args.path)
            )
    load = os.getloadavg()
    print(
        f"auth_bench: {args.clients} clients x {args.requests} GET {args.path} x {args.rounds} rounds "
        f"(load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}, {os.cpu_count()} CPUs)"
    )
    for mode, label in (("off", "accounts off"), ("on", "accounts on (signed in)")):
        v = results[mode]
        print(f"  {label:26s} p50 {pct(v, 50):7.1f} ms   p95 {pct(v, 95):7.1f} ms   ({len(v)} requests)")
    print(
        f"  ratio on/off:              p50 {pct(results['on'], 50) / pct(results['off'], 50):5.2f}x"
        f"        p95 {pct(results['on'], 95) / pct(results['off'], 95):5.2f}x"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
