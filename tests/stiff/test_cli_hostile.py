#!/usr/bin/env python3
"""Hostile input through the real program.

Command-line values: negative, zero and huge sizes, NaN, infinite and zero light directions and
plane normals, unknown modes, N = 0, empty lists: exit 2 with one line on stderr, for every
command that takes them (trace, render, mc). The beam budget: `trace --max-beams` cuts, counts
what it cut (cut_by_budget) and the balance entering = exit + absorbed + cut off still closes.
Files: truncations and byte mutations of every model through `caustics trace`: exit 0 or 2,
one line on stderr when 2, within 5 s.

usage: test_cli_hostile.py CAUSTICS MODELS_DIR WORK_DIR
"""
import json
import os
import random
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish, run as run_command  # noqa: E402

caustics, models, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)


def run(*args, timeout=5):
    return run_command(caustics, *args, timeout=timeout)


def lines(err):
    return err.strip("\n").split("\n") if err.strip() else []


cube = os.path.join(models, "cube.gltf")
png = os.path.join(work, "hostile.png")
shared = [["--light-dir", v] for v in ("0,0,0", "nan,1,0", "inf,0,0", "-0,0,-0", "1,2",
                                       "1,2,3,4", "")]
shared += [["--plane", v] for v in ("0,0,0,1", "0,nan,0,1", "0,1,0,inf", "0,1,0,1e300", "y=nan")]
shared += [["--wavelengths", v] for v in ("0", "-1", "4097", "1e3", "99999999999999999999", "")]
shared += [["--depth", v] for v in ("0", "-5", "1001", "nan")]
shared += [["--min-flux", v] for v in ("-1", "nan", "2")]
shared += [["--max-beams", v] for v in ("0", "-1", "1e9", "99999999999999999999")]
shared += [["--lambdas", v] for v in ("", "500,nan", "600,500", "100", "500,,600")]
shared += [["--ior", v] for v in ("0", "-1.5", "nan", "1e400")]
shared += [["--dispersion", "-1"], ["--polarization", "maybe"], ["--material", "unobtainium"]]
render_only = [["--width", v] for v in ("0", "-64", "16385", "99999999999999999999", "1.5")]
render_only += [["--height", v] for v in ("0", "-1", "1e9")]
render_only += [["--integrate", v] for v in ("foo", "blend:0", "blend:-3", "blend:", "blend:1e9")]
render_only += [["--extent", v] for v in ("0,0,0,1", "0,0,nan,1", "1e308,0,-1e308,1", "1,2,3")]
render_only += [["--exposure", v] for v in ("nan", "inf", "1000")]
render_only += [["--direct", "maybe"], ["--device", "-1"], ["--frobnicate"]]
mc_only = [["--photons", v] for v in ("0", "-5", "nan")]
mc_only += [["--width", "0"], ["--width", "-3"], ["--threads", "0"], ["--batches", "0"],
            ["--lambda", "nan"], ["--lambda", "100"], ["--spectrum", "blue"]]

cases = [["trace", cube, *a] for a in shared]
cases += [["render", cube, "-o", png, *a] for a in shared + render_only]
cases += [["mc", cube, *a] for a in shared[:8] + mc_only]
for args in cases:
    rc, _, err = run(*args)
    check(rc == 2 and len(lines(err)) == 1,
          f"{' '.join(args[0:1] + args[2:])}: exit {rc}, {len(lines(err))} lines: {err[:200]}")

# The beam budget cuts, counts and keeps the balance.
rc, out, err = run("trace", os.path.join(models, "brilliant.gltf"), "--max-beams", "7", "--json")
check(rc == 0, f"--max-beams 7: exit {rc} {err}")
if rc == 0:
    s = json.loads(out)
    balance = s["entering_flux"] - s["exit_flux"] - s["absorbed_flux"] - s["cutoff_flux"]
    check(s["beams"] == 7 and s["cut_by_budget"] > 0, f"budget not counted: {s}")
    check(abs(balance) <= 1e-12 * s["entering_flux"], f"balance {balance}")
    check(s["cutoff_flux"] > 0.5 * s["entering_flux"], "the budget's flux is not in cutoff_flux")
    # the default cut-off was raised four times by √10 first, and says so
    check(s["min_flux_raised"] and abs(s["min_flux"] / 3e-4 - 1) < 1e-12 and
          s["min_flux_passes"] == 5, f"default cut-off not raised: {s}")
    check("raised to 0.0003, where it still runs out" in err, f"no warning of the raise: {err}")
# A cut-off given is kept as it is.
rc, out, err = run("trace", os.path.join(models, "brilliant.gltf"), "--max-beams", "7",
                   "--min-flux", "3e-6", "--json")
check(rc == 0 and not json.loads(out)["min_flux_raised"] and "raised" not in err,
      f"--min-flux 3e-6 --max-beams 7: exit {rc}, {err}")

# Truncations and mutations of every model through the program.
rng = random.Random(7)
count = slowest = 0
for name in sorted(os.listdir(models)):
    if not name.endswith((".gltf", ".glb")):
        continue
    data = open(os.path.join(models, name), "rb").read()
    variants = [data[:len(data) * k // 10] for k in range(10)] + [data[:-1]]
    for _ in range(8):
        b = bytearray(data)
        for _ in range(rng.randint(1, 6)):
            b[rng.randrange(len(b))] = rng.choice(b'{}[]":,.-+e0123456789\x00\xff')
        variants.append(bytes(b))
    for k, v in enumerate(variants):
        path = os.path.join(work, f"hostile_{k}_{name}")
        open(path, "wb").write(v)
        rc, _, err = run("trace", path, "--depth", "4", "--max-beams", "5000")
        count += 1
        check(rc in (0, 2), f"{path}: exit {rc}: {err[:200]}")
        check(rc != 2 or len(lines(err)) == 1, f"{path}: {len(lines(err))} lines: {err[:300]}")
        os.remove(path)
print(f"{len(cases)} bad values, {count} hostile files")
finish()
