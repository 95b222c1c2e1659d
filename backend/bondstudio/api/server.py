"""Running the app: ``serve()`` is what ``bondstudio serve`` calls."""

from __future__ import annotations

import contextlib
import copy
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator, Mapping
from pathlib import Path

import httpx

from bondstudio.settings import Settings


def serve(
    host: str | None = None, port: int | None = None, data_dir: str | Path | None = None, workers: int | None = None
) -> None:
    """Serve the whole app (API, editor, library) with ``workers`` uvicorn processes (default:
    ``BONDSTUDIO_WORKERS``, 1) sharing one listening socket.

    Other settings (and ``host``, ``port`` when None) come from ``BONDSTUDIO_*`` environment
    variables (see ``bondstudio.settings``). A ``host`` that is one address is added to the
    allowed host names; ``0.0.0.0`` needs ``BONDSTUDIO_ALLOWED_HOSTS`` (a notice says so).
    With several workers, what each process holds and how the others reach it is written in
    ``bondstudio.services.workers``.
    """
    import uvicorn

    settings = Settings.from_env(
        host=host, port=port, data_dir=Path(data_dir).resolve() if data_dir else None, workers=workers
    )
    if settings.workers < 1:
        raise SystemExit(f"--workers {settings.workers}: give at least 1")
    settings = settings.with_(allowed_hosts=served_hosts(settings))
    host, port = settings.host, settings.port
    print(f"BondStudio at http://{_shown(host)}:{port}  (data: {Path(settings.data_dir).resolve()})", flush=True)
    print(hosts_notice(settings, os.environ), flush=True)
    options: dict = {
        "host": host,
        "port": port,
        "log_level": log_level(),
        "log_config": log_config(),
        "ws_per_message_deflate": settings.ws_compression,
        "timeout_graceful_shutdown": 5,
    }
    if settings.workers == 1:
        from bondstudio.api.app import create_app

        uvicorn.run(create_app(settings), workers=1, **options)
        return
    # uvicorn starts each worker as a new interpreter (spawn) that builds its own app from the
    # environment: hand it the settings this command decided.
    os.environ.update(worker_environment(settings))
    _start_relay(settings)
    prepare_store(settings)
    with ViewerProcess.started(os.environ) as viewer:  # the 3D view of every worker
        if viewer is not None:
            os.environ["BONDSTUDIO_VIEWER_SOCKET"] = viewer.socket_path
        print(f"{settings.workers} worker processes", flush=True)
        uvicorn.run(
            "bondstudio.api.server:worker_app",
            factory=True,
            workers=settings.workers,
            # uvicorn kills a worker that does not answer its ping in time and starts another:
            # at its 5 s default, workers starting on a busy machine were killed over and over
            timeout_worker_healthcheck=WORKER_HEALTHCHECK,
            **options,
        )


def _start_relay(settings: Settings) -> None:
    """SQLite: the workers' broker, a relay in this process (``services/broker_relay.py``),
    named to them in ``BONDSTUDIO_BROKER``; stopped when this process exits."""
    import atexit

    from bondstudio.services.broker import relay_for_workers

    relay = relay_for_workers(settings)
    if relay is not None:
        os.environ["BONDSTUDIO_BROKER"] = relay.url
        atexit.register(relay.stop)


def worker_environment(settings: Settings) -> dict[str, str]:
    """The variables a worker process reads its settings from: what ``serve`` was told on the
    command line (host, port, data folder, workers) and the host names it decided to answer."""
    return {
        "BONDSTUDIO_HOST": settings.host,
        "BONDSTUDIO_PORT": str(settings.port),
        "BONDSTUDIO_DATA": str(Path(settings.data_dir).resolve()),
        "BONDSTUDIO_ALLOWED_HOSTS": ",".join(settings.allowed_hosts),
        "BONDSTUDIO_WORKERS": str(settings.workers),
    }


