#!/usr/bin/env python3
"""caustics report end to end on the prism, small: the files appear, report.csv parses with
the expected columns and one row per point, and the physics of the sweep holds: analytic N=3
has a smaller error than discrete N=3, and the analytic error falls as N grows; the Monte
Carlo error falls as its photon count grows. Bad options exit 2 with one line."""
import csv
import os
import shutil
import subprocess
import sys

exe, models, build = sys.argv[1], sys.argv[2], sys.argv[3]
out = os.path.join(build, "report_cli_out")
shutil.rmtree(out, ignore_errors=True)
failed = 0


def check(cond, what):
    global failed
    if not cond:
        failed += 1
        print("FAIL:", what)


counts = [1, 3, 8, 20]
cmd = [exe, "report", os.path.join(models, "prism.gltf"), "--out", out,
       "--counts", ",".join(map(str, counts)), "--depths", "4,8",
       "--modes", "discrete,blend:4,analytic", "--photons", "2e4,2e5", "--repeats", "2",
       "--reference-wavelengths", "128", "--width", "200", "--height", "176"]
p = subprocess.run(cmd, capture_output=True, text=True, timeout=100)
check(p.returncode == 0, "report exits 0: " + p.stderr[-400:])
for name in ["report.md", "report.csv", "error_vs_time.png", "contact_sheet.png",
             "reference.pfm", "fig08_discrete_3.png", "fig11_smooth_20.png"]:
    check(os.path.getsize(os.path.join(out, name)) > 0, name + " written")
check("[" in p.stderr and "]" in p.stderr, "a progress bar on stderr")

columns = ["kind", "mode", "wavelengths", "depth", "photons", "beams", "trace_ms", "upload_ms",
           "gpu_ms", "readback_ms", "total_ms", "rel_l2", "mean_de2000", "energy_error"]
with open(os.path.join(out, "report.csv")) as f:
    rows = list(csv.DictReader(f))
check(rows and list(rows[0].keys()) == columns, "CSV columns")
for r in rows:
    for c in columns[2:]:
        float(r[c])  # every number parses
beam = [r for r in rows if r["kind"] == "beam"]
check(len(beam) == len(counts) * 2 * 3, "one row per mode x N x depth: %d" % len(beam))
check(len([r for r in rows if r["kind"] == "mc"]) == 2, "two Monte Carlo rows")


def err(mode, n, depth=8):
    hits = [float(r["rel_l2"]) for r in beam
            if r["mode"] == mode and int(r["wavelengths"]) == n and int(r["depth"]) == depth]
    return hits[0] if hits else float("nan")


print("analytic:", [err("analytic", n) for n in counts], "discrete:",
      [err("discrete", n) for n in counts])
check(err("analytic", 3) < err("discrete", 3), "analytic N=3 beats discrete N=3")
an = [err("analytic", n) for n in counts[1:]]
check(all(a > b for a, b in zip(an, an[1:])), "analytic error falls with N: %s" % an)
check(err("analytic", 20) < 0.1, "analytic N=20 within 10 %% of the reference")
mc = [float(r["rel_l2"]) for r in rows if r["kind"] == "mc"]
check(mc[1] < mc[0], "Monte Carlo error falls with photons: %s" % mc)
for r in beam:
    check(abs(float(r["energy_error"])) < 0.1, "energy within 10 %%: %s" % r)

bad = subprocess.run([exe, "report", "--counts", "3,x"], capture_output=True, text=True)
check(bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1, "bad list exits 2")
bad = subprocess.run([exe, "report", "--reference", "x.pfm"], capture_output=True, text=True)
check(bad.returncode == 2, "a reference file without --extent exits 2")
print("%d failed" % failed)
sys.exit(1 if failed else 0)
