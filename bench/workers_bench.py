"""Several worker processes (``bondstudio serve --workers N``, issue #20): what they buy.

    .venv/bin/python bench/workers_bench.py [--model string_tube_unlike] [--clients 8]
                                            [--seconds 6] [--rounds 2] [--workers 1,2,4]
                                            [--idle 200] [--active 50]

1. Throughput of ``POST /api/simulate`` with 1, 2 and 4 workers, printed as ratios to one
   worker. The servers run side by side and are measured in alternating rounds (best round
   each), so a busy machine weighs on all alike. Each request sends the whole model with one
   parameter changed (the analysis is reused, only the integration runs), from ``--clients``
   threads. Beside requests per second of wall time it prints requests per CPU-second of the
   server's processes (from /proc: what a shared machine gives them does not change it), and
   the load average before and after.
2. Live channels across 2 workers: ``--idle`` ``/api/live`` sockets opened and left idle (each
   answered one ping), and ``--active`` sockets each sending slider pulls (one parameter per
   message, the next after the answer). Prints the p50/p95/max round trip of the active ones,
   with the idle ones open, and the errors (none expected).
3. The broker between processes (``services/broker.py``): a subscriber process following
   ``--idle`` idle topics and ``--active`` active ones, a publisher process sending on the
   active ones; p50/p95 from publish to delivery, through the relay (SQLite's) and
   PostgreSQL's LISTEN/NOTIFY (a throwaway server from the system's binaries, when present).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def percentile(values: list[float], q: float) -> float:
    s = sorted(values)
    return s[min(len(s) - 1, int(round(q * (len(s) - 1))))]


def load() -> str:
    return " ".join(f"{x:.1f}" for x in os.getloadavg())


class Server:
    """``bondstudio serve --workers N`` on a free loopback port, with a throwaway data folder."""

    def __init__(self, workers: int, **env: str):
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        data = tempfile.mkdtemp(prefix="bondstudio-bench-")
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "bondstudio.api.server", "--port", str(self.port), "--data", data],
            env={
                **os.environ,
                "BONDSTUDIO_WORKERS": str(workers),
                "BONDSTUDIO_VIEWER": "0",
                "BONDSTUDIO_LOG_LEVEL": "warning",
                "BONDSTUDIO_MODELS": str(ROOT / "models"),
                "BONDSTUDIO_FRONTEND": data + "-no-frontend",
                "BONDSTUDIO_MAX_QUEUE": "256",
                # every request its own run: the simulation memo would answer repeats from memory
                # and measure that instead of the workers' simulations
                "BONDSTUDIO_SIMULATION_MEMO_MB": "0",
                **env,
            },
            stdout=subprocess.DEVNULL,
            stderr=subprocess.STDOUT,
        )
        self.workers = workers

    def wait(self) -> Server:
        for _ in range(3000):
            if self.proc.poll() is not None:
                raise SystemExit(f"the server of {self.workers} workers exited")
            try:
                if httpx.get(self.url + "/api/health", timeout=1).status_code == 200:
                    return self
            except httpx.HTTPError:
                time.sleep(0.1)
        raise SystemExit("the server did not start")

    def cpu_seconds(self) -> float:
        """CPU time (user + system) of the server and every process under it, from /proc."""
        tick = os.sysconf("SC_CLK_TCK")
        total, todo = 0.0, [self.proc.pid]
        children: dict[int, list[int]] = {}
        for entry in os.listdir("/proc"):
            if entry.isdigit():
                try:
                    fields = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
                except OSError:
                    continue
                children.setdefault(int(fields[1]), []).append(int(entry))
        while todo:
            pid = todo.pop()
            try:
                fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            total += (int(fields[11]) + int(fields[12])) / tick
            todo += children.get(pid, [])
        return total

    def stop(self) -> None:
        self.proc.terminate()
        try:
            self.proc.wait(20)
        except subprocess.TimeoutExpired:
            self.proc.kill()


def throughput(server: Server, doc: dict, parameter: str, clients: int, seconds: float) -> tuple[float, float, int]:
    """(requests per second, requests per CPU-second of the server, errors) over ``seconds``."""
    base = doc["parameters"][parameter]["value"]
    done, errors = [0], [0]
    lock = threading.Lock()
    stop = threading.Event()

    def client(k: int) -> None:
        with httpx.Client(base_url=server.url, timeout=120) as c:
            i = 0
            while not stop.is_set():
                i += 1
                body = {"model": doc, "parameters": {parameter: base * (1 + 0.001 * ((k * 1000 + i) % 97))}}
                r = c.post("/api/simulate", json=body)
                with lock:
                    if r.status_code == 200:
                        done[0] += 1
                    else:
                        errors[0] += 1

    cpu0, t0 = server.cpu_seconds(), time.perf_counter()
    threads = [threading.Thread(target=client, args=(k,)) for k in range(clients)]
    for t in threads:
        t.start()
    time.sleep(seconds)
    stop.set()
    for t in threads:
        t.join()
    wall, cpu = time.perf_counter() - t0, server.cpu_seconds() - cpu0
    return done[0] / wall, done[0] / max(cpu, 1e-9), errors[0]


def simulate_scaling(doc: dict, parameter: str, counts: list[int], clients: int, seconds: float, rounds: int) -> None:
    print(f"1. POST /api/simulate, {doc['name']!r}, {clients} clients, {seconds:g} s a round, best of {rounds}")
    print(f"   load average before: {load()}  ({os.cpu_count()} CPUs)")
    servers = {n: Server(n) for n in counts}
    try:
        for s in servers.values():
            s.wait()
        for s in servers.values():  # warm: every worker has analysed the model
            throughput(s, doc, parameter, clients, 1.0)
        best: dict[int, tuple[float, float]] = {n: (0.0, 0.0) for n in counts}
        errors = dict.fromkeys(counts, 0)
        for _ in range(rounds):
            for n, s in servers.items():
                rate, per_cpu, errs = throughput(s, doc, parameter, clients, seconds)
                errors[n] += errs
                best[n] = (max(best[n][0], rate), max(best[n][1], per_cpu))
        one = best[counts[0]]
        for n in counts:
            rate, per_cpu = best[n]
            print(
                f"   {n} worker{'s' if n > 1 else ' '}: {rate:6.1f} req/s  ({rate / one[0]:.2f}x)   "
                f"{per_cpu:6.1f} req per CPU-s ({per_cpu / one[1]:.2f}x)   errors {errors[n]}"
            )
        print(f"   load average after: {load()}")
    finally:
        for s in servers.values():
            s.stop()


async def live_channels(url: str, doc: dict, parameter: str, idle: int, active: int, pulls: int) -> None:
    import websockets

    ws_url = url.replace("http://", "ws://") + "/api/live"
    base = doc["parameters"][parameter]["value"]
    idle_sockets = []
    for _ in range(idle):
        ws = await websockets.connect(ws_url, max_size=None, open_timeout=60, origin=url)  # type: ignore[arg-type]
        await ws.send(json.dumps({"type": "ping"}))
        assert json.loads(await ws.recv())["type"] == "pong"
        idle_sockets.append(ws)
    times: list[float] = []
    errors: list[str] = []

    async def slider(k: int) -> None:
        async with websockets.connect(ws_url, max_size=None, open_timeout=60, origin=url) as ws:  # type: ignore[arg-type]
            await ws.send(json.dumps({"type": "simulate", "id": 0, "model": doc}))
            json.loads(await ws.recv())
            for i in range(1, pulls + 1):
                t0 = time.perf_counter()
                value = base * (1 + 0.001 * ((k * 31 + i) % 97))
                await ws.send(json.dumps({"type": "simulate", "id": i, "parameters": {parameter: value}}))
                answer = json.loads(await ws.recv())
                times.append((time.perf_counter() - t0) * 1e3)
                if answer["type"] != "result":
                    errors.append(str(answer)[:200])

    await asyncio.gather(*(slider(k) for k in range(active)))
    alive = 0
    for ws in idle_sockets:
        await ws.send(json.dumps({"type": "ping"}))
        alive += json.loads(await ws.recv())["type"] == "pong"
        await ws.close()
    print(
        f"   {active} active x {pulls} pulls: p50 {statistics.median(times):.0f} ms, "
        f"p95 {percentile(times, 0.95):.0f} ms, max {max(times):.0f} ms; errors {len(errors)}; "
        f"idle still answering {alive}/{idle}"
    )
    if errors:
        print(f"   first error: {errors[0]}")


def live(doc: dict, parameter: str, idle: int, active: int, pulls: int) -> None:
    print(f"2. /api/live on 2 workers, {doc['name']!r}: {idle} idle sockets open, {active} active")
    print(f"   load average before: {load()}")
    server = Server(2).wait()
    try:
        asyncio.run(live_channels(server.url, doc, parameter, idle, active, pulls))
    finally:
        server.stop()
    print(f"   load average after: {load()}")


BROKER_CHILD = r"""
import asyncio, json, sys, time
from bondstudio.services.broker import broker_at

