"""One connctl server on a free loopback port for the client's tests (the
binary is CONNCTL, else the repository's release build)."""

from __future__ import annotations

import os
import pathlib
import socket
import subprocess
import time
import urllib.request
from typing import Iterator

import pytest

from connctl import Client

ROOT = pathlib.Path(__file__).resolve().parents[3]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


@pytest.fixture(scope="session")
def base_url() -> Iterator[str]:
    binary = os.environ.get("CONNCTL", str(ROOT / "target" / "release" / "connctl"))
    port = free_port()
    proc = subprocess.Popen([binary, "serve", "--bind", f"127.0.0.1:{port}"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    for _ in range(300):
        try:
            urllib.request.urlopen(url + "/readyz", timeout=1)
            break
        except OSError:
            time.sleep(0.05)
    else:
        proc.kill()
        raise RuntimeError("connctl did not become ready")
    yield url
    proc.terminate()
    proc.wait(timeout=30)


@pytest.fixture()
def client(base_url: str) -> Iterator[Client]:
    with Client(base_url) as c:
        yield c
