"""Impacts benchmark (issue #15): what an end stop's impacts cost. Prints side-by-side ratios
from alternating rounds (this machine is shared and noisy: read the ratios, not the times).

A ball (1 kg, from 1 m) over 3 s, 3,001 output points, LSODA at rtol 1e-8, atol 1e-10:

1. on a Stop with restitution 0.7: 32 impacts, each located and applied as an impulse (the
   integrator starts afresh after each), then a rest on the floor held by the stop's effort;
2. on the stiff, damped where-law floor of bench/events_bench.py (1e5 N/m, 20 N s/m): each
   contact is two located switches and a stiff phase stepped through;
3. in free fall with no floor, for scale.

Run: .venv/bin/python bench/impacts_bench.py
"""

from __future__ import annotations

from events_bench import ball, compare

import bondstudio as bs

SETTINGS = {"t_end": 3.0, "points": 3001, "rtol": 1e-8, "atol": 1e-10}


def stopped_ball(restitution: float):
    return bs.parse_document(
        {
            "name": "ball on a stop",
            "elements": [
                {"id": "g", "type": "Se", "parameters": {"effort": "-9.81"}},
                {"id": "v", "type": "1"},
                {"id": "ball", "type": "I", "parameters": {"inertance": 1.0}, "initial": 0.0},
                {"id": "floor", "type": "Stop", "parameters": {"lower": 0, "restitution": restitution}, "initial": 1.0},
            ],
            "bonds": [
                {"id": "b1", "from": "g", "to": "v"},
                {"id": "b2", "from": "v", "to": "ball"},
                {"id": "b3", "from": "v", "to": "floor"},
            ],
        }
    )


def main() -> None:
    stop, floor, free = stopped_ball(0.7), ball(True), ball(False)
    a_stop, a_floor, a_free = bs.analyze(stop), bs.analyze(floor), bs.analyze(free)
    best = compare(
        {
            "stop": lambda: bs.simulate(stop, analysis=a_stop, **SETTINGS),
            "floor": lambda: bs.simulate(floor, analysis=a_floor, **SETTINGS),
            "free": lambda: bs.simulate(free, analysis=a_free, **SETTINGS),
        }
    )
    ms = {k: v[0] * 1e3 for k, v in best.items()}
    kinds = [e["kind"] for e in best["stop"][1].stats["events"]]
    print(
        f"1. ball on a Stop ({kinds.count('impact')} impacts, {kinds.count('rest')} rest) {ms['stop']:.1f} ms, "
        f"{best['stop'][1].stats['nfev']} calls: {ms['stop'] / ms['free']:.2f}x free fall"
    )
    print(
        f"2. ball on the stiff floor ({best['floor'][1].stats['event_count']} switches) {ms['floor']:.1f} ms, "
        f"{best['floor'][1].stats['nfev']} calls: {ms['floor'] / ms['free']:.2f}x free fall"
    )
    print(f"3. free fall {ms['free']:.1f} ms; the Stop costs {ms['stop'] / ms['floor']:.2f}x the stiff floor")


if __name__ == "__main__":
    main()
