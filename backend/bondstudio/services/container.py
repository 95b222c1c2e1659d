"""What one running app holds: settings, store, model library, the 3D view, the study manager
and the limits (simulation slots, save, sign-in, join-code and share-link rates, viewer sockets).

Made once by ``create_app`` (the 3D view and the study manager are started in its lifespan) and
kept on ``app.state.services``; routes reach every part of it through the dependencies in
``bondstudio.api.deps``, never through ``app.state`` directly.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from bondstudio.pipeline.analysis import configure_cache
from bondstudio.services.broker import Broker, open_broker
from bondstudio.services.limits import ClientRate
from bondstudio.services.shared_limits import SharedRate, migrate_rates
from bondstudio.services.workers import several_workers
from bondstudio.settings import Settings
from bondstudio.store import ModelStore
from bondstudio.store.library import ModelLibrary
from bondstudio.viewer.limits import SocketCap

if TYPE_CHECKING:  # (started in the app's lifespan; importing them here would start nothing)
    from bondstudio.services.jobs import StudyManager
    from bondstudio.services.shared_jobs import JobRecords
    from bondstudio.viewer.service import Viewer


#: Models one client address may open by share link a minute (a class behind one NAT opening
#: a link together is 30; a token of 256 bits is not guessed, this bounds the work).
SHARED_READS_PER_MINUTE = 120
#: Wrong join codes one client address may try a minute (a code is 8 of 31 characters).
JOIN_CODES_PER_MINUTE = 10
#: Requests one client address may make a minute on a share link's pass, signed out (analysis,
#: runs, a live channel opened: ``api/share_pass.py``); a slider drag on the live channel is
#: one request for the whole channel.
SHARED_RUNS_PER_MINUTE = 120


@dataclass
class Services:
    """Everything one running app holds: made in ``create_app``, kept on ``app.state.services``."""

    settings: Settings
    store: ModelStore
    library: ModelLibrary
    #: Simulations that may run at once (HTTP and live channel alike); the rest wait their turn.
    simulation_slots: threading.BoundedSemaphore = field(init=False)
    #: Saves per client address (``BONDSTUDIO_SAVES_PER_MINUTE``).
    save_rate: ClientRate = field(init=False)
    #: Sign-in attempts per e-mail and per client address (``BONDSTUDIO_LOGINS_PER_MINUTE``) and
    #: wrong join codes per client address (:data:`JOIN_CODES_PER_MINUTE`): counted in the
    #: store, for every worker together (``services/shared_limits.py``).
    login_rate_email: SharedRate = field(init=False)
    login_rate_client: SharedRate = field(init=False)
    join_codes: SharedRate = field(init=False)
    #: Models opened by share link per client address (:data:`SHARED_READS_PER_MINUTE`), per
    #: process (it bounds work, not guessing: see ``services/workers.py``).
    shared_reads: ClientRate = field(init=False)
    #: Requests on a share link's pass per client address (:data:`SHARED_RUNS_PER_MINUTE`).
    shared_runs: ClientRate = field(init=False)
    #: ``/viser`` sockets per client address and in all.
    viewer_sockets: SocketCap = field(init=False)
    #: The 3D view (viser), while the app runs; None when it is off (``BONDSTUDIO_VIEWER=0``).
    viewer: Viewer | None = None
    #: Parameter studies: made on first use, closed (its pool stopped) when the app stops.
    studies: StudyManager | None = None
    #: The store's integrity as checked at start (``PRAGMA integrity_check``); None before.
    store_integrity: str | None = None
    #: Messages between requests (live sessions, dashboards, progress), across the processes
    #: when there are several (``BONDSTUDIO_BROKER``): ``services/broker.py``.
    broker: Broker = field(init=False)
    #: With several workers: every worker's studies and fits, by their rows in the store
    #: (``services/shared_jobs.py``); None with one.
    job_records: JobRecords | None = None

    def __post_init__(self) -> None:
        s = self.settings
        self.simulation_slots = threading.BoundedSemaphore(s.max_simulations)
        self.save_rate = ClientRate(s.saves_per_minute, "saves", "BONDSTUDIO_SAVES_PER_MINUTE")
        tables = self.store.tables
        migrate_rates(tables)
        self.login_rate_email = SharedRate(
            tables,
            "login-email",
            s.logins_per_minute,
            "sign-in attempts",
            "BONDSTUDIO_LOGINS_PER_MINUTE",
            code="too-many-logins",
            source="for this e-mail",
        )
        self.login_rate_client = SharedRate(
            tables,
            "login-client",
            s.client_logins_per_minute,
            "sign-in attempts",
            "BONDSTUDIO_CLIENT_LOGINS_PER_MINUTE",
            code="too-many-logins",
        )
        self.join_codes = SharedRate(
            tables,
            "join-code",
            JOIN_CODES_PER_MINUTE,
            "wrong join codes",
            "JOIN_CODES_PER_MINUTE",
            code="too-many-join-codes",
            field="code",
            hint="wait {wait} s, then type the code your teacher gave",
        )
        self.shared_reads = ClientRate(SHARED_READS_PER_MINUTE, "shared models opened", "SHARED_READS_PER_MINUTE")
        self.shared_runs = ClientRate(SHARED_RUNS_PER_MINUTE, "requests on a share link", "SHARED_RUNS_PER_MINUTE")
        self.viewer_sockets = SocketCap(s.max_viewer_sockets_per_client, s.max_viewer_sockets_total)
        self.broker = open_broker(s)  # (a broker across processes connects on first use)
        configure_cache(s.analysis_cache_mb)  # (the engine's caches are the process's)
        if several_workers(s):  # (see services/workers.py)
            from bondstudio.services.shared_jobs import JobRecords

            self.job_records = JobRecords(self.store.tables, self.broker)

    def study_manager(self) -> StudyManager:
        """The study manager (made on first use: an app used without its lifespan has none yet)."""
        if self.studies is None:
            from bondstudio.services.jobs import StudyManager

            self.studies = StudyManager(self.settings, records=self.job_records)
        return self.studies
