"""A student's answer: a LightingState and/or GL call lists, read from JSON.

Accepted JSON (see docs/lessons.md, "Answer files"):

1. a bare LightingState dict, exactly `LightingState.to_dict()` (with "schema"); an
   "app" key next to it (the lab's saved scene) is ignored;
2. a wrapper object with any of
     "state": a LightingState dict,
     "overrides": partial state overrides (as `LightingState.merged` takes them),
                  applied to "state" if given, else to the lesson's start state,
     "calls": a GL call list (for every gl_calls task),
     "tasks": {"<task id>": <a bare state, a call list or a wrapper without "tasks">},
   and any other keys (the app's own fields), which are ignored;
3. a bare JSON array: a GL call list (shorthand for {"calls": [...]}).

A task takes its own entry in "tasks" first, then the top-level "state" /
"overrides" / "calls".
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lightlab.lessons.errors import AnswerError
from lightlab.lessons.glcalls import CallError, GLCall, parse_calls
from lightlab.state import LightingState, StateError

WRAPPER_KEYS = ("state", "overrides", "calls", "tasks")


@dataclass
class Answer:
    state: LightingState | None = None
    calls: tuple | None = None           # tuple of GLCall
    tasks: dict = field(default_factory=dict)
    overrides: dict | None = None        # applied to `state`, or to the lesson's start
    notes: list = field(default_factory=list)   # to tell the user once (a missing "schema")

    def for_task(self, task_id: str) -> "Answer":
        own = self.tasks.get(task_id)
        if own is None:
            return Answer(self.state, self.calls, overrides=self.overrides)
        if own.state is not None or own.overrides is not None:
            state, over = own.state, own.overrides
        else:
            state, over = self.state, self.overrides
        return Answer(state, own.calls if own.calls is not None else self.calls,
                      overrides=over)

    def resolve_state(self, start: LightingState) -> LightingState | None:
        """The state to check: `state` with `overrides` applied (overrides alone apply
        to `start`). Raises StateError for bad overrides."""
        if self.overrides is None:
            return self.state
        return (self.state or start).merged(self.overrides)


def _state(d, where, source, notes=None):
    if isinstance(d, LightingState):
        return d.copy()
    if not isinstance(d, dict):
        raise AnswerError(where or "state", d, "a state must be a LightingState object", source)
    d = {k: v for k, v in d.items() if k != "app"}
    try:
        return LightingState.from_dict(d, notes)
    except StateError as e:
        p = e.path if e.path != "state" else ""
        raise AnswerError(".".join(x for x in (where, p) if x) or "state", e.value, e.why,
                          source) from None


def _calls(d, where, source):
    if isinstance(d, tuple) and all(isinstance(c, GLCall) for c in d):
        return d
    try:
        return parse_calls(d)
    except CallError as e:
        raise AnswerError(f"{where}{e.path}", e.value, e.why, source) from None


def parse_answer(data: Any, source: str = "answer", _nested: bool = False,
                 _notes: list | None = None) -> Answer:
    """An Answer from plain data (the parsed JSON), a LightingState or an Answer; its
    `notes` say what to tell the user once (states without "schema")."""
    notes = [] if _notes is None else _notes
    if isinstance(data, Answer):
        return data
    if isinstance(data, LightingState):
        return Answer(state=data.copy())
    if isinstance(data, (list, tuple)):
        return Answer(calls=_calls(data, "calls" if not _nested else "", source))
    if not isinstance(data, dict):
        raise AnswerError("answer", data, "must be a state object, a wrapper"
                          " {\"state\": ..., \"calls\": ...} or a list of GL calls", source)
    if not any(k in data for k in WRAPPER_KEYS):
        return Answer(state=_state(data, "", source, notes), notes=notes)
    ans = Answer(notes=notes)
    if "state" in data:
        ans.state = _state(data["state"], "state", source, notes)
    if "overrides" in data:
        if not isinstance(data["overrides"], dict):
            raise AnswerError("overrides", data["overrides"], "must be an object of state"
                              " overrides", source)
        ans.overrides = data["overrides"]
    if "calls" in data:
        ans.calls = _calls(data["calls"], "calls", source)
    if "tasks" in data:
        if _nested:
            raise AnswerError("tasks", data["tasks"], "a per-task answer has no \"tasks\"", source)
        tasks = data["tasks"]
        if not isinstance(tasks, dict):
            raise AnswerError("tasks", tasks, "must be an object {\"<task id>\": answer}", source)
        for tid, sub in tasks.items():
            try:
                ans.tasks[str(tid)] = parse_answer(sub, source, _nested=True, _notes=notes)
            except AnswerError as e:
                sep = "" if e.path.startswith("[") else "."
                raise AnswerError(f"tasks.{tid}{sep}{e.path}".rstrip("."), e.value, e.why,
                                  source) from None
    return ans


def _no_constants(name):
    raise ValueError(f"{name} is not allowed (numbers must be finite)")


def load_answer(path) -> Answer:
    """Read an answer JSON file; raises AnswerError naming the file and the field."""
    path = Path(path)
    src = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        why = e.strerror if isinstance(e, OSError) and e.strerror else str(e)
        raise AnswerError("", None, f"cannot read: {why}", src) from None
    try:
        data = json.loads(text, parse_constant=_no_constants)
    except json.JSONDecodeError as e:
        raise AnswerError(f"line {e.lineno}, column {e.colno}", text.splitlines()[e.lineno - 1]
                          if 0 < e.lineno <= len(text.splitlines()) else "",
                          f"not valid JSON: {e.msg}", src) from None
    except ValueError as e:
        raise AnswerError("(json)", None, str(e), src) from None
    except RecursionError:
        raise AnswerError("(json)", None, "nested too deeply", src) from None
    return parse_answer(data, src)
