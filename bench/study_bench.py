"""Parameter studies on workers (issue #17): 40 and 200 string-tube runs on 2 worker processes
against the same runs one after another; targets 0.6x (40 runs) and 0.55x (200 runs).

Each study varies Ks1 of models/string_tube_unlike.json over a grid and takes the peak of F1 (the
model's own settings: 2 s, LSODA). Measured side by side, in alternating rounds (the median of
``rounds`` is printed; this 2-core machine is shared, so read the ratios and the load average):

- one after another: ``simulate()`` of each point in this process, its analysis cached (the
  reference of the targets), and ``run_study`` on ``SerialExecutor`` (the same batches in this
  process: what the batching itself costs);
- the study on a warm pool of 2 forkserver processes (as the server keeps it) in batches, and
  beside it the old way on the same pool: one task per run, the document sent and parsed with
  each, every run's measure sent back alone (``run_point``);
- the same study on a Dask ``LocalCluster`` of 1, 2 and 4 worker processes (one thread each): its
  throughput in runs per second should grow with the workers up to this machine's cores.

The values of every path are checked equal to the float before anything is printed.

Linux shares the cores fairly between sessions (``sched_autogroup``), not between processes: a
pool's workers share their session's part. On a machine where other sessions keep the cores busy
two workers then get no more CPU than one process, and the wall-clock ratio says nothing about the
code. So the CPU each path used is printed too: this process's and the busiest worker's (from
/proc). A study on an idle machine takes about its busiest worker's CPU time, so that worker's CPU
against the CPU of the runs one after another is the ratio the study has where nothing competes.

Measured on 2026-12-25 at load 16 (``/proc/sys/kernel/sched_autogroup_enabled`` is 1): two busy
loops started from this session got 0.13 + 0.13 cores, the same two each in a session of its own
(``setsid``) 0.24 + 0.23. So the study also runs on a second warm pool whose workers each start a
session of their own (``os.setsid`` as the pool's initializer): each worker then gets the share of
the cores any session gets, as each process would get a core of its own on a machine that is not
shared, and that pool's wall-clock ratio is the one the code has there. Both pools are started and
warmed before anything is timed, as a server's pool is after its first study of the string tube:
each worker, and this process for the runs one after another, has the topology's native code
loaded (``native.wait``; without it the first second or so of runs take the Python code while numba
compiles beside them, in whichever path comes first). A first study on a new pool is printed apart,
once per server and topology; the parent's CPU per study (sending the batches, reading the results
back) is in the "CPU here" column.

Each ratio is the median over the rounds of a path's time over the reference's in the same round
(the host's speed changes from one second to the next). Beside the study, in the same rounds, the
host's floor: the CPU of each worker's half of the study as a plain Python loop, spun twice here
and once in each of the two workers: what two processes get of the host at that moment (on
2026-12-25, from 0.54x to 0.95x within the hour, the same loop on two cores at once taking up to
1.7 times as long on one core as on the other).

Run: .venv/bin/python bench/study_bench.py [rounds [dask_runs]]   (dask_runs 0: no Dask)
"""

from __future__ import annotations

import functools
import logging
import os
import statistics
import sys
import time
from collections.abc import Callable
from concurrent.futures import Executor, as_completed

import numpy as np

import bondstudio as bs
from bondstudio.analyses.batches import WorkerPool
from bondstudio.analyses.study import Axis, Measure, SerialExecutor, Study, run_point, run_study
from bondstudio.pipeline import native
from bondstudio.pipeline.analysis import analyze
from bondstudio.settings import REPO_ROOT

TARGETS = {40: 0.6, 200: 0.55}
MEASURE = Measure("peak", "F1")
MODEL = REPO_ROOT / "models" / "string_tube_unlike.json"


def warm(own_session: bool = False) -> None:
    """This process as a server's worker is after its first study of the string tube: the
    topology analysed and its native code loaded (``own_session``: in a session of its own)."""
    if own_session:
        os.setsid()
    native.wait(analyze(bs.load_document(MODEL)).compiled)


def study_of(doc, runs: int) -> Study:
    return Study(doc, [Axis("Ks1", tuple(float(v) for v in np.linspace(3e4, 3e5, runs)))], MEASURE, {})


def one_after_another(study: Study) -> np.ndarray:
    analysis = analyze(study.document)
    out = [float(np.max(bs.simulate(study.document, parameters=p, analysis=analysis)["F1"])) for p in study.points()]
    return np.array(out)


