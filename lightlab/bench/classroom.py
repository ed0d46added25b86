"""`lightlab bench --classroom`: many students at once against `lightlab serve --classroom`.

Starts the classroom launcher on 127.0.0.1, opens `--sessions` (default 10) pages in
one headless Chromium (Debian's /usr/bin/chromium driven by the playwright package;
each page its own browser context, so its own session and process), then every page
moves sliders for `--seconds` (default 60) at once: set a slider's trame state, wait
for the next view image, pause 50-250 ms, again. Reports:

- slider-to-image latency over all pages (p50, p95, max), as in `bench --ui`: from the
  input to the `load` event of the next view image, both by performance.now();
- errors: page errors, console errors, inputs whose image never came (10 s), session
  processes that died, launcher health failures;
- memory per session process after the run: RSS, PSS (shared pages split between
  the processes sharing them: the honest per-session figure) and USS (private);
- session start: from opening the page to its first image, all pages at once.

The helpers here (start a launcher, open a session page, find its process, read its
memory) are also used by tests/classroom.
"""
from __future__ import annotations

import json
import os
import random
import socket
import subprocess
import sys
import threading
import time
import urllib.request

import numpy as np

from lightlab.bench.browser import chromium_path, launch
SLIDERS = (("l0_diffuse_1", 0.2, 0.9), ("l0_diffuse_0", 0.2, 0.9), ("lm_ambient_2", 0.0, 0.6),
           ("front_shininess", 5.0, 100.0), ("l0_pos_0", -2.0, 2.0), ("scale_1", 0.6, 1.8))
IMAGE_JS = ("() => { const i = document.querySelector('#lightlab-view img');"
            " return !!(i && i.complete && i.naturalWidth > 0) }")
START_TIMEOUT_S = 300
HOOK_JS = """() => {
  if (window.__frames) return;
  window.__frames = [];
  document.addEventListener('load', e => {
    if (e.target.tagName === 'IMG' && e.target.closest('#lightlab-view'))
      window.__frames.push(performance.now());
  }, true);
  window.__input = (key, v) => { const t = performance.now(); window.trame.state.set(key, v); return t; };
}"""


# ---- a launcher ---------------------------------------------------------------------
def free_port(host="127.0.0.1"):
    with socket.socket() as s:
        s.bind((host, 0))
        return s.getsockname()[1]


class Launcher:
    """A `lightlab serve --classroom` subprocess on 127.0.0.1."""

    def __init__(self, proc, url, lines):
        self.proc, self.url, self.lines = proc, url, lines

    def get(self, path, timeout=10):
        with urllib.request.urlopen(self.url + path.lstrip("/"), timeout=timeout) as r:
            return r.read()

    def health(self):
        return json.loads(self.get("lightlab/health"))

    def sessions(self) -> list:
        """pids of the session processes the launcher started (its children)."""
        return [pid for pid in children(self.proc.pid) if b"lightlab.app.session" in _cmdline(pid)]

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=5)


def spawn_serve(*args, timeout=60, cwd=None):
    """`lightlab serve --no-browser --port P *args` as a subprocess on 127.0.0.1, no display;
    returns (proc, url, output lines) once it printed its URL and /lightlab/health answers."""
    port = free_port()
    cmd = [sys.executable, "-m", "lightlab.cli", "serve", "--no-browser", "--port", str(port),
           *map(str, args)]
    what = " ".join(["lightlab serve", *map(str, args)][:2])
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    env.pop("DISPLAY", None)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=env, cwd=cwd)
    lines = []
    threading.Thread(target=lambda: [lines.append(x) for x in proc.stdout], daemon=True).start()
    url = f"http://127.0.0.1:{port}/"
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"{what} exited:\n" + "".join(lines))
        if any("the lab is at " + url in x for x in lines):
            try:
                urllib.request.urlopen(url + "lightlab/health", timeout=2).read()
                return proc, url, lines
            except OSError:
                pass
        time.sleep(0.1)
    proc.kill()
    raise RuntimeError(f"{what} did not come up:\n" + "".join(lines))