def prepare_store(settings: Settings) -> None:
    """Create or migrate the store once, before the workers start (each opens it again; that
    is safe at once too, but one process doing it first keeps their start-up quick)."""
    from bondstudio.store import open_store

    open_store(settings.store_url, max_bytes=settings.max_store_bytes).close()


class ViewerProcess:
    """The process that serves the 3D view for every worker (``api/viewer_forward.py``): the
    app with its viser server, on a Unix socket in a folder of its own (mode 0700). Started
    again when it dies while the workers run (its sessions are lost then: the editor posts its
    next result anew)."""

    def __init__(self, environ: Mapping[str, str]):
        self.folder = tempfile.mkdtemp(prefix="bondstudio-viewer-")
        self.socket_path = str(Path(self.folder) / "viewer.sock")
        self.env = {k: v for k, v in environ.items() if k != "BONDSTUDIO_VIEWER_SOCKET"}
        self.proc: subprocess.Popen | None = None
        self._stopping = threading.Event()
        self._watch: threading.Thread | None = None

    @classmethod
    @contextlib.contextmanager
    def started(cls, environ: Mapping[str, str]) -> Iterator[ViewerProcess | None]:
        """The viewer process while the block runs; None when the 3D view is off."""
        if environ.get("BONDSTUDIO_VIEWER", "1").strip().lower() in ("0", "off", "false", "no"):
            yield None
            return
        viewer = cls(environ)
        try:
            viewer.start()
            viewer._watch = threading.Thread(target=viewer._keep_running, name="viewer-process", daemon=True)
            viewer._watch.start()
            yield viewer
        finally:
            viewer.stop()

    def start(self, timeout: float = 60.0) -> None:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(self.socket_path)
        cmd = [sys.executable, "-m", "bondstudio.api.server", "--viewer-socket", self.socket_path]
        # a session of its own: a Ctrl-C of the terminal stops the workers, and this process after them
        self.proc = subprocess.Popen(cmd, env=self.env, start_new_session=True)
        deadline = time.monotonic() + timeout
        with httpx.Client(transport=httpx.HTTPTransport(uds=self.socket_path), timeout=2) as client:
            while time.monotonic() < deadline:
                if self.proc.poll() is not None:
                    raise SystemExit(f"the 3D view's process exited with {self.proc.returncode}")
                try:
                    client.get("http://viewer/api/health")  # any answer (its Host is no allowed name: 400)
                    return
                except httpx.HTTPError:
                    pass
                time.sleep(0.1)
        self.proc.kill()
        raise SystemExit(f"the 3D view's process did not start in {timeout:g} s")

    def _keep_running(self) -> None:
        while not self._stopping.is_set():
            proc = self.proc
            if proc is not None and proc.poll() is not None and not self._stopping.is_set():
                print(f"the 3D view's process exited ({proc.returncode}); starting it again", flush=True)
                try:
                    self.start()
                except SystemExit as exc:
                    print(exc, flush=True)
            self._stopping.wait(1.0)

    def stop(self) -> None:
        self._stopping.set()
        proc = self.proc
        if proc is not None and proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(5)
        shutil.rmtree(self.folder, ignore_errors=True)


def serve_viewer(socket_path: str) -> None:
    """The viewer process's server (``ViewerProcess``): the app, its 3D view, on ``socket_path``.
    Ends when the process that started it is gone (killed with no chance to stop it)."""
    import uvicorn

    from bondstudio.api.app import create_app

    parent = os.getppid()

    def orphaned() -> None:
        while os.getppid() == parent:
            time.sleep(1.0)
        os.kill(os.getpid(), signal.SIGTERM)

    threading.Thread(target=orphaned, name="parent-watch", daemon=True).start()
    settings = Settings.from_env()
    uvicorn.run(
        create_app(settings, viewer_process=True),
        uds=socket_path,
        log_level=log_level(),
        log_config=log_config(),
        timeout_graceful_shutdown=5,
    )


