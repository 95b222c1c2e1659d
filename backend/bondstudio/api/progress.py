"""The progress stream of a background job (a study, a Monte Carlo study, a fit) over a WebSocket.

    {"type": "progress", "id": ID, "status": "running", ...}
    ...
    {"type": "finished", "id": ID, "status": "done", "result": {...}, ...}

Progress messages are coalesced (at most about 20 a second); the last message is always the
finished job with its result, and then the server closes the socket. A browser page of another
origin is refused (close code 1008), and so is an unknown id, after an ``error`` message naming it.
"""

from __future__ import annotations

from collections.abc import Callable

from fastapi import WebSocket, WebSocketDisconnect
from starlette.concurrency import run_in_threadpool

from bondstudio.api.http import same_origin
from bondstudio.services.background import FINISHED, BackgroundJob
from bondstudio.services.problems import ApiError
from bondstudio.services.running import dumps
from bondstudio.services.shared_jobs import RemoteJob


async def stream_progress(ws: WebSocket, job_id: str, find: Callable[[str], BackgroundJob | RemoteJob]) -> None:
    """Stream the job ``find(job_id)`` gives (``find`` raises a 404 ApiError for an unknown id):
    this process's, or with several workers another's (``services/shared_jobs.py``)."""
    if not same_origin(ws):
        await ws.close(code=1008, reason="cross-origin WebSocket refused")
        return
    await ws.accept()
    try:
        job = await run_in_threadpool(find, job_id)  # (another worker's: a read of the store)
    except ApiError as exc:
        await ws.send_text(
            dumps({"type": "error", "id": job_id, "detail": [p.model_dump() for p in exc.problems]}).decode()
        )
        await ws.close(code=1008)
        return
    try:
        async for snap in job.changes():
            message = "finished" if snap["status"] in FINISHED else "progress"
            await ws.send_text(dumps({"type": message, **snap}).decode())
        await ws.close()
    except WebSocketDisconnect:
        pass


__all__ = ["stream_progress"]
