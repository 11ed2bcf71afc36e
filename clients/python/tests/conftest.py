"""The real graspd binary, started once for the tests on a free port with a temporary
data directory ($GRASPD_BIN, else the repository's target/release/graspd)."""

import json
import os
import subprocess
import tempfile
import time
from pathlib import Path

import httpx
import pytest

ROOT = Path(__file__).resolve().parents[3]


def _start(args, log):
    binary = os.environ.get("GRASPD_BIN") or str(ROOT / "target" / "release" / "graspd")
    proc = subprocess.Popen(
        [binary, "serve", "--addr", "127.0.0.1:0", "--json-logs", *args],
        stderr=log, stdout=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        log.flush()
        for line in Path(log.name).read_text().splitlines():
            try:
                fields = json.loads(line).get("fields", {})
            except ValueError:
                continue
            if fields.get("message") == "graspd listening":
                return proc, f"http://{fields['addr']}"
        if proc.poll() is not None:
            break
        time.sleep(0.05)
    proc.kill()
    raise RuntimeError(f"graspd did not start: {Path(log.name).read_text()[-2000:]}")


@pytest.fixture(scope="session")
def server():
    with tempfile.TemporaryDirectory() as data, tempfile.NamedTemporaryFile("w+", suffix=".log") as log:
        proc, base = _start(["--data-dir", data], log)
        try:
            httpx.get(f"{base}/healthz", timeout=5).raise_for_status()
            yield base
        finally:
            proc.terminate()
            proc.wait(timeout=10)


@pytest.fixture(scope="session")
def token_server():
    """A second service that asks for a token."""
    with tempfile.TemporaryDirectory() as data, tempfile.NamedTemporaryFile("w+", suffix=".log") as log:
        env_token = "python-client-token"
        os.environ["GRASPD_TOKEN"] = env_token
        try:
            proc, base = _start(["--data-dir", data], log)
        finally:
            del os.environ["GRASPD_TOKEN"]
        try:
            yield base, env_token
        finally:
            proc.terminate()
            proc.wait(timeout=10)
