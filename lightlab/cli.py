"""The `lightlab` console script: serve (default), render, bench, lessons, table.

Each subcommand lives in its own module exposing `add_arguments(parser)` and
`run(args) -> int`; this file only dispatches.
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys

# The core's only BLAS call is a tiny (rows x factors) matrix product per block;
# OpenBLAS threads only add synchronisation to it (measured), so one thread.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

COMMANDS = {
    "serve": ("lightlab.app.serve", "serve the interactive lab in the browser (default)"),
    "render": ("lightlab.app.render", "render a state to a PNG offscreen"),
    "bench": ("lightlab.bench.run", "speed against error, side by side"),
    "lessons": ("lightlab.lessons.cli", "list, check and verify lessons"),
    "conformance": ("lightlab.conformance_report", "compare with real OpenGL, write docs/conformance.md"),
    "table": ("lightlab.table", "print lit colours of the default scene"),
    "run": ("lightlab.app.run_program", "run a PyOpenGL program on lightlab, capture its draw calls"),
}


def _module(name):
    try:
        return importlib.import_module(COMMANDS[name][0])
    except ModuleNotFoundError as e:
        if e.name and e.name.startswith("lightlab"):
            return None
        raise


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    p = argparse.ArgumentParser(prog="lightlab", description="The OpenGL lighting model, exactly.")
    sub = p.add_subparsers(dest="cmd")
    mods = {}
    for name, (_, help_) in COMMANDS.items():
        mod = _module(name)
        if mod is None:
            continue
        mods[name] = mod
        mod.add_arguments(sub.add_parser(name, help=help_))
    if not argv or argv[0].startswith("-") and argv[0] not in ("-h", "--help"):
        argv = [("serve" if "serve" in mods else "table")] + argv
    extra = None
    if argv[:1] == ["run"] and "--" in argv:          # lightlab run P.py [options] -- P's args
        k = argv.index("--")
        argv, extra = argv[:k], argv[k + 1:]
    args = p.parse_args(argv)
    if extra is not None:
        args.program_args = list(args.program_args or []) + extra
    return int(mods[args.cmd].run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
