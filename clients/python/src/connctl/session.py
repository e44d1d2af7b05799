"""``Session``: a team's control loop over one WebSocket
(``GET /v1/control/session``).

The scene (law, model, graph, filter, obstacles, goal, ...) is sent once;
each tick sends only the robots' state and gets the controls back, the
same controls ``Client.step`` returns for the same state and the previous
step's ``state`` (the server keeps it)::

    with client.session("consensus", graph={"communication_radius": 1.0}, dt=0.05) as s:
        for _ in range(1000):
            u = s.tick(positions=x).controls
            x = x + 0.05 * u

The session opens at the first tick (its rows fix the team's size). With
``resume=True`` (the default) a connection lost mid-tick, as when a
replica behind a balancer dies, is opened again from the last state the
session received and the tick is sent again with the same ``seq``: no
step is lost or repeated. A tick over a full solve budget is retried after
the server's ``retry_after_ms``, as ``Client`` retries a 503.

Why the ``websockets`` package: it is the reference WebSocket library of
Python (RFC 6455), and its sans-I/O protocol runs on one blocking socket
here (``_ws``), without the reader thread of its sync client.
"""

from __future__ import annotations

import time
from types import TracebackType
from typing import Any, Optional
from urllib.parse import urlsplit

import orjson
from websockets.exceptions import ConnectionClosed, InvalidStatus

from . import results as res
from ._http import encode
from ._ws import Connection
from .errors import ConnctlError, OverloadedError, ProblemError, Unreachable

PATH = "/v1/control/session"


class SessionClosed(ConnctlError):
    """The server closed the session (its close code and reason attached)."""

    def __init__(self, code: Optional[int], reason: str) -> None:
        super().__init__(f"the session was closed ({code}): {reason}")
        self.code = code
        self.reason = reason


def ws_url(base_url: str) -> str:
    """The session's ``ws://`` URL on an ``http://`` server."""
    parts = urlsplit(base_url)
    if parts.scheme != "http" or not parts.hostname:
        raise ValueError(f"base_url must be http://host[:port], got {base_url!r}")
    return f"ws://{parts.netloc}{parts.path.rstrip('/')}{PATH}"


class Session:
    """One control session; use it as a context manager.

    ``law`` and ``scene`` are those of ``Client.step`` without the robots'
    state; ``state`` resumes a law's state an earlier answer returned (on
    any server); ``send_state`` is ``"every"`` (the default, which
    ``resume`` needs), ``"on_close"`` or ``"never"``.
    """

    def __init__(
        self, base_url: str, law: Any, *, timeout: float = 30.0, state: Optional[dict[str, Any]] = None,
        send_state: str = "every", resume: bool = True, retries: int = 5, **scene: Any,
    ) -> None:
        self.url = ws_url(base_url)
        self.timeout = timeout
        self.request: dict[str, Any] = {k: v for k, v in dict(law=law, **scene).items() if v is not None}
        self.state = state
        self.send_state = send_state
        self.resume = resume and send_state == "every"
        self.retries = retries
        self.seq = 0
        self.ticks = 0
        self.reopened = 0
        self.opened: Optional[dict[str, Any]] = None
        self._ws: Optional[Connection] = None

    def __enter__(self) -> "Session":
        return self

    def __exit__(self, kind: Optional[type[BaseException]], err: Optional[BaseException], tb: Optional[TracebackType]) -> None:
        self.close()

    def _open(self, rows: dict[str, Any]) -> None:
        try:
            ws = Connection(self.url, self.timeout)
        except InvalidStatus as e:
            # A balancer's own 502/503 page is not a problem document.
            try:
                body = orjson.loads(e.response.body or b"{}")
            except orjson.JSONDecodeError:
                body = {"detail": (e.response.body or b"").decode(errors="replace")[:200]}
            raise ProblemError.from_body(e.response.status_code, body) from None
        except OSError as e:
            raise Unreachable(f"no connection to {self.url}: {e}") from None
        msg: dict[str, Any] = {"type": "open", "request": {**self.request, **rows}, "send_state": self.send_state}
        if self.state is not None:
            msg["state"] = self.state
        ws.send(encode(msg).decode())
        answer = orjson.loads(ws.recv())
        if answer.get("type") == "error":
            ws.close()
            raise ProblemError.from_body(answer["problem"]["status"], answer["problem"])
        self._ws, self.opened = ws, answer

    def tick(self, **now: Any) -> res.Step:
        """One control period at the robots' state now (``positions``, or
        ``poses``, ``velocities``; ``obstacles`` and ``goal`` when they move)."""
        rows = {k: v for k, v in now.items() if v is not None}
        self.seq += 1
        msg = encode({"type": "tick", "seq": self.seq, **rows}).decode()
        for attempt in range(self.retries + 1):
            try:
                if self._ws is None:
                    try:
                        self._open({k: v for k, v in rows.items() if k in ("positions", "poses", "velocities")})
                    except (Unreachable, ProblemError) as e:
                        # No replica yet (a balancer still marking the dead one
                        # down, or a full server): wait and open again.
                        busy = isinstance(e, Unreachable) or e.status in (502, 503, 504)
                        if not (self.resume and busy) or attempt == self.retries:
                            raise
                        time.sleep(min(0.05 * 2 ** attempt, 2.0))
                        continue
                assert self._ws is not None
                ws = self._ws
                ws.send(msg)
                answer = orjson.loads(ws.recv())
            except ConnectionClosed as e:
                self._ws = None
                if not self.resume or attempt == self.retries:
                    frame = e.rcvd
                    raise SessionClosed(frame.code if frame else None, frame.reason if frame else str(e)) from None
                self.reopened += 1
                continue
            if answer["type"] == "closed":
                # The server ended the session (it shuts down: 1001 follows)
                # before answering: the tick is sent again, elsewhere.
                self._ws = None
                ws.close()
                if not self.resume or attempt == self.retries:
                    raise SessionClosed(1001, "the server closed the session")
                self.reopened += 1
                continue
            if answer["type"] == "controls":
                self.ticks += 1
                if "state" in answer:
                    self.state = answer["state"]
                return res.Step.of(answer)
            problem = answer["problem"]
            if problem["status"] == 503 and attempt < self.retries:
                time.sleep(answer.get("retry_after_ms", 1000) / 1000.0)
                continue
            if problem["status"] == 503:
                raise OverloadedError.from_body(503, problem)
            raise ProblemError.from_body(problem["status"], problem)
        raise AssertionError("unreachable")

    def close(self) -> Optional[dict[str, Any]]:
        """Ends the session; the ``closed`` message (with the state to
        resume from, unless ``send_state="never"``), or None if none was open."""
        ws, self._ws = self._ws, None
        if ws is None:
            return None
        try:
            ws.send('{"type":"close"}')
            closed: dict[str, Any] = orjson.loads(ws.recv())
            if "state" in closed:
                self.state = closed["state"]
            return closed
        except ConnectionClosed:
            return None
        finally:
            ws.close()
