"""Events benchmark (issue #15): what locating switches costs. Prints side-by-side ratios from
alternating rounds (this machine is shared and noisy: read the ratios, not the times).

An RC circuit (R = 0.5, C = 0.2) over 2.5 s, 2,501 output points, LSODA at rtol 1e-8:

1. driven by a square wave ``V*(sin(w*t) > 0)`` of 25 periods: 50 switches, each located as an
   event (the integrator stops there and starts afresh);
2. the same circuit driven by the smooth ``V*(0.5 + 0.5*sin(w*t))``: no events (target: run 1
   costs at most 3x this one);
3. run 1's model with its switches not held (integrated as written, the way switching laws were
   integrated before events): what locating them costs over stepping through them.

Also the bouncing ball of tests/engine/test_events.py (a stiff, damped floor; 6 contact events in
2.5 s) against the same ball in free fall with no floor, for scale.

Run: .venv/bin/python bench/events_bench.py
"""

from __future__ import annotations

import math
import time
from typing import Any

import bondstudio as bs

W = 2 * math.pi * 10.0  # 25 periods in 2.5 s
SETTINGS = {"t_end": 2.5, "points": 2501, "rtol": 1e-8, "atol": 1e-10}


def rc(drive: str):
    return bs.parse_document(
        {
            "name": "RC",
            "parameters": {"R0": {"value": 0.5}, "C0": {"value": 0.2}, "V": {"value": 2.0}, "w": {"value": W}},
            "elements": [
                {"id": "E", "type": "Se", "parameters": {"effort": drive}},
                {"id": "J", "type": "1"},
                {"id": "R", "type": "R", "parameters": {"resistance": "R0"}},
                {"id": "C", "type": "C", "parameters": {"compliance": "C0"}, "initial": 0.0},
            ],
            "bonds": [
                {"id": "b1", "from": "E", "to": "J"},
                {"id": "b2", "from": "J", "to": "R"},
                {"id": "b3", "from": "J", "to": "C"},
            ],
        }
    )


def ball(floor: bool):
    elements: list[dict[str, Any]] = [
        {"id": "g", "type": "Se", "parameters": {"effort": "-9.81"}},
        {"id": "v", "type": "1"},
        {"id": "ball", "type": "I", "parameters": {"inertance": 1.0}, "initial": 0.0},
        {
            "id": "floor",
            "type": "C",
            "parameters": {"effort_law": "where(q < 0, 1e5*q + 20*f, 0)" if floor else "0*q"},
            "initial": 1.0,
        },
    ]
    bonds = [{"id": "b1", "from": "g", "to": "v"}, {"id": "b2", "from": "v", "to": "ball"}]
    bonds.append({"id": "b3", "from": "v", "to": "floor"})
    return bs.parse_document({"name": "ball", "elements": elements, "bonds": bonds})


def timed(run) -> tuple[float, Any]:
    start = time.perf_counter()
    result = run()
    return time.perf_counter() - start, result


def compare(runs: dict[str, Any], rounds: int = 7) -> dict[str, tuple[float, Any]]:
    """Best time of each run over alternating rounds (after a warm-up), and its last result."""
    best: dict[str, tuple[float, Any]] = {}
    for run in runs.values():
        run()
    for _ in range(rounds):
        for name, run in runs.items():
            seconds, result = timed(run)
            if name not in best or seconds < best[name][0]:
                best[name] = (seconds, result)
    return best


def main() -> None:
    square, smooth = rc("V*(sin(w*t) > 0)"), rc("V*(0.5 + 0.5*sin(w*t))")
    a_square, a_smooth = bs.analyze(square), bs.analyze(smooth)
    compiled = a_square.compiled
    assert compiled is not None

    def as_written():
        compiled.__dict__["switching"] = None  # (the cached relations, hidden for this run)
        try:
            return bs.simulate(square, analysis=a_square, **SETTINGS)
        finally:
            compiled.__dict__.pop("switching")

    best = compare(
        {
            "square": lambda: bs.simulate(square, analysis=a_square, **SETTINGS),
            "smooth": lambda: bs.simulate(smooth, analysis=a_smooth, **SETTINGS),
            "as written": as_written,
        }
    )
    events = best["square"][1].stats["event_count"]
    ms = {k: v[0] * 1e3 for k, v in best.items()}
    print(
        f"1./2. RC, square wave ({events} events) {ms['square']:.1f} ms vs smooth drive {ms['smooth']:.1f} ms: "
        f"{ms['square'] / ms['smooth']:.2f}x (target <= 3x)"
    )
    print(
        f"3.    the square wave integrated as written (switches not located) {ms['as written']:.1f} ms: "
        f"locating them costs {ms['square'] / ms['as written']:.2f}x"
    )
    with_floor, free = ball(True), ball(False)
    a_floor, a_free = bs.analyze(with_floor), bs.analyze(free)
    best = compare(
        {
            "floor": lambda: bs.simulate(with_floor, analysis=a_floor, **SETTINGS),
            "free": lambda: bs.simulate(free, analysis=a_free, **SETTINGS),
        }
    )
    ms = {k: v[0] * 1e3 for k, v in best.items()}
    print(
        f"4.    bouncing ball ({best['floor'][1].stats['event_count']} events) {ms['floor']:.1f} ms vs free fall "
        f"{ms['free']:.1f} ms: {ms['floor'] / ms['free']:.2f}x"
    )


if __name__ == "__main__":
    main()
