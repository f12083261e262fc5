"""Errors a user can cause: the CLI prints them as one line each and exits with code 2."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class LeobtError(Exception):
    """A problem with the user's input (a spec, a file, an object too long for its box)."""

    exit_code = 2


class SpecError(LeobtError):
    """An object, box or material spec that cannot be read."""


class CapacityError(LeobtError):
    """An object longer than the Spiral capacity of its box (paper eq. capacity)."""


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """A ' (did you mean X?)' suffix naming the closest valid choice, or '' when none is close."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.5)
    return f" (did you mean {close[0]!r}?)" if close else ""
