"""Running the app: ``serve()`` is what ``bondstudio serve`` calls."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from bondstudio.settings import Settings


def serve(host: str | None = None, port: int | None = None, data_dir: str | Path | None = None) -> None:
    """Serve the whole app (API, editor, library) in this process with one uvicorn worker.

    Other settings (and ``host``, ``port`` when None) come from ``BONDSTUDIO_*`` environment
    variables (see ``bondstudio.settings``). A ``host`` that is one address is added to the
    allowed host names; ``0.0.0.0`` needs ``BONDSTUDIO_ALLOWED_HOSTS`` (a notice says so).
    One worker on purpose: the 3D viewer runs its own server thread per process.
    """
    import uvicorn

    from bondstudio.api.app import create_app

    settings = Settings.from_env(host=host, port=port, data_dir=Path(data_dir) if data_dir else None)
    settings = settings.with_(allowed_hosts=served_hosts(settings))
    app = create_app(settings)
    host, port = settings.host, settings.port
    print(f"BondStudio at http://{_shown(host)}:{port}  (data: {Path(settings.data_dir).resolve()})", flush=True)
    print(hosts_notice(settings, os.environ), flush=True)
    uvicorn.run(
        app,
        host=host,
        port=port,
        workers=1,
        log_level=os.environ.get("BONDSTUDIO_LOG_LEVEL", "info"),
        ws_per_message_deflate=settings.ws_compression,
        timeout_graceful_shutdown=5,
    )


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
    a = p.parse_args()
    serve(a.host, a.port, a.data)


if __name__ == "__main__":
    main()
