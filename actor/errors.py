"""The one root exception type for misuse and bad input."""
from __future__ import annotations

from dataclasses import dataclass


class RaeError(Exception):
    """Bad input or misuse of the library. A task that fails is a result, not this."""


@dataclass(frozen=True)
class Diagnostic:
    """One finding of the domain checker, located in a file."""

    severity: str  # "error" or "warning"
    file: str
    line: int
    col: int
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}: {self.severity}: {self.message}"


class DomainError(RaeError):
    """A domain or problem file that does not pass the checker."""

    def __init__(self, diagnostics: list[Diagnostic]):
        self.diagnostics = diagnostics
        errors = [d for d in diagnostics if d.severity == "error"]
        super().__init__("\n".join(str(d) for d in errors))


class EngineError(RaeError):
    """The logic engine reported an error: bad input found at run time (a
    task that no method refines, a method parameter that nothing binds) or a
    loop that makes no step. `kind` is "bad_input", "too_large" (a control
    graph for the ASP engine beyond its limits), "unsupported" (a test the
    flat encoding of Instances does not cover), "limit" or "error"."""

    def __init__(self, message: str, kind: str = "error"):
        self.kind = kind
        super().__init__(message)