def start_classroom(*extra, timeout=60, cwd=None) -> Launcher:
    return Launcher(*spawn_serve("--classroom", *extra, timeout=timeout, cwd=cwd))


def children(pid) -> list:
    out = []
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat", "rb") as f:
                stat = f.read()
            ppid = int(stat[stat.rindex(b")") + 2:].split()[1])
        except (OSError, ValueError, IndexError):
            continue
        if ppid == pid:
            out.append(int(name))
    return out


def _cmdline(pid) -> bytes:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return f.read()
    except OSError:
        return b""


def session_pid(launcher: Launcher, port: int):
    want = f"\0--port\0{port}\0".encode()
    for pid in launcher.sessions():
        if want in _cmdline(pid) + b"\0":
            return pid
    return None


def memory_mb(pid) -> dict:
    """RSS, PSS and USS (private) of a process in MiB, from /proc/PID/smaps_rollup."""
    vals = {}
    with open(f"/proc/{pid}/smaps_rollup") as f:
        for line in f:
            parts = line.split()
            if len(parts) >= 2 and parts[0].endswith(":") and parts[1].isdigit():
                vals[parts[0][:-1]] = int(parts[1]) / 1024
    return {"rss_mb": vals.get("Rss", 0.0), "pss_mb": vals.get("Pss", 0.0),
            "uss_mb": vals.get("Private_Clean", 0.0) + vals.get("Private_Dirty", 0.0)}


# ---- a session page -----------------------------------------------------------------
SESSION_JS = "() => ({url: window.trame.config.sessionURL, secret: window.trame.config.secret})"


def _session(cfg) -> dict:
    port = int(cfg["url"].rsplit(":", 1)[1].split("/")[0])
    return {"port": port, "secret": cfg["secret"], "http": f"http://127.0.0.1:{port}/"}


def session_of(page) -> dict:
    """{"port", "secret", "http"} of the session a (sync playwright) page is connected to."""
    return _session(page.evaluate(SESSION_JS))


def session_get(info, path, timeout=10):
    url = f"{info['http']}{path.lstrip('/')}?secret={info['secret']}"
    with urllib.request.urlopen(url, timeout=timeout) as r:
        return r.read()


def session_scene(info) -> dict:
    return json.loads(session_get(info, "lightlab/scene.json"))


# ---- the bench ----------------------------------------------------------------------
async def _student(page, seconds, seed, out, errors):
    rng = random.Random(seed)
    await page.evaluate(HOOK_JS)
    t_end = time.monotonic() + seconds
    k = 0
    while time.monotonic() < t_end:
        key, lo, hi = SLIDERS[rng.randrange(len(SLIDERS))]
        value = round(lo + (hi - lo) * rng.random(), 3)
        n = await page.evaluate("() => window.__frames.length")
        t_in = await page.evaluate(f"() => window.__input('{key}', {value})")
        try:
            await page.wait_for_function(f"() => window.__frames.length > {n}", timeout=10000)
        except Exception:
            errors.append(f"no image 10 s after {key} = {value}")
            continue
        frames = await page.evaluate("() => window.__frames")
        after = [f for f in frames[n:] if f >= t_in]
        if after:
            out.append(after[0] - t_in)
        k += 1
        await page.wait_for_timeout(rng.randint(50, 250))
    return k