def log_level() -> str:
    """The level of the server's log (``BONDSTUDIO_LOG_LEVEL``: debug, info, warning, error)."""
    return os.environ.get("BONDSTUDIO_LOG_LEVEL", "info").strip().lower() or "info"


def log_config() -> dict:
    """uvicorn's logging set-up with the app's own loggers (``bondstudio.*``: sign-ins, workers,
    studies, the 3D view) written beside uvicorn's, each line naming its logger. Without it only
    their warnings reached stderr (Python's last-resort handler): an "info" sign-in line was lost.
    Every worker applies it as it starts (uvicorn hands it to each)."""
    from uvicorn.config import LOGGING_CONFIG

    config = copy.deepcopy(LOGGING_CONFIG)
    config["formatters"]["bondstudio"] = {
        "()": "uvicorn.logging.DefaultFormatter",
        "fmt": "%(levelprefix)s %(name)s: %(message)s",
    }
    config["handlers"]["bondstudio"] = {
        "formatter": "bondstudio",
        "class": "logging.StreamHandler",
        "stream": "ext://sys.stderr",
    }
    config["loggers"]["bondstudio"] = {"handlers": ["bondstudio"], "level": log_level().upper(), "propagate": False}
    return config


def worker_app():
    """One worker's app, for uvicorn's ``factory=True``: the settings from the environment."""
    from bondstudio.api.app import create_app

    return create_app(Settings.from_env())


#: Seconds a worker has to answer uvicorn's health check (and to start) before it is replaced.
WORKER_HEALTHCHECK = 60


#: Bind addresses that mean "every interface": the names it is reached by are not known here.
ANY_ADDRESS = ("0.0.0.0", "::", "")


def served_hosts(settings: Settings) -> tuple[str, ...]:
    """The host names to answer: ``BONDSTUDIO_ALLOWED_HOSTS`` (the loopback names by default),
    plus the address ``--host`` binds when it is one address (a LAN address is reached by it)."""
    from bondstudio.services.origins import host_name

    allowed = settings.allowed_hosts
    if settings.host in ANY_ADDRESS:
        return allowed
    name = host_name(settings.host)
    return allowed if name in allowed else (*allowed, name)


def hosts_notice(settings: Settings, environ: Mapping[str, str]) -> str:
    """One line for the console: which host names are answered, and how to add one."""
    names = ", ".join(settings.allowed_hosts)
    if settings.host in ANY_ADDRESS and not environ.get("BONDSTUDIO_ALLOWED_HOSTS"):
        return (
            f"Listening on every interface, but answering only the host names {names}: to reach it "
            "from other machines set BONDSTUDIO_ALLOWED_HOSTS to the names or addresses they use "
            "(e.g. BONDSTUDIO_ALLOWED_HOSTS=bondstudio.lan,192.168.1.20); any other Host gets a 400."
        )
    return f"Answering the host names: {names} (BONDSTUDIO_ALLOWED_HOSTS adds more)."


def _shown(host: str) -> str:
    return "127.0.0.1" if host in ("0.0.0.0", "") else f"[{host}]" if ":" in host else host


def main() -> None:  # ``python -m bondstudio.api.server``, usable before the CLI exists
    import argparse

    p = argparse.ArgumentParser(description="Serve BondStudio")
    p.add_argument("--host", default=os.environ.get("BONDSTUDIO_HOST", "127.0.0.1"))
    p.add_argument("--port", type=int, default=int(os.environ.get("BONDSTUDIO_PORT", "8000")))
    p.add_argument("--data", default=None)
    p.add_argument("--workers", type=int, default=None)
    p.add_argument("--viewer-socket", default=None, help="(internal) serve the 3D view of several workers here")
    a = p.parse_args()
    if a.viewer_socket:
        serve_viewer(a.viewer_socket)
        return
    serve(a.host, a.port, a.data, a.workers)


if __name__ == "__main__":
    main()
