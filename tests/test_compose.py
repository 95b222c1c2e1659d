"""docker-compose.yml and the Dockerfile: one service, built in two stages, data on a volume."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def compose() -> dict:
    return yaml.safe_load((ROOT / "docker-compose.yml").read_text())


def test_one_service_built_from_the_dockerfile(compose):
    assert list(compose["services"]) == ["bondstudio"]
    build = compose["services"]["bondstudio"]["build"]
    assert build["context"] == "."
    assert (ROOT / build["context"] / build["dockerfile"]).is_file()


def test_port_is_published_on_loopback(compose):
    ports = compose["services"]["bondstudio"]["ports"]
    assert ports == ["127.0.0.1:8000:8000"]


def test_data_folder_is_a_named_volume(compose):
    service = compose["services"]["bondstudio"]
    volumes = service["volumes"]
    assert "bondstudio-data:/data" in volumes
    assert "bondstudio-data" in compose["volumes"]
    assert service["environment"]["BONDSTUDIO_DATA"] == "/data"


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
