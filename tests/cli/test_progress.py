#!/usr/bin/env python3
"""Long work shows a progress bar where stderr is a terminal, and nothing where it is not.

mc with 2·10⁶ photons (over a second here): on a pseudo-terminal, stderr holds redrawn bars
("\\rmc [###...] 40 %, 1 s left") and ends by erasing the line; on a pipe it stays empty. The
result is the same either way.

usage: test_progress.py CAUSTICS
"""
import os
import pty
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

caustics = sys.argv[1]
args = [caustics, "mc", "--photons", "2000000"]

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
check(p.returncode == 0, f"mc on a terminal: exit {p.returncode}")
bars = shown.count(b"\rmc [")
check(bars >= 2 and b" %, " in shown and b" s left" in shown,
      f"mc on a terminal draws a progress bar: {shown[:200]!r}")
check(shown.endswith(b"\r\x1b[K"), f"the bar is erased at the end: {shown[-40:]!r}")

q = subprocess.run(args, capture_output=True, timeout=120)
check(q.returncode == 0 and q.stderr == b"", f"mc on a pipe: exit {q.returncode}, stderr "
      f"{q.stderr[:200]!r}")
same = p.stdout.split(b", ")[:2] == q.stdout.split(b", ")[:2]
check(same, f"the same result either way: {p.stdout[:120]!r} / {q.stdout[:120]!r}")
print(f"progress: {bars} bars drawn")
finish()
