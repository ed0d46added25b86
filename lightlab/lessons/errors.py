"""The two errors of the lessons package: a bad lesson file, a bad student answer."""
from __future__ import annotations

from typing import Any

_MAX_REPR = 160


def short_repr(value: Any) -> str:
    """repr(value), cut to a readable length for error messages."""
    r = repr(value)
    return r if len(r) <= _MAX_REPR else r[:_MAX_REPR - 3] + "..."


class LessonError(ValueError):
    """A lesson file is unusable: `path` (the file), `key_path` (e.g.
    "tasks[1].checks[0].op"), `value` (what was found there), `why` (what is wrong).

    The loader raises nothing else: unreadable files, TOML syntax errors, unknown or
    missing keys, wrong types, bad values and bad probe references all end up here."""

    def __init__(self, path: Any, key_path: str, value: Any, why: str):
        self.path, self.key_path, self.value, self.why = str(path), key_path, value, why
        where = f"{self.path}: {key_path}" if key_path else self.path
        got = "" if value is None else f" (got {short_repr(value)})"
        super().__init__(f"{where}: {why}{got}")


class AnswerError(ValueError):
    """A student's answer (state file or GL call list) cannot be read: `path` names the
    field in the answer (e.g. "calls[2][1]", "state.front.shininess")."""

    def __init__(self, path: str, value: Any, why: str, source: str = "answer"):
        self.path, self.value, self.why, self.source = path, value, why, source
        got = "" if value is None else f" (got {short_repr(value)})"
        super().__init__(f"{source}: {path + ': ' if path else ''}{why}{got}")
