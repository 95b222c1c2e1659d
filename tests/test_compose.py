"""docker-compose.yml and the Dockerfile: the app (several workers), PostgreSQL, a Dask scheduler
and its workers; the image built in two stages. Docker is not installed here, so
``test_the_stack_runs_as_processes`` runs the same topology as processes, from the file's own
commands and environment: a real PostgreSQL (conftest's ``pg_cluster``), the scheduler and
workers by the installed ``dask`` CLI, the app by the Dockerfile's command."""

from __future__ import annotations

import json
import os
import re
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path
from urllib.parse import urlsplit

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def compose() -> dict:
    return yaml.safe_load((ROOT / "docker-compose.yml").read_text())


#: The stack: the app, its database, a Dask scheduler and its workers.
SERVICES = {"bondstudio", "postgres", "dask-scheduler", "dask-worker"}


def test_the_stack_is_the_app_postgresql_and_a_dask_cluster(compose):
    services = compose["services"]
    assert set(services) == SERVICES
    # the app and the Dask processes run one image, built from the Dockerfile, never pulled
    for name in ("bondstudio", "dask-scheduler", "dask-worker"):
        service = services[name]
        assert service["image"] == "bondstudio:latest" and service["pull_policy"] == "build"
        build = service["build"]
        assert build["context"] == "."
        assert (ROOT / build["context"] / build["dockerfile"]).is_file()
    assert services["postgres"]["image"].startswith("postgres:")
    assert services["dask-worker"]["deploy"]["replicas"] == 2


def test_only_the_app_is_published_and_on_loopback(compose):
    services = compose["services"]
    assert services["bondstudio"]["ports"] == ["127.0.0.1:8000:8000"]
    assert [n for n, s in services.items() if "ports" in s] == ["bondstudio"]


def test_data_and_database_are_named_volumes(compose):
    app, db = compose["services"]["bondstudio"], compose["services"]["postgres"]
    assert "bondstudio-data:/data" in app["volumes"] and app["environment"]["BONDSTUDIO_DATA"] == "/data"
    assert "bondstudio-db:/var/lib/postgresql/data" in db["volumes"]
    assert {"bondstudio-data", "bondstudio-db"} <= set(compose["volumes"])


def test_the_app_names_the_stacks_database_and_scheduler_and_waits_for_a_healthy_database(compose):
    services = compose["services"]
    app, db = services["bondstudio"], services["postgres"]
    env = app["environment"]
    assert int(env["BONDSTUDIO_WORKERS"]) >= 2
    url = urlsplit(env["BONDSTUDIO_DATABASE_URL"])
    assert url.scheme == "postgresql" and url.hostname == "postgres" and url.port == 5432
    assert url.username == db["environment"]["POSTGRES_USER"] and url.path == "/" + db["environment"]["POSTGRES_DB"]
    assert url.password == db["environment"]["POSTGRES_PASSWORD"]  # the same ${...} text, filled in alike
    check = db["healthcheck"]["test"]
    assert check[:2] == ["CMD", "pg_isready"] and check[check.index("-d") + 1] == db["environment"]["POSTGRES_DB"]
    assert app["depends_on"]["postgres"]["condition"] == "service_healthy"
    scheduler = services["dask-scheduler"]["command"]
    port = scheduler[scheduler.index("--port") + 1]
    assert env["BONDSTUDIO_DASK_SCHEDULER"] == f"tcp://dask-scheduler:{port}"
    assert f"tcp://dask-scheduler:{port}" in services["dask-worker"]["command"]
    # the image's health check asks the app's port: the Dask containers turn it off
    assert services["dask-scheduler"]["healthcheck"] == services["dask-worker"]["healthcheck"] == {"disable": True}


def test_dockerfile_builds_the_editor_with_node_and_serves_with_python():
    text = (ROOT / "Dockerfile").read_text()
    stages = re.findall(r"^FROM\s+(\S+)(?:\s+AS\s+(\S+))?", text, flags=re.M | re.I)
    assert [s[1] for s in stages] == ["frontend", "server"]
    assert stages[0][0].startswith("node:20") and stages[1][0].startswith("python:3.11")
    assert "COPY --from=frontend /src/frontend/dist/" in text
    assert "BONDSTUDIO_DATA=/data" in text and 'VOLUME ["/data"]' in text
    assert "EXPOSE 8000" in text
    cmd = re.search(r"^CMD (.+)$", text, flags=re.M).group(1)
    assert '"bondstudio", "serve"' in cmd and '"--data", "/data"' in cmd
    # everything the image copies is in the build context and not ignored
    ignored = (ROOT / ".dockerignore").read_text().split()
    for src in re.findall(r"^COPY (?!--from)(\S+)", text, flags=re.M):
        assert (ROOT / src).exists() or src.rstrip("/") == "frontend", src
        assert src.rstrip("/") not in ignored


