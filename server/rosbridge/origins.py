"""Which web pages may open a rosbridge WebSocket: the Origin check (RFC 6455 §10.2).

A browser sends ``Origin`` with every WebSocket handshake, and lets any page open a
WebSocket to any host: without a check, a page from another site that a visitor of the
robot's network opens could drive the anchor space through the visitor's browser
(cross-site WebSocket hijacking). Clients that are not browsers (roslibpy, roslibjs under
Node, a robot's own nodes) send no ``Origin`` and are not affected.

Allowed: no ``Origin`` at all; the page's own origin (``Origin`` names the host the request
was sent to: the server's own ``/ui``); and the origins listed in the allow-list
(``ROSBRIDGE_ALLOWED_ORIGINS``: ``https://ops.example.org,http://localhost:3000``; ``*``
allows every origin, as rosbridge_server does). Pure functions, no I/O.
"""

from __future__ import annotations

from collections.abc import Collection
from urllib.parse import urlsplit

ANY = "*"


def normalize_origin(origin: str) -> str | None:
    """``scheme://host[:port]`` in lower case without a default port; ``None`` when
    ``origin`` is not a web origin (``null``, junk)."""
    try:
        parts = urlsplit(origin.strip().lower())
        port = parts.port
    except ValueError:
        return None
    if parts.scheme not in {"http", "https"} or not parts.hostname:
        return None
    default = {"http": 80, "https": 443}[parts.scheme]
    host = f"[{parts.hostname}]" if ":" in parts.hostname else parts.hostname
    return f"{parts.scheme}://{host}" + (f":{port}" if port and port != default else "")


def origin_allowed(origin: str | None, host: str | None, allowed: Collection[str]) -> bool:
    """Whether a handshake with header ``Origin: origin`` sent to ``Host: host`` may open.

    ``allowed`` holds normalised origins (:func:`normalize_origin`) or :data:`ANY`.
    """
    if origin is None:
        return True  # not a browser
    if ANY in allowed:
        return True
    normal = normalize_origin(origin)
    if normal is None:
        return False
    if normal in allowed:
        return True
    if host:  # same origin: the page was served by this server, under this host name
        return normal.split("://", 1)[1] == _host_port(host, normal.split("://", 1)[0])
    return False


def _host_port(host: str, scheme: str) -> str:
    """The ``Host`` header as an origin's authority (default port dropped)."""
    host = host.strip().lower()
    default = ":443" if scheme == "https" else ":80"
    return host[: -len(default)] if host.endswith(default) else host
