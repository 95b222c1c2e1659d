"""Following the teacher live under load: 30 students (WebSocket clients) follow one teacher
whose slider moves at 10 a second for 10 s, on a real server with accounts on, over loopback.

    .venv/bin/python bench/follow_bench.py [--students 30] [--rate 10] [--seconds 10] [--workers 1]

Starts a server (``BONDSTUDIO_AUTH=on``, a temporary data folder), adds a teacher from the CLI,
makes a class; the students join it with its code (each a new account, signed in by the join).
The teacher opens a model, then sends ``parameters`` at ``--rate`` a second; every student's
socket stamps each move it receives. Delivery latency (teacher's send to a student's receipt,
one clock: all clients are in this process) is printed as p50/p95/max against the 200 ms target,
with the moves delivered (a student's socket gets the latest of each kind, so a slow one may
skip a move, never lag) and the load average. Exits 1 when p95 misses the target.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx
import websockets

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "api"))

from api_helpers import ServerProcess, fixture_model  # noqa: E402

TARGET_MS = 200.0
PASSWORD = "bench password, long enough"


def add_teacher(data: Path) -> None:
    exe = Path(sys.executable).with_name("bondstudio")
    subprocess.run(
        [str(exe), "users", "--data", str(data), "add", "--role", "teacher", "--password-stdin", "teacher@bench.test"],
        input=PASSWORD + "\n",
        text=True,
        check=True,
        capture_output=True,
    )


def post(http: httpx.Client, path: str, body: dict) -> httpx.Response:
    csrf = http.cookies.get("bondstudio_csrf")
    answer = http.post(path, json=body, headers={"X-CSRF-Token": csrf} if csrf else {})
    answer.raise_for_status()
    return answer


def cookie(http: httpx.Client) -> str:
    return "; ".join(f"{k}={v}" for k, v in http.cookies.items())


async def run(url: str, cookies: list[str], class_id: str, rate: float, seconds: float) -> tuple[list[float], int, int]:
    ws_url = url.replace("http://", "ws://") + f"/api/classes/{class_id}/live"
    sent_at: dict[int, float] = {}
    latencies: list[float] = []
    received = [0]
    moves = int(rate * seconds)

    async def student(c: str, ready: asyncio.Event, done: asyncio.Event) -> None:
        async with websockets.connect(ws_url, additional_headers={"Cookie": c}, max_size=2**24) as ws:
            ready.set()
            while not done.is_set():
                try:
                    raw = await asyncio.wait_for(ws.recv(), 1)
                except TimeoutError:
                    continue
                at = time.perf_counter()
                m = json.loads(raw)
                if m["type"] == "parameters":
                    i = int(m["values"]["k"])
                    if i in sent_at:
                        latencies.append((at - sent_at[i]) * 1000)
                        received[0] += 1
                    if i == moves - 1:
                        return
                elif m["type"] == "end":
                    return

    async with websockets.connect(ws_url, additional_headers={"Cookie": cookies[0]}, max_size=2**24) as lead:
        await lead.send(json.dumps({"type": "open", "model": fixture_model(), "name": "oscillator"}))
        done = asyncio.Event()
        readies = [asyncio.Event() for _ in cookies[1:]]
        tasks = [asyncio.create_task(student(c, r, done)) for c, r in zip(cookies[1:], readies, strict=True)]
        await asyncio.gather(*(r.wait() for r in readies))
        await asyncio.sleep(1.0)  # every snapshot (the model) delivered before the moves start
        start = time.perf_counter()
        for i in range(moves):
            await asyncio.sleep(max(0.0, start + i / rate - time.perf_counter()))
            sent_at[i] = time.perf_counter()
            await lead.send(json.dumps({"type": "parameters", "values": {"k": float(i)}}))
        try:
            await asyncio.wait_for(asyncio.gather(*tasks), 10)
        except TimeoutError:
            pass
        done.set()
        await lead.send(json.dumps({"type": "end"}))
        for t in tasks:
            t.cancel()
    return latencies, received[0], moves * len(cookies[1:])


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, round(q * (len(ordered) - 1))))]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--students", type=int, default=30)
    parser.add_argument("--rate", type=float, default=10.0, help="slider moves a second")
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--workers", type=int, default=1, help="server processes (the broker then spans them)")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory(prefix="follow-bench-") as tmp:
        data = Path(tmp) / "data"
        add_teacher(data)
        env = {"BONDSTUDIO_AUTH": "on", "BONDSTUDIO_VIEWER": "0", "BONDSTUDIO_WORKERS": str(args.workers)}
        with ServerProcess(data, env=env) as server:
            teacher = httpx.Client(base_url=server.url, timeout=30)
            post(teacher, "/api/auth/login", {"email": "teacher@bench.test", "password": PASSWORD})
            klass = post(teacher, "/api/classes", {"name": "Bench class"}).json()
            cookies = [cookie(teacher)]
            for n in range(args.students):
                s = httpx.Client(base_url=server.url, timeout=30)
                body = {
                    "code": klass["join_code"],
                    "email": f"s{n}@bench.test",
                    "name": f"Student {n}",
                    "password": PASSWORD,
                }
                post(s, "/api/classes/join", body)
                cookies.append(cookie(s))
            load_before = os.getloadavg()
            latencies, received, expected = asyncio.run(run(server.url, cookies, klass["id"], args.rate, args.seconds))
            load_after = os.getloadavg()

    if not latencies:
        print("no move was delivered")
        return 1
    p50, p95, worst = percentile(latencies, 0.5), percentile(latencies, 0.95), max(latencies)
    print(
        f"follow the teacher: {args.students} students, slider moves at {args.rate:g}/s for {args.seconds:g} s,"
        f" loopback, {args.workers} server process(es)"
    )
    print(f"  delivered {received} of {expected} moves ({100 * received / expected:.1f}%; latest-wins may skip one)")
    print(
        f"  latency p50 {p50:.1f} ms, p95 {p95:.1f} ms, max {worst:.1f} ms, mean {statistics.fmean(latencies):.1f} ms;"
        f" target p95 <= {TARGET_MS:.0f} ms: {'met' if p95 <= TARGET_MS else 'NOT met'}"
    )
    print(
        f"  load average before {load_before[0]:.2f} {load_before[1]:.2f} {load_before[2]:.2f},"
        f" after {load_after[0]:.2f} {load_after[1]:.2f} {load_after[2]:.2f} ({os.cpu_count()} cores)"
    )
    return 0 if p95 <= TARGET_MS else 1


if __name__ == "__main__":
    sys.exit(main())
