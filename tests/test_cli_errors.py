"""The command line answers ordinary mistakes with one line and an exit code, not a traceback
(issue 21): closed pipes, Ctrl-C, output folders, unreadable answers, state schemas, bugs.
Every command runs as a real subprocess; `lightlab render` / `serve` are in
tests/app/test_cli_app_errors.py."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from lightlab.state import LightingState

from cliproc import ENV, lightlab, one_line  # noqa: E402


@pytest.mark.parametrize("buffered", [False, True])
@pytest.mark.parametrize("args", [["lessons", "list"], ["table", "--rows", "5"]])
def test_a_closed_pipe_ends_quietly(args, buffered):
    env = {k: v for k, v in ENV.items() if not (buffered and k == "PYTHONUNBUFFERED")}
    # `lightlab lessons list | head -3`, with the reader gone before the first line
    p = subprocess.Popen([sys.executable, "-m", "lightlab.cli", *args], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=env)
    p.stdout.close()
    err = p.stderr.read()
    assert p.wait(timeout=60) == 141, err              # 128 + SIGPIPE, as standard tools
    assert err == ""


def test_head_sees_its_lines_and_nothing_else():
    r = subprocess.run(f"{sys.executable} -m lightlab.cli lessons list | head -3", shell=True,
                       capture_output=True, text=True, timeout=60, env=ENV)
    assert r.returncode == 0 and len(r.stdout.splitlines()) == 3 and r.stderr == "", r.stderr


def test_ctrl_c_ends_without_a_traceback():
    # interrupt the bench once it is at work (its progress bar has started on stderr)
    p = subprocess.Popen([sys.executable, "-m", "lightlab.cli", "bench", "--sizes", "100k",
                          "--runs", "200", "--no-mesa", "--scenes", "S1"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=ENV)
    seen = b""
    while b"[" not in seen:
        c = p.stderr.read(1)
        assert c, "bench exited before it started"
        seen += c
    p.send_signal(signal.SIGINT)
    err = (seen + p.communicate(timeout=60)[1]).decode()
    assert p.returncode == 130, err                    # 128 + SIGINT, as a shell reports it
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err


@pytest.mark.parametrize("args, needles", [
    (["bench", "--json", "/nonexistent-dir/b.json"], ["lightlab bench: --json", "/nonexistent-dir",
                                                      "does not exist"]),
    (["bench", "--markdown", "{tmp}"], ["--markdown", "is a folder"]),
    (["bench", "--plot", "{tmp}/p.gif"], ["--plot", ".png"]),
    (["conformance", "--out", "/nonexistent-dir/c.md"], ["lightlab conformance: --out",
                                                         "does not exist"]),
    (["conformance", "--out", "{file}/c.md"], ["--out", "is not a folder"]),
])
def test_output_files_are_checked_before_the_work(tmp_path, args, needles):
    f = tmp_path / "a-file"
    f.write_text("")
    args = [a.format(tmp=tmp_path, file=f) for a in args]
    t0 = time.monotonic()
    one_line(lightlab(*args), *needles)
    assert time.monotonic() - t0 < 30                  # before minutes of benchmarking
    assert not os.path.exists("/nonexistent-dir")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_an_unwritable_output_folder(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        one_line(lightlab("bench", "--json", ro / "b.json"), "--json", "cannot write")
    finally:
        ro.chmod(0o700)


# ---- lesson answer files -------------------------------------------------------------------
def _state_file(tmp_path, name, **changes):
    d = LightingState.gl_defaults().to_dict()
    for k, v in changes.items():
        if v is None:
            del d[k]
        else:
            d[k] = v
    p = tmp_path / name
    p.write_text(json.dumps(d))
    return p


def test_lessons_check_reads_a_state_without_schema_and_says_so_once(tmp_path):
    f = _state_file(tmp_path, "my-state.json", schema=None)
    r = lightlab("lessons", "check", "local-viewer", f)
    assert r.returncode in (0, 1) and "tasks passed" in r.stdout, r.stderr
    assert r.stderr.strip() == f'lightlab lessons: {f}: no "schema" key, read as the current schema 1'


def test_lessons_check_names_a_newer_schema(tmp_path):
    f = _state_file(tmp_path, "future.json", schema=7)
    one_line(lightlab("lessons", "check", "local-viewer", f), str(f), "schema", "newer lightlab",
             "reads schema 1", "(got 7)")


@pytest.mark.parametrize("what", ["missing", "folder", "binary"])
def test_lessons_check_an_unreadable_answer(tmp_path, what):
    f = {"missing": tmp_path / "nope.json", "folder": tmp_path}.get(what, tmp_path / "b.json")
    if what == "binary":
        f.write_bytes(b"\xff\xfe\x00garbage")
    line = one_line(lightlab("lessons", "check", "local-viewer", f), str(f), "cannot read")
    assert "Errno" not in line and "(got" not in line


def test_lessons_show_a_missing_lesson_file(tmp_path):
    f = tmp_path / "99-none.toml"
    line = one_line(lightlab("lessons", "show", f), str(f))
    assert "Errno" not in line


# ---- a real bug --------------------------------------------------------------------------
def test_a_bug_shows_its_traceback_and_says_it_is_one():
    code = ("import sys, lightlab.cli as c\n"
            "def boom(argv): raise RuntimeError('kaboom')\n"
            "c._dispatch = boom\n"
            "sys.exit(c.main(['table']))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                       env=ENV)
    assert r.returncode == 70, r.stderr
    assert "Traceback" in r.stderr and "RuntimeError: kaboom" in r.stderr
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("lightlab table: internal error (RuntimeError): this is a bug")
    assert "report it" in last


def test_an_os_error_on_a_file_is_one_line(monkeypatch, capsys):
    import lightlab.cli as c

    def vanish(argv):
        raise FileNotFoundError(2, "No such file or directory", "/gone/x.json")
    monkeypatch.setattr(c, "_dispatch", vanish)
    assert c.main(["bench"]) == 1
    assert capsys.readouterr().err == "lightlab bench: /gone/x.json: No such file or directory\n"