url, idle, active, count = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])

async def main():
    broker = broker_at(url)
    latencies = []
    async def follow(topic, n):
        async with broker.subscribe(topic) as inbox:
            ready.append(topic)
            for _ in range(n):
                m = await inbox.get()
                latencies.append((time.clock_gettime(time.CLOCK_MONOTONIC) - m["sent"]) * 1e3)
    ready = []
    tasks = [asyncio.create_task(follow(f"idle:{i}", 1 << 30)) for i in range(idle)]
    tasks += [asyncio.create_task(follow(f"active:{i}", count)) for i in range(active)]
    while len(ready) < idle + active:
        await asyncio.sleep(0.01)
    print("ready", flush=True)
    await asyncio.wait_for(asyncio.gather(*tasks[idle:]), 120)
    print(json.dumps(latencies), flush=True)
    for t in tasks[:idle]:
        t.cancel()
    broker.close()

asyncio.run(main())
"""


def broker_latency(url: str, what: str, idle: int, active: int, count: int) -> None:
    from bondstudio.services.broker import broker_at

    child = subprocess.Popen(
        [sys.executable, "-c", BROKER_CHILD, url, str(idle), str(active), str(count)],
        stdout=subprocess.PIPE,
        text=True,
    )
    assert child.stdout is not None
    if child.stdout.readline().strip() != "ready":
        raise SystemExit("the subscriber did not start")
    publisher = broker_at(url)
    try:
        for k in range(count):  # each active topic a message every 10 ms or so
            for i in range(active):
                publisher.publish(f"active:{i}", {"sent": time.clock_gettime(time.CLOCK_MONOTONIC), "k": k})
            time.sleep(0.01)
        latencies = json.loads(child.stdout.readline())
        child.wait(30)
    finally:
        publisher.close()
        if child.poll() is None:
            child.kill()
    print(
        f"   {what}: {len(latencies)} messages, p50 {statistics.median(latencies):.1f} ms, "
        f"p95 {percentile(latencies, 0.95):.1f} ms, max {max(latencies):.1f} ms"
    )


def brokers(idle: int, active: int, count: int) -> None:
    print(f"3. the broker between two processes: {idle} idle topics and {active} active, {count} messages each")
    print(f"   load average before: {load()}")
    from bondstudio.services.broker_relay import start_relay

    relay = start_relay()
    try:
        broker_latency(relay.url, "relay (SQLite's)", idle, active, count)
    finally:
        relay.stop()
    sys.path.insert(0, str(ROOT / "tests"))
    try:
        from pg_cluster import Cluster, find_bin_dir
    except ImportError:
        find_bin_dir = None  # type: ignore[assignment]
    bin_dir = find_bin_dir() if find_bin_dir else None
    if bin_dir is None:
        print("   PostgreSQL: no initdb/pg_ctl here (apt-get install postgresql): not measured")
    else:
        cluster = Cluster(bin_dir).start()
        try:
            broker_latency(cluster.new_database(), "PostgreSQL LISTEN/NOTIFY", idle, active, count)
        finally:
            cluster.stop()
    print(f"   load average after: {load()}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", default="string_tube_unlike")
    ap.add_argument("--parameter", default="Ks1")
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--seconds", type=float, default=6.0)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--workers", default="1,2,4")
    ap.add_argument("--idle", type=int, default=200)
    ap.add_argument("--active", type=int, default=50)
    ap.add_argument("--pulls", type=int, default=10)
    ap.add_argument("--only", choices=["simulate", "live", "broker"], default=None)
    args = ap.parse_args()
    doc = json.loads((ROOT / "models" / f"{args.model}.json").read_text())
    if args.only in (None, "simulate"):
        counts = [int(n) for n in args.workers.split(",")]
        simulate_scaling(doc, args.parameter, counts, args.clients, args.seconds, args.rounds)
    if args.only in (None, "live"):
        live(doc, args.parameter, args.idle, args.active, args.pulls)
    if args.only in (None, "broker"):
        brokers(args.idle, args.active, 100)


if __name__ == "__main__":
    main()
