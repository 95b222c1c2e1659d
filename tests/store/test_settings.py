"""Settings from environment variables."""

from pathlib import Path

import pytest

from bondstudio.settings import REPO_ROOT, Settings


def test_defaults_point_into_the_checkout():
    s = Settings.from_env({})
    assert s.models_dir == REPO_ROOT / "models"
    assert s.data_dir == REPO_ROOT / "data"
    assert s.host == "127.0.0.1"
    assert s.store_url == f"sqlite:///{REPO_ROOT / 'data' / 'bondstudio.sqlite'}"


def test_environment_overrides(tmp_path):
    s = Settings.from_env(
        {
            "BONDSTUDIO_DATA": str(tmp_path),
            "BONDSTUDIO_MODELS": "/m",
            "BONDSTUDIO_MAX_POINTS": "7",
            "BONDSTUDIO_TIME_BUDGET": "0.5",
            "BONDSTUDIO_PORT": "9000",
            "BONDSTUDIO_SESSION_RECHECK_S": "2.5",
        }
    )
    assert s.data_dir == tmp_path and s.models_dir == Path("/m")
    assert (s.max_points, s.time_budget, s.port, s.session_recheck_s) == (7, 0.5, 9000, 2.5)
    assert s.store_url == f"sqlite:///{tmp_path / 'bondstudio.sqlite'}"
    assert Settings.from_env({"BONDSTUDIO_DATABASE_URL": "sqlite:////x.db"}).store_url == "sqlite:////x.db"


def test_overrides_win_and_none_is_ignored(tmp_path):
    s = Settings.from_env({"BONDSTUDIO_DATA": "/a"}, data_dir=tmp_path, port=None)
    assert s.data_dir == tmp_path and s.port == 8000


@pytest.mark.parametrize("raw,expected", [("1", True), ("On", True), ("yes", True), ("0", False), ("false", False)])
def test_flags_read_the_usual_spellings(raw, expected):
    assert Settings.from_env({"BONDSTUDIO_WS_COMPRESSION": raw}).ws_compression is expected
    assert Settings.from_env({}).ws_compression is False


@pytest.mark.parametrize(
    "var,value",
    [("BONDSTUDIO_MAX_POINTS", "many"), ("BONDSTUDIO_TIME_BUDGET", "-1"), ("BONDSTUDIO_WS_COMPRESSION", "maybe")],
)
def test_bad_values_name_the_variable(var, value):
    with pytest.raises(ValueError, match=var):
        Settings.from_env({var: value})
