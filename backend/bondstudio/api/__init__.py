"""The web service: FastAPI app (``create_app``) and its runner (``serve``)."""

from bondstudio.api.app import create_app
from bondstudio.api.server import serve

__all__ = ["create_app", "serve"]
