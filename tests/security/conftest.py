"""Fixtures of the security tests: the app on a real SQLite file, as the API tests have it.

These tests play a hostile or careless user: script in every text field, documents that expand
without end, numbers past float range, sockets left open. Each asserts the clean answer (escaped
text, a 4xx naming the field, a refusal over a cap) that keeps a shared server safe.
"""

from __future__ import annotations

import sys
from pathlib import Path

API_TESTS = Path(__file__).resolve().parents[1] / "api"
if str(API_TESTS) not in sys.path:  # the API tests' helpers and fixtures
    sys.path.insert(0, str(API_TESTS))

from api_fixtures import client, models_dir, oscillator, settings  # noqa: E402, F401  (fixtures)
