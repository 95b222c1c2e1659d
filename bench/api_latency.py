"""Round-trip latency and throughput of ``POST /api/simulate``, server on loopback.

    .venv/bin/python bench/api_latency.py [--url http://127.0.0.1:8000] [--model string_tube_unlike]
                                          [--requests 200] [--clients 8]

Without ``--url`` it starts its own server (``bondstudio.api.server``, one uvicorn worker) on a
free loopback port with a temporary data folder. Each request sends the whole model with one
parameter changed (so the analysis is reused and only the integration runs, as for a slider),
the model's default time span and points, and reads the whole answer (every series).
Prints the median and p95 latency over ``--requests`` sequential requests, then the throughput
with ``--clients`` concurrent clients.

Then the live channel (``/api/live``, what a slider drag uses): the model sent once, then one
parameter per message, answered with the plotted series and with every series. Without ``--url``
it also starts a second server with WebSocket compression on (``BONDSTUDIO_WS_COMPRESSION=1``)
and measures both in alternating rounds, so the ratio holds on a busy machine.
"""

from __future__ import annotations

import argparse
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


def start_server(**env_vars: str) -> tuple[subprocess.Popen, str]:
    port = free_port()
    data = tempfile.mkdtemp(prefix="bondstudio-bench-")
    env = {**os.environ, "BONDSTUDIO_LOG_LEVEL": "warning", "BONDSTUDIO_MODELS": str(ROOT / "models"), **env_vars}
    proc = subprocess.Popen(
        [sys.executable, "-m", "bondstudio.api.server", "--port", str(port), "--data", data],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.STDOUT,
    )
    url = f"http://127.0.0.1:{port}"
    for _ in range(400):
        try:
            if httpx.get(url + "/api/health", timeout=1).status_code == 200:
                return proc, url
        except httpx.HTTPError:
            time.sleep(0.05)
    proc.kill()
    raise SystemExit("the server did not start")


def percentile(values: list[float], q: float) -> float:
    s = sorted(values)
    return s[min(len(s) - 1, int(round(q * (len(s) - 1))))]


def live_round_trips(url: str, doc: dict, parameter: str, requests: int, series: list[str] | None) -> list[float]:
    """Milliseconds from sending a parameter-only live message to having read its answer."""
    from websockets.sync.client import connect  # offers permessage-deflate, as browsers do

    base = doc["parameters"][parameter]["value"]
    out = []
    with connect(url.replace("http://", "ws://") + "/api/live", max_size=None, open_timeout=30) as ws:
        ws.send(json.dumps({"type": "simulate", "id": 0, "model": doc, "series": series}))
        json.loads(ws.recv(timeout=60))
        for i in range(1, requests + 1):
            message = json.dumps(
                {
                    "type": "simulate",
                    "id": i,
                    "series": series,
                    "parameters": {parameter: base * (1 + 0.001 * (i % 100))},
                }
            )
            t0 = time.perf_counter()
            ws.send(message)
            answer = json.loads(ws.recv(timeout=60))
            out.append((time.perf_counter() - t0) * 1e3)
            if answer["type"] != "result":
                raise SystemExit(f"live channel answered {answer}")
    return out


