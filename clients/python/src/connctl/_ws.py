"""One WebSocket connection: websockets' sans-I/O protocol on a blocking socket.

Why not ``websockets.sync``: its client reads on a background thread and
hands each message over through a lock and an event, which costs about
0.2 ms per tick on loopback, more than a small team's whole server time
(measured at 20 robots: 25 µs on the server, 226 µs p50 at the client).
The library's own sans-I/O layer (``ClientProtocol``: the handshake, framing,
masking, pings and closing, RFC 6455) driven here by one blocking socket
with TCP_NODELAY takes that thread out, as ``_http`` does for HTTP.
"""

from __future__ import annotations

import socket
from collections import deque
from typing import Optional

from websockets.client import ClientProtocol
from websockets.exceptions import ConnectionClosed, ConnectionClosedError, ConnectionClosedOK
from websockets.frames import Frame, Opcode
from websockets.http11 import Response
from websockets.protocol import State
from websockets.uri import parse_uri

from .errors import ConnctlTimeout


class Connection:
    """A client WebSocket: ``send`` and ``recv`` text messages, blocking."""

    def __init__(self, url: str, timeout: float) -> None:
        uri = parse_uri(url)
        self.timeout = timeout
        self._sock = socket.create_connection((uri.host, uri.port), timeout=timeout)
        self._sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._p = ClientProtocol(uri, max_size=None)
        self._texts: deque[str] = deque()
        self._partial: Optional[bytearray] = None
        self._p.send_request(self._p.connect())
        try:
            self._flush()
            while self._p.state is State.CONNECTING:
                for ev in self._read():
                    if isinstance(ev, Response) and self._p.handshake_exc is not None:
                        raise self._p.handshake_exc
        except BaseException:
            self._sock.close()
            raise

    def _flush(self) -> None:
        for data in self._p.data_to_send():
            if data:
                self._sock.sendall(data)
            else:
                # The protocol's end of stream: half-close.
                try:
                    self._sock.shutdown(socket.SHUT_WR)
                except OSError:
                    pass

    def _read(self) -> list[object]:
        try:
            data = self._sock.recv(1 << 16)
        except TimeoutError:
            raise ConnctlTimeout(f"no message within {self.timeout} s") from None
        except OSError:
            raise ConnectionClosedError(None, None) from None
        if data:
            self._p.receive_data(data)
        else:
            self._p.receive_eof()
        # Pongs and the reply to a close frame go out at once.
        try:
            self._flush()
        except OSError:
            pass
        events: list[object] = list(self._p.events_received())
        for ev in events:
            if isinstance(ev, Frame):
                self._take(ev)
        return events

    def _take(self, frame: Frame) -> None:
        """Reassembles text messages from their frames."""
        if frame.opcode is Opcode.TEXT:
            self._partial = bytearray(frame.data)
        elif frame.opcode is Opcode.CONT and self._partial is not None:
            self._partial += frame.data
        else:
            return
        if frame.fin:
            self._texts.append(self._partial.decode())
            self._partial = None

    def _gone(self) -> ConnectionClosed:
        """Why the connection is gone. The protocol's own ``close_exc`` is for
        the CLOSED state only (it asserts so); after the server's close frame
        and our reply the state is CLOSING until the TCP stream ends."""
        if self._p.state is State.CLOSED:
            return self._p.close_exc
        rcvd, sent = self._p.close_rcvd, self._p.close_sent
        order = self._p.close_rcvd_then_sent
        if rcvd is not None and rcvd.code in (1000, 1001):
            return ConnectionClosedOK(rcvd, sent, order)
        return ConnectionClosedError(rcvd, sent, order)

    def send(self, text: str) -> None:
        """Sends one text message; ``ConnectionClosed`` if the connection is gone."""
        if self._p.state is not State.OPEN:
            raise self._gone()
        self._p.send_text(text.encode())
        try:
            self._flush()
        except OSError:
            raise ConnectionClosedError(None, None) from None

    def recv(self) -> str:
        """The next text message; ``ConnectionClosed`` once the connection has
        closed with none left, ``ConnctlTimeout`` after the timeout."""
        while not self._texts:
            if self._p.state is State.CLOSED or self._p.close_rcvd is not None:
                raise self._gone()
            self._read()
        return self._texts.popleft()

    def close(self) -> None:
        """Sends a close frame (if the connection is open) and closes the socket."""
        try:
            if self._p.state is State.OPEN:
                self._p.send_close()
                self._flush()
        except OSError:
            pass
        finally:
            self._sock.close()


__all__ = ["Connection", "ConnectionClosed"]
