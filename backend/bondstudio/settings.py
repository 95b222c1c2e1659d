"""Settings of the web service: paths and limits, read from environment variables.

Every setting has a default that works from a checkout of the repository; each can be changed
with an environment variable (``BONDSTUDIO_<NAME>``), so the same code runs in a checkout, in a
container and in tests.

==============================  =============================================================
variable                        meaning (default)
==============================  =============================================================
``BONDSTUDIO_DATA``             folder of the saved-models database (``<repo>/data``)
``BONDSTUDIO_DATABASE_URL``     store URL: ``sqlite:///path/file.sqlite`` or a PostgreSQL
                                database, ``postgresql://user:password@host:5432/db``
                                (``sqlite:///<data>/bondstudio.sqlite``)
``BONDSTUDIO_MODELS``           folder of the model library (``<repo>/models``)
``BONDSTUDIO_FRONTEND``         built editor served at ``/`` (``<repo>/frontend/dist``)
``BONDSTUDIO_HOST``/``_PORT``   address ``bondstudio serve`` binds (``127.0.0.1``, ``8000``)
``BONDSTUDIO_WORKERS``          server processes ``bondstudio serve`` starts, sharing the port
                                (1; see ``bondstudio.services.workers``)
``BONDSTUDIO_VIEWER_SOCKET``    set by ``bondstudio serve`` for its workers: the Unix socket of
                                the process that serves the 3D view for all of them (none)
``BONDSTUDIO_ALLOWED_HOSTS``    host names the service answers to, comma separated; ``*`` for any
                                (``127.0.0.1,localhost,::1``; see ``bondstudio.services.origins``)
``BONDSTUDIO_AUTH``             accounts and sign-in: ``on``, ``off`` or ``auto``: on when the
                                service binds an address other than loopback (``auto``)
``BONDSTUDIO_SECURE_COOKIES``   send the session cookies with ``Secure`` always (``1`` behind
                                a TLS proxy); else only on a request that came over https (0)
``BONDSTUDIO_TRUST_PROXY``      ``1``: a reverse proxy in front sets ``X-Forwarded-Proto`` and
                                ``X-Forwarded-For``, which then say https and the client's
                                address (its last entry); never trusted otherwise (0)
``BONDSTUDIO_SESSION_IDLE_HOURS``  hours a session may go unused before it ends (12)
``BONDSTUDIO_SESSION_DAYS``     days a session lasts at most, used or not (14)
``BONDSTUDIO_SESSION_RECHECK_S``  seconds between an open socket's looks at its session, which
                                close it when the session ended unannounced (expired; 5)
``BONDSTUDIO_LOGINS_PER_MINUTE``  sign-in attempts per e-mail per minute, in bursts of as many;
                                more get 429 ``too-many-logins`` (10)
``BONDSTUDIO_CLIENT_LOGINS_PER_MINUTE``  sign-in attempts per client address per minute (60:
                                a class behind one NAT signing in at once)
``BONDSTUDIO_MAX_ELEMENTS``     elements in one model (5000)
``BONDSTUDIO_MAX_BONDS``        bonds in one model (10000)
``BONDSTUDIO_MAX_DOCUMENT_BYTES``  bytes of one request body or saved document (5 MB)
``BONDSTUDIO_MAX_DATA_VALUES``  numbers in all the data sets of one model (times and values;
                                200000); more: 413 naming the data set
``BONDSTUDIO_MAX_STORE_BYTES``  bytes of every saved revision together, trash included; a save
                                past it is refused with 507 (1 GB)
``BONDSTUDIO_SAVES_PER_MINUTE`` saves (new models and revisions) one client address may make
                                per minute, in bursts of as many; more get 429 (60)
``BONDSTUDIO_MAX_POINTS``       output points of one simulation (20001)
``BONDSTUDIO_MAX_T_END``        simulated time span in seconds (1e6)
``BONDSTUDIO_TIME_BUDGET``      wall-clock seconds one simulation may take (10)
``BONDSTUDIO_MAX_SIMULATIONS``  simulations that run at once; more wait (number of CPUs)
``BONDSTUDIO_ANALYSIS_BUDGET``  wall-clock seconds one analysis (flatten, causality, equations,
                                compile) may take (10)
``BONDSTUDIO_ANALYSIS_CACHE_MB``  megabytes of cached analyses (and as many of flattened
                                documents), by an estimate of each one's size; the least
                                recently used go first (256)
``BONDSTUDIO_SIMULATION_MEMO_MB``  megabytes of recent simulation results kept per process:
                                a run asked again with the same model, parameters and
                                settings (thirty students following a teacher) is answered
                                from it, and identical runs in flight are computed once; 0
                                turns it off (64)
``BONDSTUDIO_MAX_QUEUE``        heavy requests (analysis, simulation, power, classroom, modules)
                                that may wait for one of the MAX_SIMULATIONS workers; more: 503 (16)
``BONDSTUDIO_TRASH_DAYS``       days a deleted model can be restored (30)
``BONDSTUDIO_MAX_STUDIES``      parameter studies that run at once; as many more may wait (2)
``BONDSTUDIO_MAX_STUDY_RUNS``   points of one study's grid (1000)
``BONDSTUDIO_STUDY_WORKERS``    processes of the study pool (number of CPUs)
``BONDSTUDIO_STUDY_BUDGET``     wall-clock seconds one study's runs may take in all (600)
``BONDSTUDIO_CLIENT_STUDIES``   studies one client address may have running or waiting (2)
``BONDSTUDIO_MAX_FITS``         parameter fits that run at once; one more is refused with 429 (2)
``BONDSTUDIO_FIT_BUDGET``       wall-clock seconds one fit may take in all (120)
``BONDSTUDIO_DASK_SCHEDULER``   run studies on this Dask cluster (``tcp://host:8786``), not the pool
``BONDSTUDIO_BROKER``           messages between processes (live sessions, progress): ``local``,
                                a PostgreSQL URL (LISTEN/NOTIFY) or ``unix:/path`` (a relay);
                                unset: the store's PostgreSQL, else ``local`` (``bondstudio serve
                                --workers N`` on SQLite starts a relay; ``services/broker.py``)
``BONDSTUDIO_WS_COMPRESSION``   compress WebSocket messages (permessage-deflate): ``1`` for
                                a slow network; off by default, since on loopback and a LAN
                                compressing a slider's answer costs more than sending it (0)
``BONDSTUDIO_MAX_VIEWER_SOCKETS_PER_CLIENT``  ``/viser`` sockets one client address may hold
                                open; each holds 3 file descriptors (16)
``BONDSTUDIO_MAX_VIEWER_SOCKETS_TOTAL``  ``/viser`` sockets open in all (150: 450 descriptors
                                of the usual 1024)
``BONDSTUDIO_MAX_VIEWER_SESSIONS_PER_CLIENT``  3D view sessions one client address keeps; its
                                oldest unwatched goes first (16)
``BONDSTUDIO_TEST_SAVE_PAUSE``  crash tests only: seconds a save holds its transaction (0)
==============================  =============================================================
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

#: The checkout this module lives in (``backend/bondstudio/settings.py`` -> repository root).
REPO_ROOT = Path(__file__).resolve().parents[2]

PREFIX = "BONDSTUDIO_"


def _default_root() -> Path:
    # An installed (non-editable) package has no checkout around it: fall back to the cwd.
    return REPO_ROOT if (REPO_ROOT / "backend").is_dir() else Path.cwd()


def _flag(raw: str) -> bool:
    """An on/off variable: 1, true, yes, on or 0, false, no, off (any case)."""
    value = raw.strip().lower()
    if value in ("1", "true", "yes", "on"):
        return True
    if value in ("0", "false", "no", "off"):
        return False
    raise ValueError(raw)


def _auth_mode(raw: str) -> str:
    """``on``, ``off`` or ``auto`` (any case; 1/0, true/false, yes/no too)."""
    value = raw.strip().lower()
    if value == "auto":
        return value
    return "on" if _flag(value) else "off"


#: Addresses of this machine only: served on one of them, ``auth=auto`` needs no sign-in.
LOOPBACK_HOSTS = frozenset({"127.0.0.1", "localhost", "::1"})


def _names(raw: str) -> tuple[str, ...]:
    """A comma-separated list of names, e.g. ``bondstudio.lan,192.168.1.20``."""
    names = tuple(n.strip().lower() for n in raw.split(",") if n.strip())
    if not names:
        raise ValueError(raw)
    return names


@dataclass(frozen=True)
class Settings:
    """Paths and limits of one running service. Build with :meth:`from_env`."""

    data_dir: Path = field(default_factory=lambda: _default_root() / "data")
    models_dir: Path = field(default_factory=lambda: _default_root() / "models")
    frontend_dir: Path = field(default_factory=lambda: _default_root() / "frontend" / "dist")
    database_url: str | None = None
    host: str = "127.0.0.1"
    port: int = 8000
    #: Server processes (uvicorn workers) sharing the port: see ``bondstudio.services.workers``.
    workers: int = 1
    #: The 3D view's own process (several workers): its Unix socket; None: this process's viser.
    viewer_socket: str | None = None
    #: Host names a request's Host header may name (DNS rebinding guard); "*" allows any.
    allowed_hosts: tuple[str, ...] = ("127.0.0.1", "localhost", "::1")
    #: Accounts and sign-in (``bondstudio.accounts``): ``on``, ``off``, or ``auto`` (on when
    #: ``host`` is not a loopback address, so ``make run`` on 127.0.0.1 stays login-free).
    auth: str = "auto"
    #: Session cookies always ``Secure`` (a TLS proxy in front), and whether that proxy's
    #: ``X-Forwarded-Proto``/``-For`` are believed (``bondstudio.api.auth_guard``).
    secure_cookies: bool = False
    trust_proxy: bool = False
    #: A session ends after this long unused, and this long after sign-in in any case.
    session_idle_hours: float = 12.0
    session_days: float = 14.0
    #: Seconds between an open socket's looks at its session (``api/session_sockets.py``): an
    #: ended session announced on the broker closes its sockets at once, else at the next look.
    session_recheck_s: float = 5.0
    #: Sign-in attempts per minute per e-mail and per client address (each Argon2 check costs
    #: 64 MiB and about 0.1 s of a core: unbounded, a loop of wrong passwords is a slow DoS).
    logins_per_minute: int = 10
    client_logins_per_minute: int = 60

    max_elements: int = 5_000
    max_bonds: int = 10_000
    max_document_bytes: int = 5_000_000
    #: Numbers (times and values) in all the data sets of one model: 200,000 is 100 s of two
    #: columns at 1 kHz, about 4 MB of JSON (the body limit stays the outer bound).
    max_data_values: int = 200_000
    #: Bytes of all saved revisions (the storage quota) and saves per client address per minute:
    #: unbounded, one client saved 8,000 models (800 MB) in a minute.
    max_store_bytes: int = 1_000_000_000
    saves_per_minute: int = 60
    max_points: int = 20_001
    max_t_end: float = 1e6
    time_budget: float = 10.0
    max_simulations: int = field(default_factory=lambda: max(1, os.cpu_count() or 1))
    #: Seconds one analysis may take: 4,127 expanded elements took about 2 s to analyse here.
    analysis_budget: float = 10.0
    #: Megabytes of cached analyses (one of a 5,000-element model holds about 21 MB; counted,
    #: 128 of them took a process to 2.9 GB), and as many of flattened documents.
    analysis_cache_mb: float = 256.0
    #: Megabytes of recent simulation results (``services/simulation_memo.py``); 0: off.
    simulation_memo_mb: float = 64.0
    #: Heavy requests waiting for a worker, beyond the MAX_SIMULATIONS running.
    max_queue: int = 16
    trash_days: float = 30.0
    max_studies: int = 2
    max_study_runs: int = 1_000
    study_workers: int = field(default_factory=lambda: max(1, os.cpu_count() or 1))
    #: Seconds of runs one study may take in all (the sum of its runs' times, over every worker).
    study_budget: float = 600.0
    #: Studies one client address may have running or waiting at once.
    client_studies: int = 2
    #: Parameter fits that run at once (each a thread: a fit's runs are sequential), and the
    #: seconds one fit may take in all (its runs each within ``time_budget`` too).
    max_fits: int = 2
    fit_budget: float = 120.0
    #: Address of a Dask scheduler to run studies on (``dask[distributed]`` extra); None: the pool.
    dask_scheduler: str | None = None
    #: Messages between processes (``bondstudio.services.broker.open_broker``); None: chosen by the store.
    broker_url: str | None = None
    #: Compress WebSocket messages (live channel, 3D view). Off: deflating a slider's 90 kB answer
    #: took 6 ms of a 16 ms round trip on loopback, 32 ms of 42 ms for every series
    #: (``bench/api_latency.py`` prints both).
    ws_compression: bool = False
    #: ``/viser`` sockets per client address and in all (see ``bondstudio.viewer.limits``), and
    #: 3D view sessions per client address (see ``bondstudio.viewer.service``).
    max_viewer_sockets_per_client: int = 16
    max_viewer_sockets_total: int = 150
    max_viewer_sessions_per_client: int = 16
    #: Crash tests only: seconds each save holds its transaction open (see ``SQLiteStore``).
    save_pause: float = 0.0

    @property
    def store_url(self) -> str:
        """The URL of the store: ``database_url`` if given, else a SQLite file in ``data_dir``."""
        if self.database_url:
            return self.database_url
        return f"sqlite:///{(Path(self.data_dir) / 'bondstudio.sqlite').resolve()}"

    @property
    def auth_enabled(self) -> bool:
        """Whether people sign in: ``auth`` on, or ``auto`` and served beyond loopback."""
        if self.auth == "auto":
            return self.host.strip("[]").lower() not in LOOPBACK_HOSTS
        return self.auth == "on"

    def with_(self, **changes: Any) -> Settings:
        """A copy with some settings changed (``None`` values are ignored)."""
        return replace(self, **{k: v for k, v in changes.items() if v is not None})

    @classmethod
    def from_env(cls, environ: Mapping[str, str] | None = None, **overrides: Any) -> Settings:
        """Settings from ``BONDSTUDIO_*`` environment variables, then ``overrides`` on top.

        Raises ``ValueError`` naming the variable when a value cannot be read.
        """
        env = os.environ if environ is None else environ
        values: dict[str, Any] = {}
        names = {
            "DATA": ("data_dir", Path),
            "MODELS": ("models_dir", Path),
            "FRONTEND": ("frontend_dir", Path),
            "DATABASE_URL": ("database_url", str),
            "HOST": ("host", str),
            "ALLOWED_HOSTS": ("allowed_hosts", _names),
            "AUTH": ("auth", _auth_mode),
            "SECURE_COOKIES": ("secure_cookies", _flag),
            "TRUST_PROXY": ("trust_proxy", _flag),
            "SESSION_IDLE_HOURS": ("session_idle_hours", float),
            "SESSION_DAYS": ("session_days", float),
            "SESSION_RECHECK_S": ("session_recheck_s", float),
            "LOGINS_PER_MINUTE": ("logins_per_minute", int),
            "CLIENT_LOGINS_PER_MINUTE": ("client_logins_per_minute", int),
            "PORT": ("port", int),
            "WORKERS": ("workers", int),
            "VIEWER_SOCKET": ("viewer_socket", str),
            "MAX_ELEMENTS": ("max_elements", int),
            "MAX_BONDS": ("max_bonds", int),
            "MAX_DOCUMENT_BYTES": ("max_document_bytes", int),
            "MAX_DATA_VALUES": ("max_data_values", int),
            "MAX_STORE_BYTES": ("max_store_bytes", int),
            "SAVES_PER_MINUTE": ("saves_per_minute", int),
            "MAX_POINTS": ("max_points", int),
            "MAX_T_END": ("max_t_end", float),
            "TIME_BUDGET": ("time_budget", float),
            "MAX_SIMULATIONS": ("max_simulations", int),
            "ANALYSIS_BUDGET": ("analysis_budget", float),
            "ANALYSIS_CACHE_MB": ("analysis_cache_mb", float),
            "SIMULATION_MEMO_MB": ("simulation_memo_mb", float),
            "MAX_QUEUE": ("max_queue", int),
            "TRASH_DAYS": ("trash_days", float),
            "MAX_STUDIES": ("max_studies", int),
            "MAX_STUDY_RUNS": ("max_study_runs", int),
            "STUDY_WORKERS": ("study_workers", int),
            "STUDY_BUDGET": ("study_budget", float),
            "CLIENT_STUDIES": ("client_studies", int),
            "MAX_FITS": ("max_fits", int),
            "FIT_BUDGET": ("fit_budget", float),
            "DASK_SCHEDULER": ("dask_scheduler", str),
            "BROKER": ("broker_url", str),
            "WS_COMPRESSION": ("ws_compression", _flag),
            "MAX_VIEWER_SOCKETS_PER_CLIENT": ("max_viewer_sockets_per_client", int),
            "MAX_VIEWER_SOCKETS_TOTAL": ("max_viewer_sockets_total", int),
            "MAX_VIEWER_SESSIONS_PER_CLIENT": ("max_viewer_sessions_per_client", int),
            "TEST_SAVE_PAUSE": ("save_pause", float),
        }
        for suffix, (attr, kind) in names.items():
            raw = env.get(PREFIX + suffix)
            if raw is None or raw == "":
                continue
            try:
                value = kind(raw)
            except ValueError:
                what = {_flag: "flag (0 or 1)", _names: "list of host names", _auth_mode: "mode (on, off or auto)"}.get(
                    kind, getattr(kind, "__name__", "value")
                )
                raise ValueError(f"{PREFIX}{suffix}={raw!r} is not a valid {what}") from None
            if kind in (int, float) and (
                value < 0 or (value == 0 and attr not in ("save_pause", "simulation_memo_mb"))
            ):
                raise ValueError(f"{PREFIX}{suffix}={raw!r} must be positive")
            values[attr] = value
        settings = cls(**values)
        return settings.with_(**overrides)


__all__ = ["REPO_ROOT", "Settings"]
