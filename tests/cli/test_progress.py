#!/usr/bin/env python3
"""Long work shows a progress bar where stderr is a terminal, and nothing where it is not.

- mc with 2·10⁶ photons (over a second here): on a pseudo-terminal, stderr holds redrawn bars
  ("\\rmc [###...] 40 %, 1 s left") and ends by erasing the line; on a pipe it stays empty.
  The result is the same either way.
- trace at depth 64 with --min-flux auto (three passes, about a second): the bar names the
  pass and its cut-off ("\\rtrace, pass 3 at min-flux 3e-08 [...").

usage: test_progress.py CAUSTICS
"""
import os
import pty
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

caustics = sys.argv[1]


def on_terminal(args):
    """(the command's result, what it wrote to stderr), stderr a pseudo-terminal."""
    controller, terminal = pty.openpty()
    p = subprocess.run(args, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=terminal,
                       timeout=120)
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
print(f"progress: {bars} bars drawn by mc")
finish()