def _compose_command() -> list[str] | None:
    """``docker compose`` (the plugin) or the standalone ``docker-compose``, whichever is here."""
    if shutil.which("docker") and subprocess.run(["docker", "compose", "version"], capture_output=True).returncode == 0:
        return ["docker", "compose"]
    if shutil.which("docker-compose"):
        return ["docker-compose"]
    return None


@pytest.mark.skipif(_compose_command() is None, reason="neither docker compose nor docker-compose is installed")
def test_docker_compose_config_accepts_the_file():
    out = subprocess.run(
        [*_compose_command(), "-f", str(ROOT / "docker-compose.yml"), "config", "--quiet"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert out.returncode == 0, out.stderr


def test_the_images_install_step_gives_a_package_that_serves_the_app(tmp_path):
    """What the Python stage does, without Docker (no engine runs here): build and install the
    package (not editable), then serve from another folder with the image's environment."""
    import os
    import socket
    import sys
    import time

    import httpx

    wheels, target, source = tmp_path / "wheels", tmp_path / "site", tmp_path / "backend"
    # a copy, as the image has it: building in place would leave build/ in the checkout
    shutil.copytree(ROOT / "backend", source, ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    out = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), str(source)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    (wheel,) = wheels.glob("bondstudio-*.whl")
    out = subprocess.run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target), str(wheel)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = {
        **os.environ,
        "PYTHONPATH": str(target),
        "BONDSTUDIO_DATA": str(tmp_path / "data"),
        "BONDSTUDIO_MODELS": str(ROOT / "models"),
        "BONDSTUDIO_FRONTEND": str(tmp_path / "dist"),
        "BONDSTUDIO_LOG_LEVEL": "warning",
        "BONDSTUDIO_VIEWER": "0",
    }
    code = (
        "import sys, bondstudio; assert bondstudio.__file__.startswith(sys.argv[1]), bondstudio.__file__; "
        "from bondstudio.cli.main import main; sys.argv = ['bondstudio', 'serve', '--port', sys.argv[2]]; main()"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code, str(target), str(port)],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        url = f"http://127.0.0.1:{port}"
        for _ in range(600):
            if proc.poll() is not None:
                break
            try:
                if httpx.get(url + "/api/health", timeout=1).status_code == 200:
                    break
            except httpx.HTTPError:
                time.sleep(0.05)
        assert proc.poll() is None, proc.communicate()[0]
        health = httpx.get(url + "/api/health").json()
        assert health["ok"] and health["library"] >= 1
        r = httpx.post(
            url + "/api/simulate",
            json={"model": httpx.get(url + "/api/library/string_tube_unlike").json(), "points": 11},
            timeout=60,
        )
        assert r.status_code == 200, r.text
        assert (tmp_path / "data" / "bondstudio.sqlite").exists()
    finally:
        proc.terminate()
        proc.communicate(timeout=10)


# -- the stack as processes ---------------------------------------------------------------------

#: Seconds the stack may take to come up, and a study to finish (budgets, not measured speeds).
BUDGET = 180
WORKER = "x-bondstudio-worker"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for_port(port: int, proc: subprocess.Popen, log: Path) -> None:
    deadline = time.monotonic() + BUDGET
    while time.monotonic() < deadline:
        assert proc.poll() is None, log.read_text()[-3000:]
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.1)
    raise AssertionError(f"nothing listens on {port}: {log.read_text()[-3000:]}")


def _dockerfile_command() -> list[str]:
    return json.loads(re.search(r"^CMD (.+)$", (ROOT / "Dockerfile").read_text(), flags=re.M).group(1))


