"""The one error type brachi raises for bad input files and ``--set`` overrides."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["ConfigError", "Problem"]


@dataclass(frozen=True)
class Problem:
    """One thing wrong with the input, at a 1-based line and column of ``file`` (line and
    column 0 in a binary file, an npz of arrays: printed ``file: path: message``).

    ``path`` is the dotted path of the offending value (list indices as numbers), e.g.
    ``coordinators.locomotion.behaviours.arm reaching.knots.2.t``; it is empty for problems
    that belong to no value (a YAML syntax error, an unreadable file).
    """

    file: str
    line: int
    col: int
    path: str
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}:{self.col}" if self.line else self.file
        return f"{where}: {self.path}: {self.message}" if self.path else f"{where}: {self.message}"


class ConfigError(Exception):
    """Bad input: one or more problems, each with its file, line and column."""

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = list(problems)
        super().__init__(str(self))

    def __str__(self) -> str:
        return "\n".join(str(p) for p in self.problems)
