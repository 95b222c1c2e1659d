"""Fixtures of the API tests: an app on a real SQLite file in a temporary data folder."""

from api_fixtures import client, models_dir, oscillator, settings  # noqa: F401  (fixtures)
