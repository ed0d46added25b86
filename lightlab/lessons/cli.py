"""`lightlab lessons list | show | check | verify | solution | folder`.

The lesson folder: `--lessons DIR` (alias `--dir`), else $LIGHTLAB_LESSONS, else the
lessons shipped with lightlab (lightlab.lessons.folders).

Exit codes: check 0 iff every checked task passes, 1 if some fail; verify 0 iff every
solution passes and every start fails, 1 otherwise; 2 for an unusable lesson, answer
or argument (the message names the file, the key path and the value).
"""
from __future__ import annotations

import argparse
import json
import sys

from lightlab.lessons.answer import load_answer
from lightlab.lessons.checker import check
from lightlab.lessons.errors import AnswerError, LessonError
from lightlab.lessons.folders import ENV_FOLDER, LessonFolderError, resolve
from lightlab.lessons.loader import find, load_all
from lightlab.lessons.verify import verify


def add_arguments(parser: argparse.ArgumentParser) -> None:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--lessons", "--dir", dest="dir", default=None, metavar="DIR",
                        help=f"lesson folder (default: ${ENV_FOLDER} if set, else the lessons "
                             "shipped with lightlab; `lightlab lessons folder` prints it)")
    common.add_argument("--json", action="store_true", help="machine-readable JSON output")
    sub = parser.add_subparsers(dest="lessons_cmd",
                                metavar="{list,show,check,verify,solution,folder}")
    sub.add_parser("list", parents=[common], help="list the lessons")
    p = sub.add_parser("show", parents=[common], help="print a lesson: text, tasks, hints")
    p.add_argument("lesson", help="id, number, NN-slug or path of a lesson file")
    p = sub.add_parser("check", parents=[common], help="check a student's answer file (JSON)")
    p.add_argument("lesson", help="id, number, NN-slug or path of a lesson file")
    p.add_argument("answer", help="JSON: a LightingState dict, {\"state\": ..., \"calls\": ...,"
                   " \"tasks\": ...}, or a list of GL calls")
    p.add_argument("--task", default=None, help="check one task only (1-based number or id)")
    p.add_argument("--quiet", action="store_true", help="show failing checks only")
    p = sub.add_parser("verify", parents=[common],
                       help="every reference solution passes and every start fails")
    p.add_argument("lesson", nargs="*", help="only these lessons (default: all)")
    p = sub.add_parser("solution", parents=[common],
                       help="print the reference solutions of a lesson as an answer file")
    p.add_argument("lesson", help="id, number, NN-slug or path of a lesson file")
    sub.add_parser("folder", parents=[common],
                   help="print the lesson folder in use (copy it to start your own)")
    parser.set_defaults(lessons_parser=parser)


def _err(msg: str) -> int:
    print(f"lightlab lessons: {msg}", file=sys.stderr)
    return 2


def _list(args) -> int:
    errors = []
    lessons = load_all(args.dir, errors=errors)
    if args.json:
        print(json.dumps({"folder": str(args.folder.path), "folder_source": args.folder.source,
                          "lessons": [L.summary_dict() for L in lessons],
                          "errors": [str(e) for e in errors]}, indent=2, ensure_ascii=False))
    else:
        for L in lessons:
            print(f"{L.slug:<28} {L.title}  ({len(L.tasks)} task{'s' * (len(L.tasks) != 1)})")
            print(f"{'':<28} concepts: {', '.join(L.concept_names)}")
        print(f"{len(lessons)} lessons in {args.folder.describe()}")
        for e in errors:
            print(f"ERROR {e}", file=sys.stderr)
    return 2 if errors else 0


def _show(args) -> int:
    L = find(args.lesson, args.dir)
    if args.json:
        d = L.summary_dict()
        d.update(text=L.text, scene=L.scene.to_dict(),
                 concepts=[{"name": c.name, "source": c.source, "ref": c.ref, "quote": c.quote}
                           for c in L.concepts],
                 tasks=[{"id": t.id, "kind": t.kind, "prompt": t.prompt, "hints": list(t.hints)}
                        for t in L.tasks])
        print(json.dumps(d, indent=2, ensure_ascii=False))
        return 0
    print(f"# {L.slug}: {L.title}\n")
    for c in L.concepts:
        print(f"- {c.name} ({c.source}{', ' + c.ref if c.ref else ''}): \"{c.quote}\"")
    print(f"\n{L.text.strip()}\n")
    for i, t in enumerate(L.tasks):
        print(f"## Task {i + 1} ({t.id}{', GL calls' if t.kind == 'gl_calls' else ''})\n")
        print(t.prompt.strip() + "\n")
        for h in t.hints:
            print(f"  hint: {h}")
        print()
    return 0


def _task_ref(L, ref):
    if ref is None:
        return None
    if ref.isdigit():
        return L.task_index(int(ref) - 1)
    return L.task_index(ref)


def _check(args) -> int:
    L = find(args.lesson, args.dir)
    try:
        task = _task_ref(L, args.task)
    except KeyError as e:
        return _err(e.args[0])
    answer = load_answer(args.answer)
    for note in answer.notes:
        print(f"lightlab lessons: {args.answer}: {note}", file=sys.stderr)
    rep = check(L, answer, task)
    print(rep.to_json() if args.json else rep.format(verbose=not args.quiet))
    return 0 if rep.passed else 1


def _verify(args) -> int:
    lessons = [find(x, args.dir) for x in args.lesson] if args.lesson else None
    rep = verify(args.dir, lessons)
    print(rep.to_json() if args.json else rep.format())
    return 0 if rep.ok else 1


def _solution(args) -> int:
    L = find(args.lesson, args.dir)
    tasks = {}
    for i, t in enumerate(L.tasks):
        if t.kind == "gl_calls":
            tasks[t.id] = {"calls": [c.to_data() for c in t.solution]}
        else:
            tasks[t.id] = {"state": L.solution_state(i).to_dict()}
    print(json.dumps({"lesson": L.id, "tasks": tasks}, indent=1))
    return 0


def _folder(args) -> int:
    f = args.folder
    if args.json:
        print(json.dumps({"path": str(f.path), "source": f.source}))
    else:
        print(f.path)
    return 0


def run(args) -> int:
    cmd = getattr(args, "lessons_cmd", None)
    if cmd is None:
        args.lessons_parser.print_help()
        return 2
    try:
        args.folder = resolve(args.dir)
    except LessonFolderError as e:
        return _err(str(e))
    args.dir = args.folder.path
    try:
        return {"list": _list, "show": _show, "check": _check, "verify": _verify,
                "solution": _solution, "folder": _folder}[cmd](args)
    except (LessonError, AnswerError) as e:
        return _err(str(e))
    except KeyError as e:
        return _err(e.args[0] if e.args else str(e))
