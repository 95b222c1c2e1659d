"""Signing in against a real server with accounts on (``BONDSTUDIO_AUTH=on``), its accounts
made with ``bondstudio users add``: the cookies' flags, a wrong login that does not say which
part was wrong, the rate limits, sign-out, revoked sessions and disabled accounts, the admin
routes; and with accounts off nothing asks for a cookie."""

from __future__ import annotations

import httpx
import pytest
from auth_helpers import PASSWORD, Browser, ServerProcess, auth_server, cli_users
from fastapi.testclient import TestClient

from bondstudio.accounts.users import create_user
from bondstudio.api import create_app
from bondstudio.settings import Settings

ADMIN, TEACHER, STUDENT = "admin@example.org", "Teacher@Example.org", "student@example.org"


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("auth")
    for email, role in [(ADMIN, "admin"), (TEACHER, "teacher"), (STUDENT, "student")]:
        done = cli_users(tmp / "data", "add", "--role", role, "--name", role.title(), email, password=PASSWORD)
        assert done.returncode == 0, done.stderr
        assert f"added {role} {email.lower()}" in done.stdout
    listed = cli_users(tmp / "data", "list")
    assert listed.returncode == 0 and listed.stdout.count("\tactive") == 3
    with auth_server(tmp, BONDSTUDIO_LOGINS_PER_MINUTE="4") as s:
        s.tmp = tmp
        yield s


@pytest.fixture
def browser(server):
    b = Browser(server.url)
    yield b
    b.close()


def set_cookies(response: httpx.Response) -> dict[str, str]:
    return {c.split("=", 1)[0]: c for c in response.headers.get_list("set-cookie")}


def test_the_cli_made_accounts_sign_in(server, browser):
    me = browser.http.get("/api/auth/me").json()
    assert me == {"auth": True, "user": None, "csrf": None}
    r = browser.login("TEACHER@example.org")  # any case
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["user"]["email"] == "teacher@example.org" and body["user"]["role"] == "teacher"
    assert body["user"]["name"] == "Teacher"
    cookies = set_cookies(r)
    session, csrf = cookies["bondstudio_session"], cookies["bondstudio_csrf"]
    for c in (session, csrf):
        assert "SameSite=lax" in c and "Path=/" in c and "Secure" not in c  # http on loopback
    assert "HttpOnly" in session and "HttpOnly" not in csrf
    assert body["csrf"] == browser.csrf
    me = browser.http.get("/api/auth/me").json()
    assert me["user"] == body["user"] and me["csrf"] == body["csrf"]
    assert browser.http.get("/api/elements").status_code == 200


def test_a_wrong_login_does_not_say_which_part_is_wrong(server, browser):
    wrong_password = browser.login(STUDENT, PASSWORD + "!")
    unknown = browser.login("nobody@example.org", PASSWORD)
    assert wrong_password.status_code == unknown.status_code == 401
    assert wrong_password.json() == unknown.json()
    assert wrong_password.json()["detail"][0]["code"] == "wrong-login"
    assert "bondstudio_session" not in set_cookies(wrong_password)
    log = server.read_log()
    assert "failed sign-in for 'student@example.org'" in log
    assert PASSWORD + "!" not in log and PASSWORD not in log


def test_too_many_logins_for_one_email(server, browser):
    for _ in range(4):
        assert browser.login("guess@example.org", "wrong password 1").status_code == 401
    r = browser.login("guess@example.org", "wrong password 1")
    assert r.status_code == 429
    assert r.json()["detail"][0]["code"] == "too-many-logins"
    assert int(r.headers["Retry-After"]) >= 1
    assert browser.login(STUDENT).status_code == 200  # another e-mail is not held up


def test_too_many_logins_from_one_address(tmp_path):
    settings = Settings(
        data_dir=tmp_path,
        frontend_dir=tmp_path / "none",
        auth="on",
        client_logins_per_minute=2,
        allowed_hosts=("testserver",),
    )
    app = create_app(settings)
    with TestClient(app) as client:
        create_user(app.state.services.store.tables, "a@example.org", "", PASSWORD, "student")
        for email in ("a@example.org", "b@example.org"):
            assert client.post("/api/auth/login", json={"email": email, "password": "x" * 12}).status_code == 401
        r = client.post("/api/auth/login", json={"email": "a@example.org", "password": PASSWORD})
        assert r.status_code == 429 and r.json()["detail"][0]["code"] == "too-many-logins"
        assert "address" in r.json()["detail"][0]["message"]


