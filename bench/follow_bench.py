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

With ``--simulate`` each student also asks for the simulation of each move, as the editor does:
a socket of its own on ``/api/live`` (the model sent with the first request, then only the
parameter values the teacher sent), and the time from the teacher's send to the student's result
is printed (p50/p95), with the server's CPU seconds per teacher move (its process and children,
from psutil). ``--memo both`` (the default with ``--simulate``) runs it twice side by side, the
simulation memo on and off (``BONDSTUDIO_SIMULATION_MEMO_MB=0``), and prints the ratio.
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
import psutil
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


class Simulating:
    """Each student's simulations of the moves (``--simulate``): send-to-result times and results."""

    def __init__(self) -> None:
        self.latencies: list[float] = []
        self.errors = 0
        self.results = 0
        self.last_error = ""


async def run(
    url: str, cookies: list[str], class_id: str, rate: float, seconds: float, simulating: Simulating | None = None
) -> tuple[list[float], int, int]:
    ws_url = url.replace("http://", "ws://") + f"/api/classes/{class_id}/live"
    live_url = url.replace("http://", "ws://") + "/api/live"
    sent_at: dict[int, float] = {}
    latencies: list[float] = []
    received = [0]
    moves = int(rate * seconds)
    origin = {"Origin": url}
    sims: list[asyncio.Task] = []

    async def simulate(c: str, asks: asyncio.Queue, done: asyncio.Event) -> None:
        """The student's editor: each move's values sent on its live channel, the result timed."""
        assert simulating is not None
        async with websockets.connect(live_url, additional_headers={"Cookie": c, **origin}, max_size=2**26) as ws:
            first = True

            async def reader() -> None:
                while True:
                    m = json.loads(await ws.recv())
                    at = time.perf_counter()
                    if m.get("type") == "result" and isinstance(m.get("id"), int) and m["id"] in sent_at:
                        simulating.latencies.append((at - sent_at[m["id"]]) * 1000)
                        simulating.results += 1
                    elif m.get("type") == "error":
                        simulating.errors += 1
                        simulating.last_error = str(m.get("detail"))[:300]

            task = asyncio.create_task(reader())
            try:
                while not done.is_set():
                    try:
                        i = await asyncio.wait_for(asks.get(), 1)
                    except TimeoutError:
                        continue
                    message: dict = {
                        "type": "simulate",
                        "id": i,
                        "parameters": {"k": float(i)},
                        "series": ["M.p", "K.q"],
                    }
                    if first:
                        message["model"], first = fixture_model(), False
                    await ws.send(json.dumps(message))
                await asyncio.sleep(2.0)  # the last answers
            finally:
                task.cancel()

    async def student(c: str, ready: asyncio.Event, done: asyncio.Event) -> None:
        asks: asyncio.Queue = asyncio.Queue()
        if simulating is not None:
            sims.append(asyncio.create_task(simulate(c, asks, done)))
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
                        asks.put_nowait(i)
                    if i == moves - 1:
                        break
                elif m["type"] == "end":
                    break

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
        if sims:
            await asyncio.wait(sims, timeout=15)
        await lead.send(json.dumps({"type": "end"}))
        for t in tasks:
            t.cancel()
    return latencies, received[0], moves * len(cookies[1:])


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, round(q * (len(ordered) - 1))))]


def server_cpu(pid: int) -> float:
    """CPU seconds of the server's process and its children (the workers) so far."""
    proc = psutil.Process(pid)
    total = 0.0
    for p in [proc, *proc.children(recursive=True)]:
        try:
            times = p.cpu_times()
            total += times.user + times.system
        except psutil.NoSuchProcess:
            pass
    return total


