"""The lab as jupyter-server-proxy starts it: `python -m lightlab.app.serving.proxied --port P`.

jupyter_proxy.py's entry point tells the proxy to run this on the port it picked, when the
user first opens `<server>/lightlab/`. It is the ordinary lab (server.make_server) with:

- every request needing the proxy's secret (the X-Lightlab-Token header the proxy adds,
  tokens.py): other users of a shared machine can reach 127.0.0.1 but not the lab;
- the URL prefix left to the proxy: it strips `<server>/lightlab` (absolute_url False),
  and everything the page loads is relative (trame's client: `./assets/...`, the
  websocket at `<page path>/ws`; lightlab's own script `__lightlab/...`);
- no websocket heartbeat: every message through the proxy counts as the user's activity
  for Jupyter's idle culling (jupyter-server-proxy records it), and a heartbeat every
  30 s would keep an abandoned tab "active" forever. What reaches Jupyter is then real use:
  input and the lab's answers to it. The hub's culler (and the Jupyter server's own
  shutdown_no_activity_timeout) stop the server, and this process with it.

It never exits on its own: jupyter-server-proxy does not restart a process that ended
cleanly, so an idle exit would leave `/lightlab/` broken until the server restarts.
Extra `lightlab serve` options for every user: $LIGHTLAB_JUPYTER_ARGS (e.g.
"--server-render --lessons /srv/lessons").
"""
from __future__ import annotations

import argparse
import logging
import os
import sys

from lightlab.app.serving import tokens

READY_LINE = "lightlab (jupyter-server-proxy) ready"


def add_arguments(p):
    p.add_argument("--host", default="127.0.0.1")
    p.add_argument("--port", type=int, required=True, help="the port the proxy picked")
    p.add_argument("--state", metavar="FILE")
    p.add_argument("--mesh", metavar="NAME")
    p.add_argument("--resolution", type=int, metavar="N")
    p.add_argument("--server-render", action="store_true")
    from lightlab.app import files
    files.add_arguments(p)


def main(argv=None) -> int:
    import shlex
    from lightlab import blas
    blas.one_thread()                      # lightlab/blas.py
    os.environ["TRAME_WS_HEART_BEAT"] = "0"     # see the module docstring (wslink: < 1 = off)
    argv = list(sys.argv[1:] if argv is None else argv)
    argv += shlex.split(os.environ.get("LIGHTLAB_JUPYTER_ARGS", ""))
    p = argparse.ArgumentParser(prog="python -m lightlab.app.serving.proxied",
                                description="the lab behind jupyter-server-proxy")
    add_arguments(p)
    args = p.parse_args(argv)
    token = os.environ.get(tokens.ENV, "")
    if not token:
        print(f"lightlab (jupyter): ${tokens.ENV} is not set: this process is started by "
              "jupyter-server-proxy (lightlab's jupyter_serverproxy_servers entry point), "
              "which sets it; for a lab of your own run `lightlab serve`", file=sys.stderr)
        return 2
    logging.basicConfig(level=logging.WARNING,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    from lightlab.app import files
    from lightlab.app.serving.server import make_server
    from lightlab.app.serving.start import build_scene, listen_error, tell
    from lightlab.shading.warm import warm_up
    warm_up(background=True)
    try:
        files.configure_from_args(args)
        scene = build_scene(args, tell)
    except ValueError as e:
        print(f"lightlab (jupyter): {e}", file=sys.stderr, flush=True)
        return 2
    lab = make_server(scene, server_render=args.server_render, lessons=args.lessons_folder)
    tokens.guard(lab, token, everything=True)
    lab.controller.on_server_ready.add(lambda **_: print(READY_LINE, flush=True))
    saved, sys.argv = sys.argv, sys.argv[:1]        # trame parses sys.argv: give it nothing
    try:
        lab.start(host=args.host, port=args.port, open_browser=False,
                  show_connection_info=False, timeout=0, disable_logging=True)
    except OSError as e:
        print(f"lightlab (jupyter): {listen_error(e, args.host, args.port)}",
              file=sys.stderr)
        return 2
    finally:
        sys.argv = saved
    return 0


if __name__ == "__main__":
    sys.exit(main())
