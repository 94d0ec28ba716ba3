"""Errors the Lab raises for people: each names what was wrong, and where it helps, the allowed values.

They carry no HTTP; `server/api/errors.py` maps each kind to a status code.
"""

from __future__ import annotations

from collections.abc import Iterable


class LabError(Exception):
    """Base of every refusal the Lab gives; its message is meant to be shown as is."""


class UnknownName(LabError):
    """A name (scenario, task) that is not one of the allowed ones."""

    def __init__(self, field: str, value: str, allowed: Iterable[str]) -> None:
        self.field = field
        self.value = value
        self.allowed = tuple(allowed)
        super().__init__(f"{field}: unknown {field} {value!r}; allowed: {', '.join(self.allowed) or '(none)'}")


class NotFound(LabError):
    """Something looked up by id does not exist."""


class Conflict(LabError):
    """The request is valid but the lab is not in a phase where it makes sense."""


class Unavailable(LabError):
    """The worker cannot answer now (crashed, or not started)."""
