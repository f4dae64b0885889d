#!/usr/bin/env python3
"""caustics trace through the built program: the JSON energy balance closes, --beams agrees
with the totals, the sample rules hold, bad values exit 2 with one line on stderr.

usage: cli_trace.py CAUSTICS MODELS_DIR"""
import json
import math
import os
import subprocess
import sys
import tempfile

exe, models = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAILED:", what, file=sys.stderr)


def run(*args):
    return subprocess.run([exe, "trace", *args], capture_output=True, text=True, timeout=300)


def trace_json(*args):
    p = run(*args, "--json")
    check(p.returncode == 0, f"trace {args} exits 0 (got {p.returncode}: {p.stderr.strip()})")
    return json.loads(p.stdout) if p.returncode == 0 else None


def balanced(d, what):
    for k in ("incident_flux", "exit_flux", "plane_flux", "absorbed_flux", "cutoff_flux",
              "energy_error", "trace_ms"):
        check(isinstance(d[k], (int, float)) and math.isfinite(d[k]), f"{what}: {k} finite")
    total = d["exit_flux"] + d["absorbed_flux"] + d["cutoff_flux"]
    check(abs(d["incident_flux"] - total) <= 1e-12 * d["incident_flux"], f"{what}: balance closes")
    check(d["energy_error"] <= 1e-12, f"{what}: energy_error {d['energy_error']}")
    check(d["entering_flux"] == d["incident_flux"], f"{what}: entering_flux = incident_flux")
    check(0 <= d["plane_flux"] <= d["exit_flux"] * (1 + 1e-15), f"{what}: plane <= exit")
    check(len(d["wavelengths"]) == d["traced_samples"], f"{what}: one wavelength per sample")


brilliant = os.path.join(models, "brilliant.gltf")
d = trace_json(brilliant)
if d:
    balanced(d, "brilliant")
    check(d["traced_samples"] == 3 and d["requested_samples"] == 3, "brilliant traces 3 samples")
    check(d["beams"] > 0 and d["batches"] > 0, "brilliant has beams and batches")
    check(d["depth"] == 8 and d["polarization"] == "on", "defaults reported")
    parts = sum(d[k] for k in ("depth_flux", "dim_flux", "budget_flux", "sliver_flux",
                               "uncovered_flux"))
    check(abs(parts - d["cutoff_flux"]) <= 1e-12 * d["incident_flux"],
          "the cut-off's parts by cause sum to cutoff_flux")

# --min-flux auto: lowered tenfold until the cut-off takes at most 0.1 % of the incident flux
d = trace_json(brilliant, "--min-flux", "auto")
if d:
    balanced(d, "brilliant, --min-flux auto")
    check(d["min_flux_auto"] and d["min_flux_passes"] == 2 and abs(d["min_flux"] - 3e-7) < 1e-20,
          f"--min-flux auto: {d['min_flux']} in {d['min_flux_passes']} passes")
    check(d["dim_flux"] <= 1e-3 * d["incident_flux"], "--min-flux auto takes at most 0.1 %")

# the flux cut-off is warned of where it cuts more than 1 % of the incident flux, not below
for args, share_above in (([], False), (["--min-flux", "1e-3"], True)):
    p = run(brilliant, *args, "--json")
    check(p.returncode == 0, f"trace {args} exits 0")
    if p.returncode != 0:
        continue
    d = json.loads(p.stdout)
    above = d["dim_flux"] > 0.01 * d["incident_flux"]
    warned = "flux cut-off" in p.stderr
    check(above == share_above and warned == above,
          f"trace {args}: dim_flux {d['dim_flux'] / d['incident_flux']:.3g} of the incident "
          f"flux, warned: {warned}")

# options change what they say they change
d = trace_json(brilliant, "--lambdas", "450,550,650,700", "--depth", "12", "--polarization", "off",
               "--min-flux", "1e-7")
if d:
    balanced(d, "brilliant with options")
    check(d["wavelengths"] == [450, 550, 650, 700], "--lambdas are the traced wavelengths")
    check(d["depth"] == 12 and d["polarization"] == "off", "--depth and --polarization reported")