def session(args: argparse.Namespace, memo: str | None) -> dict:
    """One server, one class, one run of the moves; memo ``on``/``off`` (None: the default)."""
    with tempfile.TemporaryDirectory(prefix="follow-bench-") as tmp:
        data = Path(tmp) / "data"
        add_teacher(data)
        env = {"BONDSTUDIO_AUTH": "on", "BONDSTUDIO_VIEWER": "0", "BONDSTUDIO_WORKERS": str(args.workers)}
        if memo == "off":
            env["BONDSTUDIO_SIMULATION_MEMO_MB"] = "0"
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
            simulating = Simulating() if args.simulate else None
            assert server.proc is not None
            load_before, cpu_before = os.getloadavg(), server_cpu(server.proc.pid)
            latencies, received, expected = asyncio.run(
                run(server.url, cookies, klass["id"], args.rate, args.seconds, simulating)
            )
            load_after, cpu_after = os.getloadavg(), server_cpu(server.proc.pid)
    return {
        "latencies": latencies,
        "received": received,
        "expected": expected,
        "simulating": simulating,
        "cpu": cpu_after - cpu_before,
        "load": (load_before, load_after),
    }


def report(args: argparse.Namespace, memo: str | None, out: dict) -> bool:
    latencies, received, expected = out["latencies"], out["received"], out["expected"]
    if not latencies:
        print("no move was delivered")
        return False
    moves = int(args.rate * args.seconds)
    p50, p95, worst = percentile(latencies, 0.5), percentile(latencies, 0.95), max(latencies)
    memo_text = f", simulation memo {memo}" if memo else ""
    print(
        f"follow the teacher: {args.students} students, slider moves at {args.rate:g}/s for {args.seconds:g} s,"
        f" loopback, {args.workers} server process(es){memo_text}"
    )
    print(f"  delivered {received} of {expected} moves ({100 * received / expected:.1f}%; latest-wins may skip one)")
    print(
        f"  latency p50 {p50:.1f} ms, p95 {p95:.1f} ms, max {worst:.1f} ms, mean {statistics.fmean(latencies):.1f} ms;"
        f" target p95 <= {TARGET_MS:.0f} ms: {'met' if p95 <= TARGET_MS else 'NOT met'}"
    )
    simulating: Simulating | None = out["simulating"]
    if simulating is not None:
        if simulating.latencies:
            s50, s95 = percentile(simulating.latencies, 0.5), percentile(simulating.latencies, 0.95)
            print(
                f"  move to simulated result: p50 {s50:.1f} ms, p95 {s95:.1f} ms;"
                f" {simulating.results} results of {expected} asked (the live channel's latest-wins skips),"
                f" {simulating.errors} errors"
            )
        else:
            print(f"  no simulated result arrived ({simulating.errors} errors)")
        if simulating.errors:
            print(f"  the last error: {simulating.last_error}")
    per_result = ""
    if simulating is not None and simulating.results:
        per_result = f", {1000 * out['cpu'] / simulating.results:.2f} ms per result delivered"
    print(f"  server CPU {out['cpu']:.2f} s in all, {1000 * out['cpu'] / moves:.1f} ms per teacher move{per_result}")
    (b1, b5, b15), (a1, a5, a15) = out["load"]
    print(
        f"  load average before {b1:.2f} {b5:.2f} {b15:.2f}, after {a1:.2f} {a5:.2f} {a15:.2f} ({os.cpu_count()} cores)"
    )
    return p95 <= TARGET_MS


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--students", type=int, default=30)
    parser.add_argument("--rate", type=float, default=10.0, help="slider moves a second")
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--workers", type=int, default=1, help="server processes (the broker then spans them)")
    parser.add_argument("--simulate", action="store_true", help="each student also simulates each move")
    parser.add_argument("--memo", choices=["on", "off", "both"], default=None, help="the simulation memo (both)")
    args = parser.parse_args()
    memos: list[str | None] = [None]
    if args.simulate or args.memo:
        memos = ["on", "off"] if args.memo in (None, "both") else [args.memo]
    met, cpu = True, {}
    for memo in memos:
        out = session(args, memo)
        met = report(args, memo, out) and met
        cpu[memo] = out["cpu"]
    if len(cpu) == 2 and cpu["on"] > 0:
        print(f"server CPU with the memo off / on: {cpu['off'] / cpu['on']:.1f}x")
    return 0 if met else 1


if __name__ == "__main__":
    sys.exit(main())
