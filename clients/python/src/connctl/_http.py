"""One persistent HTTP/1.1 connection with the fewest costs per request.

Why a socket of our own, and orjson (measured on loopback at 20 robots, the
server's own time taken off): ``requests`` costs 0.7-1 ms per call in the
library itself, more than the server's whole solve; the standard library's
``http.client`` costs about 0.23 ms, most of it parsing headers with the
e-mail parser; this module's HTTP/1.1 exchange (one ``sendall`` of headers
and body with TCP_NODELAY, headers split by hand, the body read to its
``Content-Length`` or its chunks) costs about 0.1 ms, which is what keeps
the client under 0.3 ms above the server. It speaks only what connctl
needs: plain http, keep-alive, Content-Length or chunked bodies. orjson
encodes NumPy arrays natively and decodes several times faster than the
stdlib codec.

Every connctl endpoint is a pure function of its request, so a request that
meets a dropped keep-alive connection is safely sent again on a new one.
"""

from __future__ import annotations

import socket
import time
from typing import Any
from urllib.parse import urlsplit

import numpy as np
import orjson

from .errors import ConnctlTimeout, ProblemError, Unreachable

_OPTIONS = orjson.OPT_SERIALIZE_NUMPY


def _fallback(obj: Any) -> Any:
    # orjson writes C-contiguous arrays itself; views (a transpose) and
    # scalars come here.
    if isinstance(obj, np.ndarray):
        return np.ascontiguousarray(obj).tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(f"cannot send a {type(obj).__name__} as JSON")


def encode(body: Any) -> bytes:
    """JSON bytes, NumPy arrays included (C-contiguous or not)."""
    return orjson.dumps(body, default=_fallback, option=_OPTIONS)


class _Closed(Exception):
    """The peer closed the connection before a whole answer arrived."""


class Transport:
    """A keep-alive connection to one server."""

    def __init__(self, base_url: str, timeout: float, retries: int, max_retry_wait: float) -> None:
        parts = urlsplit(base_url)
        if parts.scheme != "http" or not parts.hostname:
            raise ValueError(f"base_url must be http://host[:port], got {base_url!r}")
        self.base_url = base_url
        self.host = parts.hostname
        self.port = parts.port or 80
        self.prefix = parts.path.rstrip("/")
        self.timeout = timeout
        self.retries = retries
        self.max_retry_wait = max_retry_wait
        self._sock: socket.socket | None = None
        self._buf = b""
        self.last_headers: dict[str, str] = {}
        self.retried = 0
        self._host_header = f"host: {self.host}:{self.port}\r\n".encode()

    def close(self) -> None:
        if self._sock is not None:
            self._sock.close()
            self._sock = None
        self._buf = b""

    def _connect(self) -> socket.socket:
        s = socket.create_connection((self.host, self.port), timeout=self.timeout)
        s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        return s

    def _fill(self, sock: socket.socket) -> None:
        chunk = sock.recv(1 << 16)
        if not chunk:
            raise _Closed()
        self._buf += chunk

    def _read_exact(self, sock: socket.socket, n: int) -> bytes:
        while len(self._buf) < n:
            self._fill(sock)
        out, self._buf = self._buf[:n], self._buf[n:]
        return out

    def _read_line(self, sock: socket.socket) -> bytes:
        while b"\r\n" not in self._buf:
            self._fill(sock)
        line, _, self._buf = self._buf.partition(b"\r\n")
        return line

    def _exchange(self, sock: socket.socket, request: bytes) -> tuple[int, dict[str, str], bytes]:
        sock.sendall(request)
        while b"\r\n\r\n" not in self._buf:
            self._fill(sock)
        head, _, self._buf = self._buf.partition(b"\r\n\r\n")
        lines = head.decode("latin-1").split("\r\n")
        status = int(lines[0].split(" ", 2)[1])
        headers: dict[str, str] = {}
        for line in lines[1:]:
            k, _, v = line.partition(":")
            headers[k.strip().lower()] = v.strip()
        if "content-length" in headers:
            body = self._read_exact(sock, int(headers["content-length"]))
        elif headers.get("transfer-encoding", "").lower() == "chunked":
            parts = []
            while True:
                size = int(self._read_line(sock).split(b";")[0], 16)
                if size == 0:
                    while self._read_line(sock):
                        pass
                    break
                parts.append(self._read_exact(sock, size))
                self._read_line(sock)
            body = b"".join(parts)
        else:
            # No length: the body runs to the end of the connection.
            try:
                while True:
                    self._fill(sock)
            except _Closed:
                pass
            body, self._buf = self._buf, b""
            headers["connection"] = "close"
        return status, headers, body

    def _once(self, method: str, path: str, body: bytes | None) -> tuple[int, dict[str, str], bytes]:
        head = f"{method} {self.prefix}{path} HTTP/1.1\r\n".encode() + self._host_header
        if body is not None:
            head += b"content-type: application/json\r\ncontent-length: %d\r\n" % len(body)
        request = head + b"accept: application/json, application/problem+json\r\n\r\n" + (body or b"")
        for attempt in range(2):
            fresh = self._sock is None
            if self._sock is None:
                self._sock = self._connect()
            try:
                status, headers, data = self._exchange(self._sock, request)
                if headers.get("connection", "").lower() == "close":
                    self.close()
                return status, headers, data
            except (socket.timeout, TimeoutError) as e:
                self.close()
                raise ConnctlTimeout(f"{method} {path}: no answer within {self.timeout} s") from e
            except (_Closed, ConnectionError, BrokenPipeError):
                # A keep-alive connection the server closed: once more, fresh.
                self.close()
                if fresh or attempt == 1:
                    raise ConnectionError(f"{method} {path}: the server closed the connection") from None
        raise AssertionError("unreachable")

    def call(self, method: str, path: str, body: Any = None) -> Any:
        """The decoded answer; a problem is raised.

        Retried (every endpoint is idempotent), at most ``retries`` times and
        ``max_retry_wait`` seconds in all: a 503 after its Retry-After; a
        connection that fails or a 502 from a balancer (a replica died under
        the request) after a short exponential backoff. ``retried`` counts
        the retries made over the transport's life.
        """
        payload = None if body is None else encode(body)
        waited = 0.0
        for attempt in range(self.retries + 1):
            last = attempt == self.retries
            try:
                status, headers, data = self._once(method, path, payload)
            except ConnectionError as e:
                wait = min(0.05 * 2**attempt, self.max_retry_wait - waited)
                if last or wait <= 0:
                    raise Unreachable(
                        f"{method} {path}: cannot reach connctl at {self.base_url} ({e}); start it "
                        "(`make run`), or point the client at it: Client(url), or CONNCTL_URL for the "
                        "Robotarium certificates"
                    ) from e
                time.sleep(wait)
                waited += wait
                self.retried += 1
                continue
            self.last_headers = headers
            if status in (502, 503) and not last:
                default = "1" if status == 503 else str(0.05 * 2**attempt)
                wait = min(float(headers.get("retry-after", default) or default), self.max_retry_wait - waited)
                if wait > 0:
                    time.sleep(wait)
                    waited += wait
                    self.retried += 1
                    continue
            ctype = headers.get("content-type", "")
            if status >= 400:
                problem = orjson.loads(data) if "json" in ctype and data else {"title": data.decode(errors="replace")}
                raise ProblemError.from_body(status, problem)
            if "json" in ctype:
                return orjson.loads(data)
            return data.decode()
        raise AssertionError("unreachable")