def per_run_tasks(study: Study, pool: Executor) -> np.ndarray:
    """The way studies ran before batches: one task per run, the document with each."""
    doc_json = study.document.to_json_dict()
    points = study.points()
    futures = {pool.submit(run_point, doc_json, p, MEASURE, study.settings): i for i, p in enumerate(points)}
    values = np.full(len(points), np.nan)
    for f in as_completed(futures):
        values[futures[f]] = f.result()
    return values


def timed(fn: Callable[[], np.ndarray]) -> tuple[float, np.ndarray]:
    start = time.perf_counter()
    values = fn()
    return time.perf_counter() - start, np.asarray(values, dtype=float).ravel()


def dask_cluster(n: int):
    """A Dask LocalCluster of ``n`` worker processes (one thread each), its client and executor."""
    from distributed import Client, LocalCluster

    cluster = LocalCluster(
        n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0", silence_logs=logging.ERROR
    )
    client = Client(cluster)
    return cluster, client, client.get_executor()


def cpu_seconds(pid: int) -> float:
    """User and system CPU seconds of a process so far (from /proc; 0 where there is none)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def compare(
    paths: dict[str, Callable[[Study], np.ndarray]],
    study: Study,
    rounds: int,
    workers: list[int] = (),
    unchecked: frozenset[str] = frozenset(),
) -> tuple[dict[str, list[float]], dict[str, tuple[float, float]]]:
    """Each path's seconds in each of the alternating rounds (every path's values checked equal,
    but those ``unchecked``), and the median CPU seconds each path used: this process's, and the
    busiest worker's."""
    times: dict[str, list[float]] = {name: [] for name in paths}
    cpu: dict[str, list[tuple[float, float]]] = {name: [] for name in paths}
    reference = None
    for _ in range(rounds):
        for name, fn in paths.items():
            before, own = [cpu_seconds(p) for p in workers], time.process_time()
            seconds, values = timed(lambda fn=fn: fn(study))
            own = time.process_time() - own
            busiest = max((cpu_seconds(p) - b for p, b in zip(workers, before, strict=True)), default=0.0)
            times[name].append(seconds)
            cpu[name].append((own, busiest))
            if name in unchecked:
                continue
            if reference is None:
                reference = values
            elif not np.array_equal(values, reference):
                raise AssertionError(f"{name}: values differ from the first path's")
    cpu_median = {
        name: (statistics.median(c[0] for c in cs), statistics.median(c[1] for c in cs)) for name, cs in cpu.items()
    }
    return times, cpu_median


def ratio(times: dict[str, list[float]], name: str, base: str) -> float:
    """The median over the rounds of ``name``'s time over ``base``'s in the same round (the host's
    speed changes from one second to the next: a round's paths ran within a second of each other)."""
    return statistics.median(t / b for t, b in zip(times[name], times[base], strict=True))


def spin(n: int) -> np.ndarray:
    """``n`` turns of a Python loop: CPU and nothing else (the floor's work)."""
    total = 0
    for i in range(n):
        total += i
    return np.array([float(total)])


def turns_like(seconds: float) -> int:
    """The turns of :func:`spin` that take about ``seconds`` here."""
    start = time.perf_counter()
    spin(100_000)
    return max(1, int(100_000 * seconds / (time.perf_counter() - start)))