async def _bench(n_sessions, seconds, extra, progress):
    import asyncio

    from playwright.async_api import async_playwright
    launcher = start_classroom("--max-sessions", n_sessions, "--idle-timeout", 600, *extra)
    report = {"sessions": n_sessions, "seconds": seconds, "errors": []}
    errors = report["errors"]
    try:
        async with async_playwright() as p:
            browser = await launch(p)
            pages = []
            for i in range(n_sessions):
                ctx = await browser.new_context(viewport={"width": 1100, "height": 760})
                pg = await ctx.new_page()
                pg.set_default_timeout(30000)
                pg.on("pageerror", lambda e, i=i: errors.append(f"page {i}: {e}"))
                pg.on("console", lambda m, i=i: m.type == "error" and errors.append(
                    f"page {i} console: {m.text[:200]}"))
                pages.append(pg)
            t0 = time.monotonic()
            starts = [None] * n_sessions

            async def open_one(i):
                await pages[i].goto(launcher.url)
                try:
                    await pages[i].wait_for_function(IMAGE_JS, timeout=START_TIMEOUT_S * 1000)
                    starts[i] = time.monotonic() - t0
                except Exception:
                    text = await pages[i].evaluate("() => document.body.innerText.slice(0, 300)")
                    errors.append(f"page {i}: no image after {START_TIMEOUT_S} s: {text!r}")
            await asyncio.gather(*(open_one(i) for i in range(n_sessions)))
            ok = [i for i in range(n_sessions) if starts[i] is not None]
            pages = [pages[i] for i in ok]
            starts = [starts[i] for i in ok] or [float("nan")]
            report["start_s"] = {"first": min(starts), "last": max(starts),
                                 "median": float(np.median(starts))}
            if progress:
                print(f"{n_sessions} sessions up: first image after {min(starts):.1f} s, "
                      f"last after {max(starts):.1f} s", file=sys.stderr, flush=True)
            infos = [_session(await pg.evaluate(SESSION_JS)) for pg in pages]
            pids = [session_pid(launcher, info["port"]) for info in infos]
            report["memory_idle"] = [memory_mb(pid) for pid in pids if pid]
            await asyncio.sleep(2.0)
            lat = []
            per = []
            t1 = time.monotonic()
            counts = await asyncio.gather(*(_student(pg, seconds, 1000 + i, lat, errors)
                                            for i, pg in enumerate(pages)))
            report["wall_s"] = time.monotonic() - t1
            per = list(counts)
            report["memory"] = [memory_mb(pid) for pid in pids if pid and os.path.exists(f"/proc/{pid}")]
            dead = [pid for pid in pids if not pid or not os.path.exists(f"/proc/{pid}")]
            if dead:
                errors.append(f"session processes gone: {dead}")
            try:
                h = launcher.health()
                if h["sessions"] != n_sessions:
                    errors.append(f"launcher reports {h['sessions']} sessions, not {n_sessions}")
            except OSError as e:
                errors.append(f"launcher health: {e}")
            for info in infos:
                try:
                    json.loads(session_get(info, "lightlab/health"))
                except OSError as e:
                    errors.append(f"session {info['port']} health: {e}")
            await browser.close()
        arr = np.array(lat) if lat else np.array([np.nan])
        report.update({"changes": int(sum(per)), "changes_per_session": per,
                       "p50_ms": float(np.percentile(arr, 50)), "p95_ms": float(np.percentile(arr, 95)),
                       "max_ms": float(np.max(arr)), "latencies_ms": [float(x) for x in lat]})
        report["launcher_mb"] = memory_mb(launcher.proc.pid)
    finally:
        launcher.stop()
    return report


def summary_lines(r) -> list:
    mem = r.get("memory") or [{"rss_mb": np.nan, "pss_mb": np.nan, "uss_mb": np.nan}]
    m = {k: float(np.mean([x[k] for x in mem])) for k in ("rss_mb", "pss_mb", "uss_mb")}
    mi = r.get("memory_idle") or mem
    i = {k: float(np.mean([x[k] for x in mi])) for k in ("rss_mb", "pss_mb", "uss_mb")}
    return [
        f"{r['sessions']} concurrent sessions, each moving sliders for {r['seconds']:g} s "
        f"(default scene: teapot, 3 lights, server-side rendering), "
        f"{r['changes']} slider changes in all",
        f"slider -> new image: p50 {r['p50_ms']:.0f} ms   p95 {r['p95_ms']:.0f} ms   "
        f"max {r['max_ms']:.0f} ms",
        f"errors: {len(r['errors'])}" + ("" if not r["errors"] else ": " + "; ".join(r["errors"][:5])),
        f"memory per session process after the run (mean of {len(mem)}): RSS {m['rss_mb']:.0f} MiB, "
        f"PSS {m['pss_mb']:.0f} MiB, private (USS) {m['uss_mb']:.0f} MiB",
        f"memory per session just after start: RSS {i['rss_mb']:.0f} MiB, PSS {i['pss_mb']:.0f} MiB, "
        f"USS {i['uss_mb']:.0f} MiB",
        f"launcher process: RSS {r['launcher_mb']['rss_mb']:.0f} MiB",
        f"session start, all {r['sessions']} pages opened at once: first image after "
        f"{r['start_s']['first']:.1f} s, median {r['start_s']['median']:.1f} s, "
        f"last {r['start_s']['last']:.1f} s",
    ]


