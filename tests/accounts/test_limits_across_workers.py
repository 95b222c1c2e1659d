"""The sign-in and join-code limits are one total for the whole server, whatever the number of
worker processes (``bondstudio serve --workers N``): a real server with accounts on, once with
one worker and once with two, on SQLite and on PostgreSQL. The attempts alternate between one
keep-alive connection pinned to each worker (``X-BondStudio-Worker`` names the answering
process), so with two workers each worker sees half of them; per-process buckets would let
twice the limit through."""

from __future__ import annotations

import time

import httpx
import pytest
from auth_helpers import PASSWORD, ServerProcess

WORKER = "x-bondstudio-worker"
#: Sign-in attempts per e-mail and per address a minute on these servers: few, so that none
#: comes back during a test (one is back every 30 s and 15 s; each attempt let through costs an
#: Argon2 check, 0.1-0.6 s). Every attempt spends the address's allowance, the refused ones too.
PER_EMAIL, PER_ADDRESS = 2, 4


def _pinned(url: str, workers: int) -> list[httpx.Client]:
    """One connection per worker process (one client when there is one worker)."""
    if workers == 1:
        return [httpx.Client(base_url=url, timeout=60)]
    clients: dict[str, httpx.Client] = {}
    deadline = time.monotonic() + 120  # the second worker may still be starting
    while len(clients) < workers and time.monotonic() < deadline:
        client = httpx.Client(base_url=url, timeout=60)
        worker = client.get("/api/health").headers[WORKER]
        if worker in clients:
            client.close()
            time.sleep(0.05)
        else:
            clients[worker] = client
    assert len(clients) == workers, "every connection for 2 minutes reached one worker"
    return list(clients.values())


def _attempts(clients: list[httpx.Client], path: str, bodies: list[dict]) -> list[tuple[int, str | None]]:
    """Each body posted on the next client in turn: (status, the answering worker)."""
    out = []
    for i, body in enumerate(bodies):
        r = clients[i % len(clients)].post(path, json=body)
        assert r.status_code in (401, 404, 429), r.text
        if r.status_code == 429:
            assert int(r.headers["Retry-After"]) >= 1
        out.append((r.status_code, r.headers.get(WORKER)))
    return out


@pytest.fixture(params=["sqlite", "postgres"])
def store_env(request):
    if request.param == "sqlite":
        yield {"BONDSTUDIO_DATABASE_URL": ""}
        return
    cluster = request.getfixturevalue("pg_cluster")
    urls = []

    def new() -> dict:
        urls.append(cluster.new_database())
        return {"BONDSTUDIO_DATABASE_URL": urls[-1]}

    yield new
    for url in urls:
        cluster.drop_database(url)


def _server(tmp_path_factory, store_env, workers: int) -> ServerProcess:
    env = store_env() if callable(store_env) else dict(store_env)
    folder = tmp_path_factory.mktemp(f"limits-{workers}")
    return ServerProcess(
        folder / "data",
        env={
            **env,
            "BONDSTUDIO_AUTH": "on",
            "BONDSTUDIO_WORKERS": str(workers),
            "BONDSTUDIO_VIEWER": "0",
            "BONDSTUDIO_LOGINS_PER_MINUTE": str(PER_EMAIL),
            "BONDSTUDIO_CLIENT_LOGINS_PER_MINUTE": str(PER_ADDRESS),
        },
    ).start(timeout=180)


def test_the_sign_in_and_join_code_limits_are_the_same_total_with_two_workers_as_with_one(tmp_path_factory, store_env):
    through: dict[int, dict[str, int]] = {}
    for workers in (1, 2):
        server = _server(tmp_path_factory, store_env, workers)
        try:
            clients = _pinned(server.url, workers)
            # one e-mail guessed 3 times: PER_EMAIL let through, all 3 spent from the address's allowance
            email = _attempts(clients, "/api/auth/login", [{"email": "x@example.org", "password": "wrong " * 3}] * 3)
            # then other e-mails from the same address: what is left of the address's allowance
            address = _attempts(
                clients,
                "/api/auth/login",
                [{"email": f"u{i}@example.org", "password": "wrong " * 3} for i in range(3)],
            )
            joins = _attempts(
                clients,
                "/api/classes/join",
                [{"code": "ZZZZZZZZ", "email": f"j{i}@example.org", "password": PASSWORD} for i in range(14)],
            )
            for c in clients:
                c.close()
        finally:
            server.stop()
        assert [s for s, _ in email] == [401, 401, 429]
        assert [s for s, _ in address] == [401, 429, 429]
        assert [s for s, _ in joins] == [404] * 10 + [429] * 4
        if workers == 2:  # both workers answered, the refusals included
            answered = email + address + joins
            assert len({w for _, w in answered}) == 2
            assert len({w for s, w in answered if s == 429}) == 2
            assert len({w for s, w in answered if s != 429}) == 2
        through[workers] = {
            "email": sum(s == 401 for s, _ in email),
            "address": sum(s == 401 for s, _ in email + address),  # (the refused third guess spent one)
            "joins": sum(s == 404 for s, _ in joins),
        }
    assert through[1] == through[2] == {"email": PER_EMAIL, "address": PER_ADDRESS - 1, "joins": 10}