def _pinned_clients(url: str, count: int) -> list:
    """One keep-alive HTTP connection to each of ``count`` worker processes."""
    import httpx

    clients: dict[str, httpx.Client] = {}
    deadline = time.monotonic() + BUDGET
    while len(clients) < count and time.monotonic() < deadline:
        client = httpx.Client(base_url=url, timeout=120)
        pid = client.get("/api/health").headers[WORKER]
        if pid in clients:
            client.close()
            time.sleep(0.05)
        else:
            clients[pid] = client
    assert len(clients) == count, f"connections reached only the workers {sorted(clients)}"
    return list(clients.values())


def _follow(ws_url: str, origin: str) -> list[dict]:
    import websockets.sync.client

    with websockets.sync.client.connect(ws_url, origin=origin, open_timeout=60, close_timeout=5) as ws:
        messages = []
        while not messages or messages[-1]["type"] not in ("finished", "error"):
            messages.append(json.loads(ws.recv(timeout=BUDGET)))
        return messages


def _wait_for_study(client, study_id: str) -> dict:
    deadline = time.monotonic() + BUDGET
    while time.monotonic() < deadline:
        r = client.get(f"/api/studies/{study_id}")
        assert r.status_code == 200, r.text
        if r.json()["status"] in ("done", "failed", "cancelled"):
            return r.json()
        time.sleep(0.1)
    raise AssertionError(f"study {study_id} did not finish in {BUDGET} s")