def test_sign_out_and_revoked_sessions_stop_working(server):
    laptop, phone = Browser(server.url), Browser(server.url)
    try:
        assert laptop.login(STUDENT).status_code == 200
        assert phone.login(STUDENT).status_code == 200
        mine = laptop.http.get("/api/auth/sessions").json()
        assert len(mine) >= 2 and sum(s["current"] for s in mine) == 1
        phone_id = next(s["id"] for s in phone.http.get("/api/auth/sessions").json() if s["current"])
        # revoking needs the CSRF token too
        assert laptop.http.delete(f"/api/auth/sessions/{phone_id}").status_code == 403
        assert laptop.send("DELETE", f"/api/auth/sessions/{phone_id}").status_code == 204
        r = phone.http.get("/api/elements")
        assert r.status_code == 401 and r.json()["detail"][0]["code"] == "not-signed-in"
        assert phone.http.get("/api/auth/me").json()["user"] is None
        # another user's session is not found
        other = Browser(server.url)
        assert other.login(TEACHER).status_code == 200
        laptop_id = next(s["id"] for s in laptop.http.get("/api/auth/sessions").json() if s["current"])
        assert other.send("DELETE", f"/api/auth/sessions/{laptop_id}").status_code == 404
        other.close()
        token = laptop.http.cookies.get("bondstudio_session")
        assert laptop.send("POST", "/api/auth/logout").status_code == 204
        assert laptop.http.cookies.get("bondstudio_session") is None  # the cookie removed
        # the old token, replayed, is dead
        replay = httpx.get(server.url + "/api/elements", cookies={"bondstudio_session": token})
        assert replay.status_code == 401
    finally:
        laptop.close()
        phone.close()


def test_admin_routes(server):
    admin, teacher = Browser(server.url), Browser(server.url)
    try:
        assert admin.login(ADMIN).status_code == 200
        assert teacher.login(TEACHER).status_code == 200
        r = teacher.send("GET", "/api/users")
        assert r.status_code == 403 and r.json()["detail"][0]["code"] == "admins-only"
        assert (
            teacher.send("POST", "/api/users", json={"email": "x@example.org", "password": PASSWORD}).status_code == 403
        )
        made = admin.send(
            "POST", "/api/users", json={"email": "New@Example.org", "name": "<b>New</b>", "password": PASSWORD}
        )
        assert made.status_code == 201, made.text
        new = made.json()
        assert new["email"] == "new@example.org" and new["role"] == "student" and new["name"] == "<b>New</b>"
        dup = admin.send("POST", "/api/users", json={"email": "new@example.org", "password": PASSWORD})
        assert dup.status_code == 409 and dup.json()["detail"][0]["code"] == "email-taken"
        short = admin.send("POST", "/api/users", json={"email": "s@example.org", "password": "short"})
        assert short.status_code == 422 and short.json()["detail"][0]["field"] == "password"
        assert "new@example.org" in [u["email"] for u in admin.send("GET", "/api/users").json()]
        newbie = Browser(server.url)
        assert newbie.login("new@example.org").status_code == 200
        patched = admin.send("PATCH", f"/api/users/{new['id']}", json={"role": "teacher"})
        assert patched.json()["role"] == "teacher"
        assert newbie.http.get("/api/auth/me").json()["user"]["role"] == "teacher"  # read per request
        off = admin.send("PATCH", f"/api/users/{new['id']}", json={"disabled": True})
        assert off.status_code == 200 and off.json()["disabled_at"]
        assert newbie.http.get("/api/elements").status_code == 401  # its session ended
        assert newbie.login("new@example.org").status_code == 401  # and it cannot sign in
        assert admin.send("PATCH", f"/api/users/{new['id']}", json={"disabled": False}).json()["disabled_at"] is None
        assert newbie.login("new@example.org").status_code == 200
        newbie.close()
        admin_id = admin.http.get("/api/auth/me").json()["user"]["id"]
        own = admin.send("PATCH", f"/api/users/{admin_id}", json={"disabled": True})
        assert own.status_code == 409 and own.json()["detail"][0]["code"] == "own-account"
        assert admin.send("PATCH", "/api/users/u_nobody", json={"role": "student"}).status_code == 404
    finally:
        admin.close()
        teacher.close()