def live_channel(urls: dict[str, str], doc: dict, parameter: str, requests: int, rounds: int = 4) -> None:
    plotted = [s for p in doc.get("plots", []) for s in p["signals"]] or None
    print(f"live channel /api/live, {args_model(doc)}: a slider pull ({parameter}) per message, sequential")
    for what, series in (("plotted series", plotted), ("every series", None)):
        times: dict[str, list[float]] = {k: [] for k in urls}
        for _ in range(rounds):  # alternate, so both see the same machine load
            for name, url in urls.items():
                times[name] += live_round_trips(url, doc, parameter, max(2, requests // rounds), series)
        medians = {k: statistics.median(v) for k, v in times.items()}
        line = ", ".join(f"{k} median {medians[k]:.1f} ms (p90 {percentile(times[k], 0.9):.1f})" for k in urls)
        if len(urls) == 2:
            a, b = medians.values()
            line += f"; ratio {b / a:.2f}"
        print(f"  {what}: {line}")


def args_model(doc: dict) -> str:
    return f"{doc['name']!r} ({len(doc['elements'])} elements, {len(doc['bonds'])} bonds)"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--url")
    ap.add_argument("--model", default="string_tube_unlike")
    ap.add_argument("--parameter", default="Ks1")
    ap.add_argument("--requests", type=int, default=200)
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--seconds", type=float, default=5.0, help="duration of the throughput run")
    args = ap.parse_args()

    procs: list[subprocess.Popen] = []
    url = args.url
    live_urls = {"as served": url}
    if url is None:
        proc, url = start_server()
        compressed, compressed_url = start_server(BONDSTUDIO_WS_COMPRESSION="1")
        procs += [proc, compressed]
        live_urls = {"uncompressed (default)": url, "permessage-deflate": compressed_url}
    try:
        doc = httpx.get(f"{url}/api/library/{args.model}").raise_for_status().json()
        base = doc["parameters"][args.parameter]["value"]
        if not isinstance(base, (int, float)):
            raise SystemExit(f"parameter {args.parameter} is an expression; choose a numeric one")

        def body(i: int) -> bytes:
            # a slider pull: the same model, one parameter moved a little each time
            return json.dumps({"model": doc, "parameters": {args.parameter: base * (1 + 0.001 * (i % 100))}}).encode()

        headers = {"content-type": "application/json"}
        with httpx.Client(timeout=30) as client:
            for i in range(10):  # warm-up: analysis cached, connections open
                client.post(f"{url}/api/simulate", content=body(i), headers=headers).raise_for_status()
            latencies = []
            size = 0
            for i in range(args.requests):
                payload = body(i)
                t0 = time.perf_counter()
                r = client.post(f"{url}/api/simulate", content=payload, headers=headers)
                data = r.content
                latencies.append((time.perf_counter() - t0) * 1e3)
                r.raise_for_status()
                size = len(data)
        points = len(json.loads(data)["t"])
        series = len(json.loads(data)["series"])
        print(
            f"POST /api/simulate, {args.model} ({len(doc['elements'])} elements, {len(doc['bonds'])} bonds), "
            f"{args.parameter} changed each request, {points} points x {series} series, {size / 1e3:.0f} kB answers"
        )
        print(
            f"  latency over {args.requests} sequential requests: median {statistics.median(latencies):.1f} ms, "
            f"p95 {percentile(latencies, 0.95):.1f} ms, min {min(latencies):.1f} ms"
        )

        done = [0] * args.clients
        errors = [0] * args.clients
        lat: list[list[float]] = [[] for _ in range(args.clients)]
        stop = threading.Event()

        def worker(k: int) -> None:
            with httpx.Client(timeout=60) as c:
                i = 0
                while not stop.is_set():
                    t0 = time.perf_counter()
                    r = c.post(f"{url}/api/simulate", content=body(k * 1000 + i), headers=headers)
                    _ = r.content
                    lat[k].append((time.perf_counter() - t0) * 1e3)
                    if r.status_code == 200:
                        done[k] += 1
                    else:
                        errors[k] += 1
                    i += 1

        threads = [threading.Thread(target=worker, args=(k,)) for k in range(args.clients)]
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        time.sleep(args.seconds)
        stop.set()
        for t in threads:
            t.join()
        elapsed = time.perf_counter() - t0
        all_lat = [x for xs in lat for x in xs]
        print(
            f"  throughput with {args.clients} concurrent clients: {sum(done) / elapsed:.0f} simulations/s "
            f"({sum(done)} in {elapsed:.1f} s, {sum(errors)} errors), latency median {statistics.median(all_lat):.1f} ms, "
            f"p95 {percentile(all_lat, 0.95):.1f} ms"
        )
        live_channel(live_urls, doc, args.parameter, args.requests)
        print(f"  machine: {os.cpu_count()} CPUs, Python {sys.version.split()[0]}")
    finally:
        for proc in procs:
            proc.terminate()
            proc.wait(10)


if __name__ == "__main__":
    main()