def main(rounds: int = 3, dask_runs: int = 100) -> int:
    doc = bs.load_document(MODEL)
    print(f"load average before: {' '.join(f'{x:.2f}' for x in os.getloadavg())} ({os.cpu_count()} cores)")
    start = time.perf_counter()
    first = WorkerPool(2)
    run_study(study_of(doc, 40), first)  # a new pool's first study: workers started, the topology compiled
    cold = time.perf_counter() - start
    first.shutdown()
    warm()
    pool = WorkerPool(2, warm)  # warm, as the server keeps it
    # the same pool with each worker in a session of its own (see the module docstring)
    own = WorkerPool(2, functools.partial(warm, own_session=True))
    for executor in (pool, own):
        run_study(study_of(doc, 4), executor)  # (every worker started)
    ok = True
    try:
        paths: dict[str, Callable[[Study], np.ndarray]] = {
            "one after another (simulate)": one_after_another,
            "run_study, SerialExecutor": lambda s: run_study(s, SerialExecutor()).values,
            "2 processes, batches": lambda s: run_study(s, pool).values,
            "2 processes, batches, own sessions": lambda s: run_study(s, own).values,
            "2 processes, one task per run (before)": lambda s: per_run_tasks(s, pool),
        }
        workers = [*pool._processes, *own._processes]
        base = "one after another (simulate)"
        for runs, target in TARGETS.items():
            study = study_of(doc, runs)
            one_after_another(study)
            turns = turns_like(timed(lambda study=study: one_after_another(study))[0] / 2)
            floor = {  # the same CPU as each worker's half of the study, and nothing else
                "floor: spun here twice": lambda s, n=turns: spin(n) + spin(n),
                "floor: spun once in each own-session worker": lambda s, n=turns: sum(
                    f.result() for f in [own.submit(spin, n) for _ in range(2)]
                ),
            }
            times, cpu = compare({**paths, **floor}, study, rounds, workers, unchecked=frozenset(floor))
            base_cpu = cpu[base][0]
            print(
                f"\n{runs} runs (median of {rounds} rounds, each ratio against the reference in its own round; "
                "every path's values equal to the float):"
            )
            print(f"  {'':44s} {'wall':>8s}  {'ratio':>5s}  {'runs/s':>6s}   CPU here / busiest worker")
            for name, ts in times.items():
                here, worker = cpu[name]
                t = statistics.median(ts)
                reference = "floor: spun here twice" if name in floor else base
                print(
                    f"  {name:44s} {t * 1e3:6.0f} ms  {ratio(times, name, reference):5.2f}x  "
                    f"{runs / t if name not in floor else float('nan'):6.0f}   "
                    f"{here * 1e3:6.0f} / {worker * 1e3:6.0f} ms"
                )
            # judged on the workers in sessions of their own: in this session two workers share
            # the one share of the cores the session gets (see the module docstring)
            got = ratio(times, "2 processes, batches, own sessions", base)
            met = got <= target
            ok &= met
            print(
                f"  target: 2 processes <= {target}x one after another: {got:.2f}x with the workers in sessions of "
                f"their own, {'met' if met else 'MISSED'} (in this session: "
                f"{ratio(times, '2 processes, batches', base):.2f}x, the session's share of the cores)"
            )
            # What two processes get of this host right now: two fixed halves of plain CPU, no
            # study (the host's two cores are not always two cores' worth; claims can beat it
            # where one core runs slower than the other, fixed halves cannot).
            print(
                f"  the host's floor (two fixed halves of the same CPU spun, no study): "
                f"{ratio(times, 'floor: spun once in each own-session worker', 'floor: spun here twice'):.2f}x"
            )
            # On an idle machine the study takes about its busiest worker's CPU time: the ratio
            # it would have where nothing else competes for the cores (see the module docstring).
            worker = cpu["2 processes, batches"][1]
            print(f"  busiest worker's CPU / one after another's CPU: {worker / base_cpu:.2f}x")
        print(
            f"a new pool's first study (2 forkserver processes started, 40 runs, the topology compiled "
            f"in each): {cold * 1e3:.0f} ms, once per server and topology"
        )
    finally:
        pool.shutdown()
        own.shutdown()
    try:
        if not dask_runs:
            raise ImportError
        import distributed  # noqa: F401
    except ImportError:
        print("\nDask: not installed (pip install 'dask[distributed]')")
    else:
        # one cluster at a time: an idle cluster's scheduler, nannies and workers would share the
        # cores (and this session's part of them) with the one measured
        print(f"\nDask, {dask_runs} runs (median of {rounds} rounds), each cluster beside the runs one after another:")
        study = study_of(doc, dask_runs)
        for n in (1, 2, 4):
            cluster, client, executor = dask_cluster(n)
            try:
                client.run(warm)  # every worker warm
                run_study(study_of(doc, 4 * n), executor)
                times, _ = compare(
                    {"one after another": one_after_another, "dask": lambda s, e=executor: run_study(s, e).values},
                    study,
                    rounds,
                )
            finally:
                client.close()
                cluster.close()
            t = statistics.median(times["dask"])
            print(
                f"  {n} worker(s): {t * 1e3:6.0f} ms, {dask_runs / t:5.0f} runs/s, "
                f"{ratio(times, 'dask', 'one after another'):5.2f}x one after another"
            )
    print(f"load average after: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(*(int(a) for a in sys.argv[1:3])))
