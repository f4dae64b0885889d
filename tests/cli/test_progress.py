#!/usr/bin/env python3
"""Long work shows a progress bar where stderr is a terminal, and nothing where it is not.

- mc with 2·10⁶ photons (over a second here): on a pseudo-terminal, stderr holds redrawn bars
  ("\\rmc [###...] 40 %, 1 s left") and ends by erasing the line; on a pipe it stays empty.
  The result is the same either way.
- trace at depth 64 with --min-flux auto (three passes, about a second): the bar names the
  pass and its cut-off ("\\rtrace, pass 3 at min-flux 3e-08 [...").
- render with blend:64 at N = 60 (about two seconds on lavapipe with the validation layer on):
  on a terminal the frame runs in steps with a bar ("\\rrender [..."), on a pipe in one
  submission; the two images are the same to the bit, and the layer is silent (exit 0).

usage: test_progress.py CAUSTICS
"""
import os
import pty
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

caustics = sys.argv[1]


def on_terminal(args, env=None):
    """(the command's result, what it wrote to stderr), stderr a pseudo-terminal."""
    controller, terminal = pty.openpty()
    p = subprocess.run(args, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=terminal,
                       env=env, timeout=300)
    os.close(terminal)
    shown = b""
    while True:
        try:
            chunk = os.read(controller, 65536)
        except OSError:  # the terminal's other end is closed: all has been read
            break
        if not chunk:
            break
        shown += chunk
    os.close(controller)
    return p, shown


mc = [caustics, "mc", "--photons", "2000000"]
p, shown = on_terminal(mc)
check(p.returncode == 0, f"mc on a terminal: exit {p.returncode}")
bars = shown.count(b"\rmc [")
check(bars >= 2 and b" %, " in shown and b" s left" in shown,
      f"mc on a terminal draws a progress bar: {shown[:200]!r}")
check(shown.endswith(b"\r\x1b[K"), f"the bar is erased at the end: {shown[-40:]!r}")

q = subprocess.run(mc, capture_output=True, timeout=120)
check(q.returncode == 0 and q.stderr == b"", f"mc on a pipe: exit {q.returncode}, stderr "
      f"{q.stderr[:200]!r}")
same = p.stdout.split(b", ")[:2] == q.stdout.split(b", ")[:2]
check(same, f"the same result either way: {p.stdout[:120]!r} / {q.stdout[:120]!r}")

trace = [caustics, "trace", "--depth", "64", "--min-flux", "auto"]
p, shown = on_terminal(trace)
check(p.returncode == 0, f"trace on a terminal: exit {p.returncode}")
check(b"\rtrace, pass " in shown and b" at min-flux " in shown and shown.endswith(b"\r\x1b[K"),
      f"trace --min-flux auto draws its passes: {shown[:200]!r}")
q = subprocess.run(trace, capture_output=True, timeout=120)
check(q.returncode == 0 and q.stderr == b"", f"trace on a pipe: stderr {q.stderr[:200]!r}")

with tempfile.TemporaryDirectory() as tmp:
    env = dict(os.environ, CAUSTICS_VALIDATION="1")
    render = [caustics, "render", "--integrate", "blend:64", "--wavelengths", "60"]
    on_tty, on_pipe = os.path.join(tmp, "tty.pfm"), os.path.join(tmp, "pipe.pfm")
    p, shown = on_terminal(render + ["--pfm", on_tty], env)
    check(p.returncode == 0, f"render on a terminal: exit {p.returncode}, {shown[-300:]!r}")
    steps = shown.count(b"\rrender [")
    check(steps >= 1 and shown.endswith(b"\r\x1b[K"), f"render draws a bar: {shown[-300:]!r}")
    q = subprocess.run(render + ["--pfm", on_pipe], capture_output=True, env=env, timeout=300)
    check(q.returncode == 0 and q.stderr == b"", f"render on a pipe: exit {q.returncode}, "
          f"stderr {q.stderr[-300:]!r}")
    if p.returncode == 0 and q.returncode == 0:
        with open(on_tty, "rb") as a, open(on_pipe, "rb") as b:
            check(a.read() == b.read(), "render: the image in steps is the one-submission image")
print(f"progress: {bars} bars drawn by mc, {steps} by render")
finish()
