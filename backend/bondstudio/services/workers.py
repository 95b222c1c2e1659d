"""Several worker processes (``bondstudio serve --workers N``): which state lives where, and why.

uvicorn's workers share one listening socket, so each connection of a browser reaches any of
them. What one process held in memory was therefore either moved to where every worker reads
it, or routed so that it is always reached in the one process that holds it:

==========================  ==================================================================
state                       where it lives with several workers
==========================  ==================================================================
saved models, accounts      the store (SQLite in WAL mode, one writer at a time by ``BEGIN
                            IMMEDIATE``, or PostgreSQL): shared already. ``serve`` creates or
                            migrates it once before the workers start; each worker opening it
                            again finds it up to date (SQLite: ``CREATE ... IF NOT EXISTS``
                            with a 30 s busy wait; PostgreSQL: an advisory lock).
3D view sessions, viser     **routed**: one viewer process holds them (``api/viewer_forward.py``);
                            every worker forwards ``/viser`` and ``/api/viewer/`` to it. A
                            session is a viser scene per browser plus the playback clock, held
                            by viser's server and the animation thread: it cannot be split, and
                            copies in each worker would drift and draw N times. One process also
                            keeps the per-client and total caps on sessions and ``/viser``
                            sockets exact. The cost: one more local hop, and a result posted
                            without one is simulated in that process.
studies, Monte Carlo, fits  **moved**: they run where their ``POST`` landed (their pool, thread
                            or Dask client cannot move), and their records are rows of the store
                            and their progress messages on the broker (``shared_jobs.py``), so
                            ``GET``, ``DELETE`` and the progress socket work from any worker;
                            the limits on jobs waiting or running, per server and per client,
                            count the rows. A job whose process died is answered ``failed``
                            (``worker-lost``) after 30 s without its stamp.
study pool                  each worker starts its own, of ``BONDSTUDIO_STUDY_WORKERS``
                            processes (set it to the cores divided by the workers), or all share
                            the Dask cluster of ``BONDSTUDIO_DASK_SCHEDULER``: the runs' progress
                            comes back to the worker that sent them and reaches any worker's
                            socket as above.
live channel ``/api/live``  per socket, and a socket stays with the worker that accepted it:
                            nothing shared. (A teacher's live session reaches the students'
                            sockets on any worker through the broker, ``services/broker.py``.)
runs in flight (``run``)    per process, each registered where it runs; a stop reaching another
                            worker is asked of all over the broker (``run_stops.py``), and the
                            run's worker answers that it stopped it (a 404 after about a second).
analysis caches             per process, on purpose: a miss costs one analysis, and sharing
                            compiled systems between processes would cost more than it saves.
simulation slots and queue  per process: that is the point, N workers run N times as many.
sign-in and join rates      **moved**: sign-in attempts (per e-mail and per address) and wrong
                            join codes (per address) are counted in the store
                            (``bondstudio_rates``, ``shared_limits.py``), so that N workers
                            allow what one does: kept per process, an attacker whose
                            connections reached every worker had N times the password guesses
                            per e-mail and per address, and N times the join-code guesses. One
                            statement per attempt (an upsert that decides and spends together:
                            two workers counting at once cannot both take the last one), each
                            process deleting full buckets' rows at most once a minute; the same
                            429, message and ``Retry-After`` as before. A join code's attempt is
                            reserved before the code is looked up (guesses sent at once cannot
                            all pass first) and given back when it was right. With one worker
                            the count is in the store as well (one code path).
save and share-read rates   per process, on purpose: a client may make up to N times
                            ``BONDSTUDIO_SAVES_PER_MINUTE`` saves, and open N times 120 models by
                            share link, a minute, as many as there are workers its connections
                            reach. Both bound load, not guessing (a share token is 256 random
                            bits; the storage quota, ``BONDSTUDIO_MAX_STORE_BYTES``, is checked
                            in the store and holds for all), and a count in the store is one
                            more committed write per request: on SQLite (synchronous=FULL) a
                            take alone cost 2.3 ms and a share read with it 2.5x one without
                            (``bench/shared_limits_bench.py``, load 12).
ended sessions              over the broker (``accounts.sessions.announce_ended``), to every
                            worker's sockets; ``bondstudio users revoke/disable/passwd`` (another
                            process) publishes the same message through PostgreSQL or, on
                            SQLite, through the relay ``serve`` advertises beside the database
                            file (``broker.publish_from_outside``). One ``serve`` on SQLite has no
                            broker across processes: its sockets find out at their next check
                            (every 5 s).
``X-BondStudio-Worker``     a random id per process (``api/workers.py``), not the pid: enough to
                            tell workers apart and pin a connection, nothing about the machine.
==========================  ==================================================================
"""

from __future__ import annotations

from bondstudio.settings import Settings


def several_workers(settings: Settings) -> bool:
    """Whether this process is one of several workers (its jobs are recorded for the others)."""
    return settings.workers > 1


__all__ = ["several_workers"]
