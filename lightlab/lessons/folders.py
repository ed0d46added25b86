"""Which lesson folder is read: `--lessons DIR`, else `$LIGHTLAB_LESSONS`, else the shipped set.

The shipped lessons are the repository's top-level `lessons/` folder, installed as the
package `lightlab.lessons_data` (pyproject.toml's package-dir; an editable install maps
it to the checkout's folder). They are found with importlib.resources, never by walking
up from the code: a checkout on PYTHONPATH without an install has no shipped set, and says
so (install it, or give --lessons DIR / $LIGHTLAB_LESSONS).
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

ENV_FOLDER = "LIGHTLAB_LESSONS"
SHIPPED_PACKAGE = "lightlab.lessons_data"
FLAG = "--lessons"


class LessonFolderError(ValueError):
    """A lesson folder that cannot be used; the message names where it came from."""


@dataclass(frozen=True)
class LessonFolder:
    path: Path
    source: str          # "--lessons", "$LIGHTLAB_LESSONS", "shipped" or "" (a path given in code)

    def describe(self) -> str:
        how = {"shipped": "the lessons shipped with lightlab"}.get(self.source, self.source)
        return f"{self.path} ({how})" if how else str(self.path)


def shipped_folder() -> Path:
    """The folder of the shipped lessons (LessonFolderError if it is not installed)."""
    try:
        where = resources.files(SHIPPED_PACKAGE)
    except ModuleNotFoundError:
        raise LessonFolderError(
            f"the shipped lessons are missing (no package {SHIPPED_PACKAGE}): install lightlab "
            f'(pip install "lightlab[app]", or pip install -e . in a checkout) or give a folder '
            f"with {FLAG} DIR or ${ENV_FOLDER}") from None
    if not isinstance(where, Path) or not where.is_dir():
        raise LessonFolderError(
            f"the shipped lessons are not on the file system ({where}); reinstall lightlab "
            f'(pip install "lightlab[app]") or give a folder with {FLAG} DIR or ${ENV_FOLDER}')
    return where


def default_folder() -> Path:
    """$LIGHTLAB_LESSONS if set (not checked here), else the shipped lessons."""
    env = os.environ.get(ENV_FOLDER)
    return Path(env) if env else shipped_folder()


def resolve(arg=None, flag: str = FLAG) -> LessonFolder:
    """The lesson folder to read, checked: `arg` (given as `flag`), else $LIGHTLAB_LESSONS,
    else the shipped set. LessonFolderError, naming the flag or variable and the value, if
    it is not a folder or holds no lesson file (*.toml)."""
    if arg is not None and str(arg) != "":
        raw, source = str(arg), flag
    elif os.environ.get(ENV_FOLDER):
        raw, source = os.environ[ENV_FOLDER], f"${ENV_FOLDER}"
    else:
        return LessonFolder(shipped_folder(), "shipped")
    path = Path(os.path.expanduser(raw))
    if not path.exists():
        raise LessonFolderError(f"{source} {raw!r}: no such folder")
    if not path.is_dir():
        raise LessonFolderError(f"{source} {raw!r}: not a folder")
    try:
        has_lessons = any(p.is_file() for p in path.glob("*.toml"))
    except OSError as e:
        raise LessonFolderError(f"{source} {raw!r}: cannot be read ({e.strerror})") from None
    if not has_lessons:
        raise LessonFolderError(f"{source} {raw!r}: no lesson files (NN-slug.toml) in it")
    return LessonFolder(path.resolve(), source)
