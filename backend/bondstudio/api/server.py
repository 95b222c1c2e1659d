"""Running the app: ``serve()`` is what ``bondstudio serve`` calls."""

from __future__ import annotations

import os
from pathlib import Path

from bondstudio.settings import Settings


def serve(host: str = "127.0.0.1", port: int = 8000, data_dir: str | Path | None = None) -> None:
    """Serve the whole app (API, editor, library) in this process with one uvicorn worker.

    Other settings come from ``BONDSTUDIO_*`` environment variables (see ``bondstudio.settings``).
    One worker on purpose: the 3D viewer runs its own server thread per process.
    """
    import uvicorn

    from bondstudio.api.app import create_app

    settings = Settings.from_env(host=host, port=port, data_dir=Path(data_dir) if data_dir else None)
    app = create_app(settings)
    print(f"BondStudio at http://{_shown(host)}:{port}  (data: {Path(settings.data_dir).resolve()})", flush=True)
    uvicorn.run(app, host=host, port=port, workers=1, log_level=os.environ.get("BONDSTUDIO_LOG_LEVEL", "info"),
                ws_per_message_deflate=settings.ws_compression, timeout_graceful_shutdown=5)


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