def test_cli_passwd_revoke_disable(server):
    b = Browser(server.url)
    try:
        cli_users(server.tmp / "data", "add", "cli@example.org", password=PASSWORD)
        assert b.login("cli@example.org").status_code == 200
        done = cli_users(server.tmp / "data", "revoke", "CLI@example.org")
        assert done.returncode == 0 and "1 session(s)" in done.stdout
        assert b.http.get("/api/elements").status_code == 401
        done = cli_users(server.tmp / "data", "passwd", "cli@example.org", password="a new long password")
        assert done.returncode == 0
        assert b.login("cli@example.org").status_code == 401
        assert b.login("cli@example.org", "a new long password").status_code == 200
        assert cli_users(server.tmp / "data", "disable", "cli@example.org").returncode == 0
        assert b.http.get("/api/elements").status_code == 401
        bad = cli_users(server.tmp / "data", "add", "short@example.org", password="short")
        assert bad.returncode == 2 and "at least 10 characters" in bad.stderr
        bad = cli_users(server.tmp / "data", "revoke", "nobody@example.org")
        assert bad.returncode == 2 and "no account" in bad.stderr
    finally:
        b.close()


def test_secure_cookies_behind_a_tls_proxy(tmp_path):
    def login_cookie(name: str, **settings) -> str:
        data = tmp_path / name
        app = create_app(
            Settings(data_dir=data, frontend_dir=data / "none", auth="on", allowed_hosts=("testserver",), **settings)
        )
        with TestClient(app) as client:
            create_user(app.state.services.store.tables, "p@example.org", "", PASSWORD, "student")
            r = client.post(
                "/api/auth/login",
                json={"email": "p@example.org", "password": PASSWORD},
                headers={"X-Forwarded-Proto": "https", "X-Forwarded-For": "198.51.100.1, 203.0.113.9"},
            )
            assert r.status_code == 200
            cookie = set_cookies(r)["bondstudio_session"]
            token = cookie.split(";")[0].split("=", 1)[1]  # (a Secure cookie is not sent back over http)
            sessions = client.get("/api/auth/sessions", headers={"Cookie": f"bondstudio_session={token}"}).json()
            return cookie + " from " + sessions[0]["address"]

    plain = login_cookie("plain")
    assert "Secure" not in plain and "203.0.113.9" not in plain  # the headers are not believed
    proxied = login_cookie("proxied", trust_proxy=True)
    assert "Secure" in proxied and proxied.endswith("from 203.0.113.9")  # the entry the proxy added
    forced = login_cookie("forced", secure_cookies=True)
    assert "Secure" in forced and "203.0.113.9" not in forced


def test_accounts_off_needs_no_cookie(tmp_path):
    with ServerProcess(tmp_path / "data") as server:  # 127.0.0.1, BONDSTUDIO_AUTH unset: off
        me = httpx.get(server.url + "/api/auth/me").json()
        assert me["auth"] is False and me["csrf"] is None and me["user"]["id"] == "local"
        doc = {"format": "bondstudio-model", "version": 1, "name": "m", "elements": [], "bonds": []}
        r = httpx.post(server.url + "/api/models", json={"model": doc})  # no cookie, no CSRF header
        assert r.status_code == 201, r.text
        assert httpx.get(server.url + "/api/models").status_code == 200
        assert httpx.get(server.url + "/api/auth/sessions").json() == []
        r = httpx.post(server.url + "/api/auth/login", json={"email": "a@example.org", "password": PASSWORD})
        assert r.status_code == 400 and r.json()["detail"][0]["code"] == "accounts-off"


def test_no_sign_in_from_another_sites_form(server):
    # A page of another site can post a form (text/plain, urlencoded, multipart) without asking,
    # never a JSON body: the login reads JSON only, so no site can sign a browser in to its account.
    body = '{"email": "student@example.org", "password": "correct horse battery"}'
    for kind in ("text/plain", "application/x-www-form-urlencoded", "multipart/form-data; boundary=x"):
        r = httpx.post(server.url + "/api/auth/login", content=body, headers={"Content-Type": kind})
        assert r.status_code == 422, (kind, r.text)
        assert "bondstudio_session" not in set_cookies(r)
