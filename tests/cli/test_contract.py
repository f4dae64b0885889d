#!/usr/bin/env python3
"""The program's promises on bad input, through the real executable.

Every malformed file and every bad option value: exit code 2 (0 for a file that is valid),
exactly one line on stderr, within 5 s. --help and --version: exit 0 on stdout.

usage: test_contract.py CAUSTICS TESTDATA_DIR
"""
import json
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish, run as run_command  # noqa: E402

caustics, data = sys.argv[1], sys.argv[2]


def run(*args, timeout=5):
    return run_command(caustics, *args, timeout=timeout)


def expect_rejected(args, what):
    rc, _, err = run(*args)
    lines = err.strip("\n").split("\n") if err.strip() else []
    check(rc == 2, f"{what}: exit {rc}, expected 2 ({err.strip()[:200]})")
    check(len(lines) == 1, f"{what}: {len(lines)} lines on stderr, expected 1: {err[:300]}")


# files: the validator corpus and the hand-made hostile files
for root in ("gltf-invalid", "hostile"):
    for dirpath, _, files in os.walk(os.path.join(data, root)):
        for f in sorted(files):
            if not f.endswith((".gltf", ".glb")):
                continue
            path = os.path.join(dirpath, f)
            rc, _, err = run("info", path)
            check(rc in (0, 2), f"{path}: exit {rc}")
            if rc == 2:
                check(len(err.strip().split("\n")) == 1, f"{path}: stderr is not one line: {err[:300]}")

expect_rejected(["info", os.path.join(data, "does-not-exist.gltf")], "missing file")
expect_rejected(["info", data], "a directory")

# options
valid = os.path.join(data, "hostile", "valid_cube.gltf")
for args in (["--light-dir", "0,0,0"], ["--light-dir", "nan,1,0"], ["--light-dir", "1,2"],
             ["--light-dir"], ["--plane", "0,0,0,1"], ["--plane", "y=abc"], ["--plane", "1,2,3"],
             ["--material", "unobtainium"], ["--ior", "-1"], ["--ior", "inf"],
             ["--dispersion", "-0.5"], ["--frobnicate"]):
    expect_rejected(["info", valid, *args], " ".join(args))
expect_rejected(["frobnicate"], "unknown command")
expect_rejected([], "no command")

# A spent budget: long paths (no flux cut-off, deep) fill its memory long before its beam
# count; the trace still balances, and one warning line on stderr says what it cut.
rc, out, err = run("trace", "--depth", "1000", "--min-flux", "0", "--max-beams", "20000",
                   "--json", timeout=60)
stats = json.loads(out) if rc == 0 else {}
check(rc == 0 and stats["cut_by_budget"] > 0 and 0 < stats["beams"] < 20000 and
      stats["max_bytes"] == 20000 * 1024 and stats["energy_error"] <= 1e-12 and
      stats["budget_flux"] > 0, f"trace on a spent byte budget: exit {rc}, {out[:300]}")
check(len(err.strip().splitlines()) == 1 and "beam budget" in err,
      f"trace on a spent byte budget: stderr {err[:300]}")

# An output that cannot be written is refused before any work: exit 2, one line naming it.
missing = os.path.join(data, "no-such-folder", "out")
for args, says in ((["render", valid, "-o", missing + ".png"], "cannot create"),
                   (["render", valid, "--stats", data], "is a folder"),
                   (["trace", valid, "--beams", missing + ".json"], "cannot create"),
                   (["mc", valid, "--pfm", missing + ".pfm"], "cannot create"),
                   (["view", valid, "--screenshot", missing + ".png"], "cannot create")):
    expect_rejected(args, f"{args[0]} {args[2]} {args[3]}")
    _, _, err = run(*args)
    check(says in err and args[3] in err, f"{args[0]} {args[2]}: {err.strip()[:200]}")