def test_the_stack_runs_as_processes(compose, pg_cluster, tmp_path):
    """docker-compose.yml's services as processes: saves, shares, simulates, runs a study on the
    Dask cluster and follows its progress, through both of the app's workers. What differs from
    the containers: the addresses (127.0.0.1 and free ports), the folders, the database (the
    test's server, asked by the stack's own health check), the 3D view off, and the app bound
    to loopback (so ``BONDSTUDIO_AUTH=auto`` is off; accounts have their own tests)."""
    from distributed import Client

    def tasks_run(dask_scheduler) -> int:
        """On the scheduler (sent by value): tasks that have run, kept or forgotten since."""
        return sum(
            p.states.get("memory", 0) + p.states.get("released", 0) + p.states.get("forgotten", 0)
            for p in dask_scheduler.task_prefixes.values()
        )

    services = compose["services"]
    bin_dir = Path(sys.executable).parent
    procs: list[tuple[subprocess.Popen, Path]] = []

    def start(name: str, cmd: list[str], env: dict[str, str] | None = None) -> tuple[subprocess.Popen, Path]:
        log = tmp_path / f"{name}-{len(procs)}.log"
        with open(log, "wb") as out:
            proc = subprocess.Popen(
                cmd, env={**os.environ, **(env or {})}, stdout=out, stderr=subprocess.STDOUT, cwd=tmp_path
            )
        procs.append((proc, log))
        return proc, log

    url = pg_cluster.new_database()
    try:
        # PostgreSQL: the stack's health check, run against the test's server
        check = services["postgres"]["healthcheck"]["test"][1:]
        db = urlsplit(url)
        fill = {"-U": db.username, "-d": db.path.lstrip("/")}
        args = [fill.get(check[i - 1], a) if i else a for i, a in enumerate(check)]
        ready = subprocess.run(
            [str(pg_cluster.bin_dir / args[0]), *args[1:], "-h", "127.0.0.1", "-p", str(db.port)],
            capture_output=True,
            text=True,
            timeout=30,
        )
        assert ready.returncode == 0, ready.stdout + ready.stderr

        # the Dask scheduler and its workers: the compose file's commands, on this machine
        scheduler_cmd = services["dask-scheduler"]["command"]
        compose_port = scheduler_cmd[scheduler_cmd.index("--port") + 1]
        port = str(_free_port())
        local = {"dask": str(bin_dir / "dask"), "0.0.0.0": "127.0.0.1", compose_port: port}
        proc, log = start("dask-scheduler", [local.get(a, a) for a in scheduler_cmd])
        _wait_for_port(int(port), proc, log)
        address = f"tcp://127.0.0.1:{port}"
        worker_cmd = services["dask-worker"]["command"]
        local = {
            "dask": str(bin_dir / "dask"),
            f"tcp://dask-scheduler:{compose_port}": address,
            "/tmp/dask": str(tmp_path / "dask"),
        }
        replicas = services["dask-worker"]["deploy"]["replicas"]
        for _ in range(replicas):
            start("dask-worker", [local.get(a, a) for a in worker_cmd])
        with Client(address, timeout=60) as dask:
            dask.wait_for_workers(replicas, timeout=BUDGET)

        # the app: the compose file's environment, the Dockerfile's command
        env = dict(services["bondstudio"]["environment"])
        env.update(
            {
                "BONDSTUDIO_DATA": str(tmp_path / "data"),
                "BONDSTUDIO_DATABASE_URL": url,
                "BONDSTUDIO_DASK_SCHEDULER": address,
                "BONDSTUDIO_MODELS": str(ROOT / "models"),
                "BONDSTUDIO_FRONTEND": str(tmp_path / "no-frontend"),
                "BONDSTUDIO_VIEWER": "0",
                "BONDSTUDIO_LOG_LEVEL": "warning",
            }
        )
        workers = int(env["BONDSTUDIO_WORKERS"])
        app_port = str(_free_port())
        local = {"bondstudio": str(bin_dir / "bondstudio"), "0.0.0.0": "127.0.0.1", "8000": app_port}
        local["/data"] = env["BONDSTUDIO_DATA"]
        proc, log = start("bondstudio", [local.get(a, a) for a in _dockerfile_command()], env)
        _wait_for_port(int(app_port), proc, log)
        base = f"http://127.0.0.1:{app_port}"
        a, b = _pinned_clients(base, workers)[:2]

        # save on one worker, open on the other
        model = json.loads((ROOT / "models" / "active_prosthesis.json").read_text())
        r = a.post("/api/models", json={"name": "stack <b>", "model": model})
        assert r.status_code == 201, r.text
        saved = r.json()
        r = b.get(f"/api/models/{saved['id']}")
        assert r.status_code == 200 and r.json()["name"] == "stack <b>"
        opened = r.json()["document"]
        assert {**opened, "name": None} == {**saved["document"], "name": None}

        # share on the other, read by the link on the first
        r = b.post(f"/api/models/{saved['id']}/shares", json={})
        assert r.status_code == 201, r.text
        r = a.get(f"/api/shared/{r.json()['token']}")
        assert r.status_code == 200, r.text
        assert r.json()["document"] == opened

        # simulate on both: the same answer; the study's reference values from these runs
        values = [2.0, 5.0, 8.0]
        reference = []
        for kp in values:
            body = {"model": saved["document"], "parameters": {"KP": kp}, "points": 51}
            ra, rb = a.post("/api/simulate", json=body), b.post("/api/simulate", json=body)
            assert ra.status_code == rb.status_code == 200, ra.text + rb.text
            assert ra.json()["series"] == rb.json()["series"]
            series = ra.json()["series"]
            reference.append(max(abs(x - y) for x, y in zip(series["thetaA"], series["thetaP"])))

        # a study on the Dask cluster, started on one worker, followed through both
        study = {
            "model": saved["document"],
            "axes": [{"parameter": "KP", "values": values}],
            "measure": {"kind": "max_abs_difference", "signal": "thetaA", "other": "thetaP"},
            "settings": {"points": 51},
        }
        with Client(address, timeout=60) as dask:
            before = dask.run_on_scheduler(tasks_run)
        r = a.post("/api/studies", json=study)
        assert r.status_code == 202, r.text
        started = r.json()
        ws_url = base.replace("http://", "ws://") + started["progress"]
        followed = [_follow(ws_url, base) for _ in range(4)]  # fresh connections: either worker
        finished = _wait_for_study(a, started["id"])
        assert finished["status"] == "done", finished
        result = finished["result"]["values"]
        assert len(result) == len(values)
        for got, want in zip(result, reference):
            assert abs(got - want) <= 1e-9 * max(1.0, abs(want)), (result, reference)
        with Client(address, timeout=60) as dask:
            after = dask.run_on_scheduler(tasks_run)
        assert after >= before + len(values) // 64 + 1, "the study's runs did not go to the Dask cluster"

        # ... and through the other worker
        other = b.get(f"/api/studies/{started['id']}")
        assert other.status_code == 200, other.text
        assert _wait_for_study(b, started["id"])["result"] == finished["result"]
        for messages in followed:
            assert messages[-1]["type"] == "finished", messages[-1]
            assert messages[-1]["result"] == finished["result"]
            done = [m["done"] for m in messages]
            assert done == sorted(done) and done[-1] == len(values)
    finally:
        for proc, _ in reversed(procs):
            if proc.poll() is None:
                proc.terminate()
        for proc, _ in reversed(procs):
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        pg_cluster.drop_database(url)