def markdown(r, machine) -> str:
    lines = summary_lines(r)
    rows = "\n".join(f"| {i} | {c} | {x['rss_mb']:.0f} | {x['pss_mb']:.0f} | {x['uss_mb']:.0f} |"
                     for i, (c, x) in enumerate(zip(r["changes_per_session"], r.get("memory", []))))
    return (f"## Load bench: `{r['command']}`\n\n{r['date']}, {machine.get('cpu', '?')}, "
            f"{machine.get('cpus', '?')} CPUs, Python {machine.get('python')}\n\n```\n"
            + "\n".join(lines) + "\n```\n\n| session | slider changes | RSS MiB | PSS MiB | USS MiB |\n"
            "|---|---|---|---|---|\n" + rows + "\n")


BEGIN, END = "<!-- bench --classroom: begin -->", "<!-- bench --classroom: end -->"


def write_markdown(path, text) -> None:
    """Write the bench section into `path`: between the BEGIN/END markers if the file
    has them (docs/classroom.md does), else as the whole file."""
    block = f"{BEGIN}\n{text}{END}\n"
    try:
        with open(path, encoding="utf-8") as f:
            old = f.read()
    except OSError:
        old = ""
    if BEGIN in old and END in old:
        a, b = old.index(BEGIN), old.index(END) + len(END)
        new = old[:a] + block.rstrip("\n") + old[b:]
    else:
        new = block
    with open(path, "w", encoding="utf-8") as f:
        f.write(new)


def add_arguments(p) -> None:
    """--classroom and its knobs, for `lightlab bench`."""
    p.add_argument("--classroom", action="store_true",
                   help="N concurrent browser sessions against `serve --classroom`: latency, "
                        "errors, memory per session (--markdown docs/classroom.md)")
    p.add_argument("--sessions", type=int, default=10, metavar="N",
                   help="with --classroom: concurrent sessions (default 10)")
    p.add_argument("--seconds", type=float, default=60.0, metavar="S",
                   help="with --classroom: how long every session moves sliders (default 60)")


def run_classroom(args) -> int:
    """`lightlab bench --classroom` (options: --sessions N, --seconds S, --json, --markdown)."""
    import asyncio

    from lightlab.bench.run import machine_info
    if chromium_path() is None:
        print("lightlab bench --classroom needs chromium (apt-get install chromium)", file=sys.stderr)
        return 2
    try:
        import playwright  # noqa: F401
    except ImportError:
        print('lightlab bench --classroom needs playwright: pip install "lightlab[test]"',
              file=sys.stderr)
        return 2
    n = int(getattr(args, "sessions", None) or 10)
    seconds = float(getattr(args, "seconds", None) or 60)
    r = asyncio.run(_bench(n, seconds, [], progress=True))
    r["command"] = "lightlab bench --classroom" + (f" --sessions {n}" if n != 10 else "") + \
        (f" --seconds {seconds:g}" if seconds != 60 else "")
    r["date"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    machine = machine_info()
    r["machine"] = machine
    for line in summary_lines(r):
        print(line)
    if getattr(args, "json", None):
        with open(args.json, "w") as f:
            json.dump(r, f, indent=1)
    md = getattr(args, "markdown", None)
    if md:
        write_markdown(md, markdown(r, machine))
    return 0 if not r["errors"] else 1
