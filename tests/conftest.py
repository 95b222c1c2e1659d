"""Fixtures shared by every test folder: ``store_url`` names a new empty store of each kind in turn, SQLite
(a file in the test's folder) and PostgreSQL (a database of a server this test session starts
from the system's binaries; see ``pg_cluster.py``)."""

from __future__ import annotations

import os
import sys
import warnings

# the native right-hand side (bondstudio.pipeline.native) off: every test runs the Python code,
# deterministically, with no compile in the background; tests/engine/test_native.py turns it on
# and compares the two
os.environ.setdefault("BONDSTUDIO_NATIVE_RHS", "0")

import pytest
from pg_cluster import Cluster, find_bin_dir

NO_POSTGRES = (
    "PostgreSQL store tests SKIPPED: no initdb/pg_ctl found (/usr/lib/postgresql/*/bin or PATH) "
    "-- install Debian's postgresql package (make test does: apt-get install postgresql)"
)


@pytest.fixture(scope="session")
def pg_cluster():
    """One PostgreSQL server for the session, stopped (and its folder removed) at the end."""
    bin_dir = find_bin_dir()
    if bin_dir is None:
        reason = NO_POSTGRES
    else:
        try:
            cluster = Cluster(bin_dir)
        except RuntimeError as exc:  # root without a postgres user, or without runuser
            reason = f"PostgreSQL store tests SKIPPED: {exc}"
        else:
            cluster.start()  # binaries that are there but do not start a server: an error, not a skip
            yield cluster
            cluster.stop()
            return
    print(f"\n\n*** {reason} ***\n", file=sys.__stderr__, flush=True)
    warnings.warn(reason, stacklevel=1)
    pytest.skip(reason)


@pytest.fixture
def postgres_url(pg_cluster):
    """The URL of a new empty database, dropped after the test."""
    url = pg_cluster.new_database()
    yield url
    pg_cluster.drop_database(url)


@pytest.fixture(params=["sqlite", "postgres"])
def store_url(request, tmp_path):
    """A new empty store's URL: a SQLite file, then a PostgreSQL database."""
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path}/data/store.sqlite"
    else:
        yield request.getfixturevalue("postgres_url")
