"""Server settings from the environment: defaults, values, and refusals that name the variable."""

from __future__ import annotations

import pytest

from server.settings import Settings, SettingsError


def test_defaults() -> None:
    settings = Settings.from_env({})
    assert (settings.port, settings.follow_poll_ms, settings.log_retention_s) == (9090, 20.0, 10.0)


@pytest.mark.parametrize(
    ("env", "field", "value"),
    [
        ({"ANCHOR_FOLLOW_POLL_MS": "5"}, "follow_poll_ms", 5.0),
        ({"ANCHOR_FOLLOW_POLL_MS": "0"}, "follow_poll_ms", 0.0),
        ({"ANCHOR_LOG_RETENTION": "120"}, "log_retention_s", 120.0),
        ({"ANCHOR_HISTORY_LIMIT": "8"}, "history_limit", 8),
        ({"ANCHOR_PORT": ""}, "port", 9090),
    ],
)
def test_a_variable_sets_its_field(env: dict[str, str], field: str, value: object) -> None:
    assert getattr(Settings.from_env(env), field) == value


@pytest.mark.parametrize(
    ("env", "message"),
    [
        ({"ANCHOR_FOLLOW_POLL_MS": "fast"}, "ANCHOR_FOLLOW_POLL_MS must be a number"),
        ({"ANCHOR_FOLLOW_POLL_MS": "-1"}, "ANCHOR_FOLLOW_POLL_MS must be between 0 and 60000"),
        ({"ANCHOR_FOLLOW_POLL_MS": "nan"}, "ANCHOR_FOLLOW_POLL_MS must be between"),
        ({"ANCHOR_LOG_RETENTION": "1e9"}, "ANCHOR_LOG_RETENTION must be between 0 and 86400"),
        ({"ANCHOR_PORT": "70000"}, "ANCHOR_PORT and ANCHOR_DB_PORT must be TCP ports"),
        ({"ANCHOR_SEED_ANCHORS": "-3"}, "ANCHOR_SEED_ANCHORS must be >= 0"),
        ({"ANCHOR_LOG_LEVEL": "loud"}, "ANCHOR_LOG_LEVEL must be"),
    ],
)
def test_an_unusable_value_is_refused_by_name(env: dict[str, str], message: str) -> None:
    with pytest.raises(SettingsError, match=message):
        Settings.from_env(env)


@pytest.mark.parametrize(
    ("raw", "expected"),
    [
        ("", frozenset()),
        ("https://Ops.Example.org, http://localhost:3000", frozenset({"https://ops.example.org", "http://localhost:3000"})),
        ("*", frozenset({"*"})),
    ],
)  # fmt: skip
def test_allowed_origins_are_read_and_normalised(raw: str, expected: frozenset[str]) -> None:
    settings = Settings.from_env({"ROSBRIDGE_ALLOWED_ORIGINS": raw})
    assert settings.rosbridge_config().allowed_origins == expected


def test_a_bad_allowed_origin_is_refused() -> None:
    with pytest.raises(SettingsError, match="ROSBRIDGE_ALLOWED_ORIGINS"):
        Settings.from_env({"ROSBRIDGE_ALLOWED_ORIGINS": "evil"})