# no dispersion: one sample carries the whole spectrum, whatever N was asked
cube = os.path.join(models, "cube.gltf")
d = trace_json(cube, "--wavelengths", "20")
if d:
    balanced(d, "cube")
    check(d["requested_samples"] == 20 and d["traced_samples"] == 1, "cube traces one sample")
d = trace_json(cube, "--wavelengths", "5", "--dispersion", "1.0")
if d:
    check(d["traced_samples"] == 5, "--dispersion makes the cube dispersive")

# --beams: every exit beam, and their fluxes add up to the totals
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "beams.json")
    d = trace_json(os.path.join(models, "prism.gltf"), "--beams", path)
    if d:
        beams = json.load(open(path))
        check(len(beams) == d["beams"], "--beams writes every beam")
        exit_sum = sum(b["flux"] for b in beams)
        plane_sum = sum(b["flux"] for b in beams if b["reaches_plane"])
        check(abs(exit_sum - d["exit_flux"]) <= 1e-12 * d["exit_flux"], "beam fluxes sum to exit_flux")
        check(abs(plane_sum - d["plane_flux"]) <= 1e-12 * d["exit_flux"], "plane beams sum to plane_flux")
        check(all(len(b["vertices"]) >= 3 and len(b["dir"]) == 3 and b["path"] for b in beams),
              "beam records are complete")
        check(all(b["lambda_nm"] in d["wavelengths"] for b in beams), "beam wavelengths are samples")

# bad values: exit 2, one line on stderr
for args in (["--depth", "0"], ["--depth", "x"], ["--wavelengths", "0"], ["--min-flux", "-1"], ["--min-flux", "automatic"],
             ["--polarization", "maybe"], ["--lambdas", "500,abc"], ["--max-beams", "0"],
             ["--bogus"], ["--light-dir", "0,0,0"], [brilliant, brilliant],
             [os.path.join(models, "no-such-file.gltf")]):
    p = run(*args)
    check(p.returncode == 2, f"trace {args} exits 2 (got {p.returncode})")
    check(len(p.stderr.strip().splitlines()) == 1, f"trace {args}: one line on stderr")

p = run("--help")
check(p.returncode == 0 and "--lambdas" in p.stdout and "--beams" in p.stdout, "--help lists the options")
# the last of the tracer's options and the scene's: the help text is whole
check("--min-flux auto" in p.stdout and "default --min-flux is first raised to fit it)\n" in p.stdout and
      "--dispersion" in p.stdout, "--help lists every tracer option, whole")
p = subprocess.run([exe, "bench", "trace", "--help"], capture_output=True, text=True)
check(p.returncode == 0 and "--runs" in p.stdout, "bench trace --help")

# bench trace's cut-off table (its times are not checked): a higher cut-off keeps fewer beams,
# leaves out more and brings less to the plane; its default row is what trace --json gives
prism = os.path.join(models, "prism.gltf")
p = subprocess.run([exe, "bench", "trace", prism, "--runs", "1"], capture_output=True, text=True,
                   timeout=300)
check(p.returncode == 0, f"bench trace prism exits 0 (got {p.returncode}: {p.stderr.strip()})")
rows = []
for line in p.stdout.split("flux cut-off against time")[-1].splitlines():
    cells = [c.strip().rstrip("%") for c in line.strip().strip("|").split("|")]
    if len(cells) == 5 and cells[0][:1].isdigit():
        rows.append([float(c) for c in cells])
check(len(rows) == 5, f"bench trace prints 5 cut-off rows (got {len(rows)})")
if len(rows) == 5:
    check(all(a[0] < b[0] and a[1] >= b[1] and a[2] <= b[2] and a[3] >= b[3]
              for a, b in zip(rows, rows[1:])), f"cut-off rows trade beams for flux: {rows}")
    d = trace_json(prism)
    default = [r for r in rows if r[0] == 3e-6]
    if d and default:
        check(default[0][1] == d["beams"], f"the default row has trace --json's {d['beams']} beams")
        check(abs(default[0][2] - 100 * d["dim_flux"] / d["incident_flux"]) <= 1e-4,
              "the default row's share is trace --json's dim_flux")

print(f"{len(failures)} failed")
sys.exit(1 if failures else 0)
