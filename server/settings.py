"""Server settings, read from the environment (every one has a default).

| variable | default | meaning |
|---|---|---|
| ``MONGODB_URI`` | unset | MongoDB 4.4+ to use; unset: the embedded FerretDB is started |
| ``ANCHOR_DATABASE`` | ``anchor_space`` | database name |
| ``ANCHOR_HOST`` / ``ANCHOR_PORT`` | ``0.0.0.0`` / ``9090`` | where the server listens |
| ``ANCHOR_DB_PORT`` | ``27117`` | port of the embedded FerretDB |
| ``ANCHOR_VAR_DIR`` | ``var/`` of the checkout | generated data, database files, models |
| ``ANCHOR_SEED_ANCHORS`` | ``6830`` | anchors seeded into an empty database (0: none) |
| ``ANCHOR_SEED`` | ``0`` | random seed of that space |
| ``ANCHOR_DB_TIMEOUT`` | ``5`` | seconds, timeout of every database call |
| ``ANCHOR_HISTORY_LIMIT`` | ``64`` | volatile-history entries kept per anchor |
| ``ANCHOR_FOLLOW_POLL_MS`` | ``20`` | ms between polls for others' commits (FerretDB; 0: off) |
| ``ANCHOR_LOG_RETENTION`` | ``10`` | seconds superseded commits stay in the log |
| ``ROSBRIDGE_AUTH_TOKEN`` | unset | turns authentication on (see PROTOCOL.md) |
| ``ROSBRIDGE_ALLOWED_ORIGINS`` | unset | other sites whose pages may open the WebSocket (``*``) |
| ``ROSBRIDGE_MAX_MESSAGE_SIZE`` | ``4194304`` | bytes, largest incoming message |
| ``ANCHOR_LOG_LEVEL`` | ``info`` | debug, info, warning, error |
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass

from server.rosbridge.config import RosbridgeConfig
from server.rosbridge.origins import ANY, normalize_origin


class SettingsError(ValueError):
    """An environment variable has a value the server cannot use."""


def _int(env: Mapping[str, str], name: str, default: int) -> int:
    raw = env.get(name)
    if raw is None or raw == "":
        return default
    try:
        return int(raw)
    except ValueError as exc:
        raise SettingsError(f"{name} must be an integer, got {raw!r}") from exc


def _float(env: Mapping[str, str], name: str, default: float) -> float:
    raw = env.get(name)
    if raw is None or raw == "":
        return default
    try:
        return float(raw)
    except ValueError as exc:
        raise SettingsError(f"{name} must be a number, got {raw!r}") from exc


def _origins(raw: str) -> frozenset[str]:
    """``ROSBRIDGE_ALLOWED_ORIGINS``: comma-separated origins, normalised, or ``*``.

    Raises:
        SettingsError: an entry is not a web origin.
    """
    out = set()
    for item in (x.strip() for x in raw.split(",")):
        if not item:
            continue
        normal = ANY if item == ANY else normalize_origin(item)
        if normal is None:
            raise SettingsError(
                f"ROSBRIDGE_ALLOWED_ORIGINS: {item!r} is not an origin (scheme://host[:port])"
            )
        out.add(normal)
    return frozenset(out)


@dataclass(frozen=True, slots=True)
class Settings:
    mongodb_uri: str | None = None
    database: str = "anchor_space"
    host: str = "0.0.0.0"  # like rosbridge_server: reachable by robots on the network
    port: int = 9090
    db_port: int = 27117
    seed_anchors: int = 6830
    seed: int = 0
    db_timeout_s: float = 5.0
    history_limit: int = 64
    follow_poll_ms: float = 20.0
    log_retention_s: float = 10.0
    auth_token: str | None = None
    allowed_origins: frozenset[str] = frozenset()
    max_message_size: int = 4 * 1024 * 1024
    log_level: str = "info"

    @classmethod
    def from_env(cls, env: Mapping[str, str] | None = None) -> Settings:
        """Read the settings from ``env`` (default ``os.environ``).

        Raises:
            SettingsError: a variable has an unusable value.
        """
        env = os.environ if env is None else env
        settings = cls(
            mongodb_uri=env.get("MONGODB_URI") or None,
            database=env.get("ANCHOR_DATABASE") or "anchor_space",
            host=env.get("ANCHOR_HOST") or "0.0.0.0",
            port=_int(env, "ANCHOR_PORT", 9090),
            db_port=_int(env, "ANCHOR_DB_PORT", 27117),
            seed_anchors=_int(env, "ANCHOR_SEED_ANCHORS", 6830),
            seed=_int(env, "ANCHOR_SEED", 0),
            db_timeout_s=_float(env, "ANCHOR_DB_TIMEOUT", 5.0),
            history_limit=_int(env, "ANCHOR_HISTORY_LIMIT", 64),
            follow_poll_ms=_float(env, "ANCHOR_FOLLOW_POLL_MS", 20.0),
            log_retention_s=_float(env, "ANCHOR_LOG_RETENTION", 10.0),
            auth_token=env.get("ROSBRIDGE_AUTH_TOKEN") or None,
            allowed_origins=_origins(env.get("ROSBRIDGE_ALLOWED_ORIGINS") or ""),
            max_message_size=_int(env, "ROSBRIDGE_MAX_MESSAGE_SIZE", 4 * 1024 * 1024),
            log_level=(env.get("ANCHOR_LOG_LEVEL") or "info").lower(),
        )
        if not 0 < settings.port < 65536 or not 0 < settings.db_port < 65536:
            raise SettingsError("ANCHOR_PORT and ANCHOR_DB_PORT must be TCP ports")
        if settings.seed_anchors < 0:
            raise SettingsError("ANCHOR_SEED_ANCHORS must be >= 0")
        if not 0 <= settings.follow_poll_ms <= 60_000:
            raise SettingsError("ANCHOR_FOLLOW_POLL_MS must be between 0 and 60000")
        if not 0 <= settings.log_retention_s <= 86_400:
            raise SettingsError("ANCHOR_LOG_RETENTION must be between 0 and 86400 seconds")
        if settings.log_level not in {"debug", "info", "warning", "error"}:
            raise SettingsError("ANCHOR_LOG_LEVEL must be debug, info, warning or error")
        return settings

    def rosbridge_config(self) -> RosbridgeConfig:
        return RosbridgeConfig(
            auth_token=self.auth_token,
            max_message_size=self.max_message_size,
            allowed_origins=self.allowed_origins,
        )