rc, out, _ = run("--help")
check(rc == 0 and "usage" in out, "--help")
rc, out, _ = run("--version")
check(rc == 0 and out.startswith("caustics "), "--version")
for cmd in ("info", "trace", "render", "bench"):
    rc, out, _ = run(cmd, "--help")
    check(rc == 0 and "usage" in out, f"{cmd} --help")

# The preview's configuration is benchmarked on a single-sample target, and says so.
rc, out, err = run("bench", "render", valid, "--single-sample", "--width", "64", "--height", "64",
                   "--frames", "1")
check(rc == 0 and "1 point per pixel" in out and "fill floor" in out and
      re.search(r"over the fill floor, frames alternating: \d+\.\d\dx", out) and
      re.search(r"light moving: trace\+upload\+gpu, image kept \(viewer\) +\d+\.\d+ ms", out) and
      re.search(r"light moving: trace\+upload\+gpu\+readback +\d+\.\d+ ms", out),
      f"bench render --single-sample: exit {rc}, {out[:200]} {err[:200]}")
# --only runs one part: here the light-moving frame, and nothing of the table or the ratio.
rc, out, err = run("bench", "render", valid, "--only", "moving", "--width", "64", "--height",
                   "64", "--frames", "1")
check(rc == 0 and "light moving" in out and "fill floor" not in out and "draws" not in out,
      f"bench render --only moving: exit {rc}, {out[:200]} {err[:200]}")
# Each end of the frame gives its stages; with one frame the medians are that frame's, so the
# stages (the last, "other", is what the rest leave) add up to its total.
totals = [float(t) for t in re.findall(r"light moving: [^\n]*? (\d+\.\d+) ms", out)]
stages = [[float(v) for v in m] for m in re.findall(
    r"stages \(medians\): trace (\d+\.\d+), upload (\d+\.\d+), gpu (\d+\.\d+), "
    r"readback (\d+\.\d+), other (-?\d+\.\d+) ms", out)]
check(len(totals) == 2 and len(stages) == 2 and
      all(abs(sum(st) - t) <= 0.006 and st[0] > 0 and st[2] > 0 for st, t in zip(stages, totals)),
      f"bench render --only moving: stages {stages} against totals {totals}")
# The ratio comes with the quartiles of the pairs' ratios, which bracket their median.
rc, out, err = run("bench", "render", valid, "--only", "ratio", "--width", "64", "--height", "64",
                   "--frames", "3")
m = re.search(r"frames alternating: (\d+\.\d\d)x \(quartiles of the pairs (\d+\.\d\d)x-"
              r"(\d+\.\d\d)x; medians gpu \d+\.\d+ ms over \d+\.\d+ ms\)", out)
check(rc == 0 and m is not None and float(m[2]) <= float(m[1]) <= float(m[3]) and
      "light moving" not in out and "draws" not in out,
      f"bench render --only ratio: exit {rc}, {out[:300]} {err[:200]}")
rc, _, err = run("bench", "render", valid, "--only", "everything")
check(rc == 2 and len(err.strip().splitlines()) == 1, f"bench render --only everything: {err}")

# No Vulkan driver at all (the loader is pointed at none): exit 1, one line saying how to
# get the CPU device.
saved = {k: os.environ.get(k) for k in ("VK_ICD_FILENAMES", "VK_DRIVER_FILES")}
for k in saved:
    os.environ[k] = os.path.join(data, "no-such-icd.json")
for args in (["render", valid, "-o", os.path.join(os.environ.get("TMPDIR", "/tmp"), "none.png")],
             ["bench", "render", valid, "--frames", "1"]):
    rc, _, err = run(*args)
    lines = err.strip("\n").split("\n") if err.strip() else []
    check(rc == 1 and len(lines) == 1 and "mesa-vulkan-drivers" in err,
          f"{' '.join(args[:2])} without a Vulkan driver: exit {rc}, stderr {err[:300]}")
for k, v in saved.items():
    if v is None:
        del os.environ[k]
    else:
        os.environ[k] = v

finish()
