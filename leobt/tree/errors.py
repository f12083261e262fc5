"""Tree-file errors: every problem names its file, its line and what to do about it."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from leobt.errors import LeobtError


@dataclass(frozen=True)
class Problem:
    """One error in a tree file, printed as ``file:line: message``."""

    file: Path
    line: int
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}: {self.message}"


class TreeError(LeobtError):
    """A tree file (or one it includes) that cannot be loaded; carries every problem found."""

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = list(problems)
        super().__init__("\n".join(str(problem) for problem in self.problems))
