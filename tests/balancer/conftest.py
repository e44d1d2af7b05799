"""Replica sets behind HAProxy for the balancer tests (scripts/replicas.sh):
each fixture starts its own set in its own directory and stops it after."""

from __future__ import annotations

import os
import pathlib
import socket
import subprocess
from typing import Iterator

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "replicas.sh"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


class Replicas:
    def __init__(self, name: str, n: int, env: dict[str, str] | None = None, tls: str | None = None) -> None:
        self.dir = ROOT / "target" / "balancer" / name
        self.port = free_port()
        self.env = {**os.environ, "REPLICAS_DIR": str(self.dir), **(env or {})}
        args = ["bash", str(SCRIPT), "start", str(n), str(self.port)] + (["--tls", tls] if tls else [])
        subprocess.run(args, check=True, env=self.env, stdout=subprocess.DEVNULL)
        self.ports = [int(p) for p in (self.dir / "ports").read_text().split()]
        self.url = f"http://127.0.0.1:{self.port}"

    def pid(self, k: int) -> int:
        return int((self.dir / f"replica-{k}.pid").read_text())

    def stop(self) -> None:
        subprocess.run(["bash", str(SCRIPT), "stop"], env=self.env, check=False)


@pytest.fixture()
def three() -> Iterator[Replicas]:
    r = Replicas("three", 3)
    yield r
    r.stop()
