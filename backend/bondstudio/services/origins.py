"""Which Host and Origin headers the service answers: the guard against DNS rebinding.

A browser page on ``evil.example`` can make its name resolve to 127.0.0.1 and then talk to a
BondStudio on loopback with ``Host: evil.example`` and a matching ``Origin``: a same-origin check
alone passes. So every request's Host must be one of the configured host names
(``BONDSTUDIO_ALLOWED_HOSTS``; the loopback names by default), and a WebSocket's Origin, when a
browser sends one, must name an allowed host too and match the Host it was sent to.
"""

from __future__ import annotations

from collections.abc import Iterable
from urllib.parse import urlsplit

#: The names a server on loopback is reached by.
LOOPBACK_HOSTS: tuple[str, ...] = ("127.0.0.1", "localhost", "::1")


def host_name(host_header: str) -> str:
    """The host name of a ``Host`` header or URL netloc, lower case, without port or brackets."""
    value = host_header.strip().lower()
    if value.startswith("["):  # [::1]:8000
        end = value.find("]")
        return value[1:end] if end > 0 else value
    if value.count(":") == 1:
        value = value.split(":", 1)[0]
    return value.rstrip(".")


def host_allowed(host_header: str | None, allowed: Iterable[str]) -> bool:
    """Is ``host_header`` one of the ``allowed`` names (``*`` allows every name)?"""
    if not host_header:
        return False
    names = {a.strip().lower() for a in allowed}
    if "*" in names:
        return True
    name = host_name(host_header)
    return any(name == a or (a.startswith(".") and name.endswith(a)) for a in names)


def origin_allowed(origin: str | None, host_header: str | None, allowed: Iterable[str]) -> bool:
    """May a WebSocket with this ``Origin`` (None: not a browser) sent to ``host_header`` connect?

    A browser's Origin must name the host it connects to, and that host must be allowed.
    """
    if not host_allowed(host_header, allowed):
        return False
    if origin is None:  # a script or a test client, not a page in a browser
        return True
    netloc = urlsplit(origin).netloc.lower()
    return bool(netloc) and netloc == (host_header or "").strip().lower()


__all__ = ["LOOPBACK_HOSTS", "host_allowed", "host_name", "origin_allowed"]
