"""What can go wrong talking to connctl, as exceptions.

A problem+json answer (RFC 9457) becomes a :class:`ProblemError` carrying the
status, the detail and every field pointer; a 503 that outlives the retries
is an :class:`OverloadedError`; a request that outlives its timeout is a
:class:`ConnctlTimeout`; a server that cannot be reached is
:class:`Unreachable`. A solve that ends badly is *not* an error: it is data
on the result (``result.status``), unless the caller asked for
``strict=True``, which raises :class:`SolveError`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


class ConnctlError(Exception):
    """Base class of every error this package raises."""


@dataclass(frozen=True)
class FieldError:
    """One invalid field: its JSON pointer in the request and what is wrong."""

    pointer: str
    detail: str


@dataclass
class ProblemError(ConnctlError):
    """The server answered with an RFC 9457 problem."""

    status: int
    title: str
    detail: str
    type: str = "about:blank"
    errors: list[FieldError] = field(default_factory=list)

    def __str__(self) -> str:
        where = "; ".join(f"{e.pointer}: {e.detail}" for e in self.errors)
        return f"{self.status} {self.title}: {self.detail}" + (f" ({where})" if where else "")

    @property
    def pointers(self) -> list[str]:
        """The pointers of the invalid fields."""
        return [e.pointer for e in self.errors]

    @classmethod
    def from_body(cls, status: int, body: dict[str, Any]) -> "ProblemError":
        errors = [FieldError(str(e.get("pointer", "")), str(e.get("detail", ""))) for e in body.get("errors", [])]
        kind = OverloadedError if status == 503 else cls
        return kind(
            status=status,
            title=str(body.get("title", "")),
            detail=str(body.get("detail", "")),
            type=str(body.get("type", "about:blank")),
            errors=errors,
        )


class OverloadedError(ProblemError):
    """503 after every bounded retry: the server's solve budget stayed full."""


class ConnctlTimeout(ConnctlError, TimeoutError):
    """The request did not finish within the client's timeout."""


class Unreachable(ConnctlError, ConnectionError):
    """No connection to the server after every bounded retry; the message
    names the URL and how to set it."""


class SolveError(ConnctlError):
    """``strict=True``: a solve ended other than ``solved`` (the result is attached)."""

    def __init__(self, status: str, result: object) -> None:
        super().__init__(f"the solve ended {status}")
        self.status = status
        self.result = result
