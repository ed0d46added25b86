"""Lessons: auto-checked classroom exercises on the OpenGL lighting model.

Lesson files (`lessons/NN-slug.toml`) are data only, never executed. The API:

    from lightlab import lessons
    all_ = lessons.load_all()                  # list[Lesson], sorted by number
    L = lessons.load("lessons/01-scene-ambient.toml")
    s = L.start_state()                        # LightingState to start from
    rep = lessons.check(L, s, task_index=0)    # CheckReport (per predicate results)
    rep.passed, rep.tasks[0].results[0].expected, rep.format(), rep.to_json()
    lessons.verify().ok                        # every solution passes, every start fails
    lessons.solution_states()                  # reference solutions + scenes, to render
    lessons.shipped_folder()                   # the shipped lessons (importlib.resources)

See docs/lessons.md for the file format and the answer format.
"""
from lightlab.lessons.answer import Answer, load_answer, parse_answer
from lightlab.lessons.checker import check, variant_state
from lightlab.lessons.errors import AnswerError, LessonError
from lightlab.lessons.folders import LessonFolder, LessonFolderError, shipped_folder
from lightlab.lessons.loader import default_folder, find, lesson_files, load, load_all
from lightlab.lessons.model import Concept, Lesson, Target, Task
from lightlab.lessons.report import CheckReport, PredicateResult, TaskReport
from lightlab.lessons.verify import SolutionState, VerifyReport, solution_states, verify

__all__ = ["Answer", "AnswerError", "CheckReport", "Concept", "Lesson", "LessonError",
           "LessonFolder", "LessonFolderError",
           "PredicateResult", "SolutionState", "Target", "Task", "TaskReport", "VerifyReport",
           "check", "default_folder", "find", "lesson_files", "load", "load_all", "load_answer",
           "parse_answer", "shipped_folder", "solution_states", "variant_state", "verify"]
