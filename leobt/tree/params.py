"""Typed node parameters: what a node type accepts, with defaults, bounds and a one-line doc.

A parameter's ``kind`` is one of ``number`` (a float; ints are accepted), ``integer``,
``boolean``, ``string``, ``choice`` (one of ``choices``) and ``names`` (a list of strings).
Values are checked when a tree is loaded; the message says what was expected.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from leobt.errors import did_you_mean

KINDS = ("number", "integer", "boolean", "string", "choice", "names")


class _Required:
    def __repr__(self) -> str:
        return "required"


REQUIRED: Any = _Required()
"""The default of a parameter that every node of its type must set."""


@dataclass(frozen=True)
class Param:
    """One typed parameter of a node type."""

    name: str
    kind: str
    doc: str
    default: Any = REQUIRED
    choices: tuple[str, ...] = ()
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False
    nullable: bool = False  # None is a valid value (e.g. "no limit")
    unit: str = field(default="")

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"parameter {self.name}: unknown kind {self.kind!r}")

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    def describe(self) -> str:
        """The parameter's type as a user reads it: ``number ≥ 0 (m)``, ``one of a|b``."""
        if self.kind == "choice":
            text = "one of " + "|".join(self.choices)
        else:
            text = self.kind
            if self.minimum is not None:
                text += f" {'>' if self.exclusive_minimum else '≥'} {self.minimum:g}"
            if self.maximum is not None:
                text += f" ≤ {self.maximum:g}"
        if self.unit:
            text += f" ({self.unit})"
        if self.nullable:
            text += " or null"
        return text

    def check(self, value: Any) -> str | None:
        """None when ``value`` fits, else what is wrong with it."""
        if value is None and self.nullable:
            return None
        expected = f"{self.name!r} must be {self.describe()}, got {value!r}"
        if self.kind == "number":
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                return expected
        elif self.kind == "integer":
            if isinstance(value, bool) or not isinstance(value, int):
                return expected
        elif self.kind == "boolean":
            return None if isinstance(value, bool) else expected
        elif self.kind == "string":
            return None if isinstance(value, str) and value else expected
        elif self.kind == "choice":
            if value not in self.choices:
                return expected + did_you_mean(str(value), self.choices)
            return None
        elif self.kind == "names":
            ok = isinstance(value, list) and all(isinstance(item, str) and item for item in value)
            return None if ok else expected
        if self.minimum is not None and (value < self.minimum or (self.exclusive_minimum and value == self.minimum)):
            return expected
        if self.maximum is not None and value > self.maximum:
            return expected
        return None

    def convert(self, value: Any) -> Any:
        """The checked value as the node's constructor takes it (numbers become floats)."""
        if self.kind == "number" and value is not None:
            return float(value)
        return value
