"""Fixtures for the dashboard's browser tests: one connctl server on a free
loopback port and Debian's Chromium, headless, driven by Playwright over the
DevTools protocol (no browser download: Playwright is pointed at
/usr/bin/chromium). Screenshots go to target/browser/."""

import json
import os
import pathlib
import socket
import subprocess
import time
import urllib.request

import pytest
from playwright.sync_api import sync_playwright

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHOTS = ROOT / "target" / "browser"
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
# Without the background-networking flags Chromium keeps dialling Google's
# hosts, which a closed network refuses (and slows every start).
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Api:
    """The same server, called directly: what the page must show."""

    def __init__(self, base: str):
        self.base = base

    def get(self, path: str):
        with urllib.request.urlopen(self.base + path, timeout=30) as r:
            return json.load(r)

    def post(self, path: str, body):
        req = urllib.request.Request(self.base + path, data=json.dumps(body).encode(),
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=60) as r:
            return json.load(r)


def start_server(env=None):
    """A connctl server on a free loopback port: (process, base URL)."""
    binary = os.environ.get("CONNCTL", str(ROOT / "target" / "release" / "connctl"))
    port = free_port()
    proc = subprocess.Popen([binary, "serve", "--bind", f"127.0.0.1:{port}"],
                            env={**os.environ, **(env or {})},
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    base = f"http://127.0.0.1:{port}"
    for _ in range(200):
        try:
            urllib.request.urlopen(base + "/readyz", timeout=1)
            return proc, base
        except OSError:
            time.sleep(0.05)
    proc.kill()
    raise RuntimeError("connctl did not become ready")


@pytest.fixture(scope="session")
def server():
    proc, base = start_server()
    yield base
    proc.terminate()
    proc.wait(timeout=30)


@pytest.fixture(scope="session")
def api(server):
    return Api(server)


@pytest.fixture(scope="session")
def browser():
    SHOTS.mkdir(parents=True, exist_ok=True)
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield b
        b.close()


@pytest.fixture
def page(browser, server):
    """A fresh page at 1280x800 that records console errors, CSP violations
    and every request it makes; the test fails if any leaves the origin."""
    ctx = browser.new_context(viewport={"width": 1280, "height": 800})
    pg = ctx.new_page()
    pg.problems = []
    pg.requests = []
    pg.on("pageerror", lambda e: pg.problems.append(f"page error: {e}"))
    pg.on("console", lambda m: m.type == "error" and "status of 4" not in m.text
          and pg.problems.append(f"console: {m.text}"))
    pg.on("request", lambda r: pg.requests.append(r.url))
    pg.base = server
    yield pg
    ctx.close()
    foreign = [u for u in pg.requests if not u.startswith(server + "/") and not u.startswith("data:")]
    assert not foreign, f"requests off the page's origin: {foreign}"
    assert not pg.problems, pg.problems


def shot(pg, name: str):
    pg.screenshot(path=str(SHOTS / f"{name}.png"), full_page=True)
