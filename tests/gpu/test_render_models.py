#!/usr/bin/env python3
"""`caustics render` on the shipped models, with validation on (CAUSTICS_VALIDATION=1).

Energy: with the direct light off, the image's luminous flux (Σ Y · pixel area, from --stats)
must match the traced flux of the beams inside the rendered extent: between
extent_flux · (1 − tol) and (extent_flux + partial_flux) · (1 + tol), for analytic, discrete
and blend:8 at the default 528×491, within tol = 0.5 %. (Flat polygons and small records are
deposited by exact pixel coverage and larger sweeps at jittered points, so neither pixel-sized
facets nor edges along the pixel grid bias the sum.) Analytic must deposit what blend:64
deposits (0.5 %) in one extent on a strongly dispersive gem. The images must be finite (nonfinite_pixels = 0), the PNG, PFM
and EXR files must exist with their magic numbers, bad sizes exit 2 with one line, and a GPU allocation that
fails exits 1 with one line and leaks nothing.

usage: test_render_models.py CAUSTICS MODELS_DIR OUT_DIR
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

caustics, models, out = sys.argv[1:4]
TOLERANCE = {"slab": 0.005, "prism": 0.005, "brilliant": 0.005}


def render(*args):
    env = dict(os.environ, CAUSTICS_VALIDATION="1")
    return subprocess.run([caustics, "render", *args], capture_output=True, text=True,
                          timeout=300, env=env)


for model, tol in TOLERANCE.items():
    for mode in ("analytic", "discrete", "blend:8"):
        stats = os.path.join(out, f"render_{model}_{mode.replace(':', '')}.json")
        p = render(os.path.join(models, model + ".gltf"), "--direct", "off", "--integrate",
                   mode, "--stats", stats)
        check(p.returncode == 0, f"{model} {mode}: exit {p.returncode}: {p.stderr.strip()}")
        if p.returncode != 0:
            continue
        s = json.load(open(stats))
        lo = s["extent_flux"] * (1 - tol)
        hi = (s["extent_flux"] + s["partial_flux"]) * (1 + tol)
        print(f"{model:9s} {mode:8s} image_flux/extent_flux - 1 = "
              f"{s['image_flux'] / s['extent_flux'] - 1:+.4f} (partial "
              f"{s['partial_flux'] / s['extent_flux']:.4f}), gpu {s['gpu_ms']:.1f} ms")
        check(s["extent_flux"] > 0.5 * s["plane_flux"], f"{model}: extent misses the caustic")
        check(lo <= s["image_flux"] <= hi, f"{model} {mode}: image_flux {s['image_flux']} "
              f"outside [{lo}, {hi}]")
        check(s["nonfinite_pixels"] == 0, f"{model} {mode}: non-finite pixels")
        check(s["mode"] == mode and s["width"] == 528 and s["height"] == 491, "stats fields")
        # Runs of records share a command (compact.comp): on the brilliant many do, but in
        # blend mode, where a record of one instance (a small one) joins no run.
        check(1 <= s["draw_commands"] <= s["draws"], f"{model} {mode}: {s['draw_commands']} "
              f"commands for {s['draws']} records")
        if model == "brilliant" and mode != "blend:8":
            check(s["draw_commands"] < s["draws"] / 4, f"{model} {mode}: runs not drawn together")

# Analytic against blend:64 where the dispersion is strong (rutile): the two deposit each
# sweep's flux over the same polygons, so in one extent they must agree however much of the
# rainbows it cuts. Matched polygons whose edges turn between samples extrapolate, vertex by
# vertex, to virtual black ends that cross themselves, whose edges no longer bound them; a
# sweep to one of those lost 3 % of the image's flux here (project.comp, black_end).
flux = {}
for mode in ("analytic", "blend:64"):
    stats = os.path.join(out, f"render_rutile_{mode.replace(':', '')}.json")
    p = render(os.path.join(models, "brilliant.gltf"), "--material", "rutile", "--direct", "off",
               "--integrate", mode, "--extent", "-0.08,-0.08,0.08,0.08", "--width", "800",
               "--height", "800", "--stats", stats)
    check(p.returncode == 0, f"rutile {mode}: exit {p.returncode}: {p.stderr.strip()}")
    if p.returncode == 0:
        flux[mode] = json.load(open(stats))["image_flux"]
if len(flux) == 2:
    print(f"rutile: analytic/blend:64 - 1 = {flux['analytic'] / flux['blend:64'] - 1:+.5f}")
    check(abs(flux["analytic"] / flux["blend:64"] - 1) <= 0.005,
          f"rutile: analytic {flux['analytic']} against blend:64 {flux['blend:64']}")

png, pfm, exr = (os.path.join(out, "render_prism." + e) for e in ("png", "pfm", "exr"))
p = render(os.path.join(models, "prism.gltf"), "-o", png, "--pfm", pfm, "--exr", exr,
           "--width", "64", "--height", "48")
check(p.returncode == 0, f"prism images: exit {p.returncode}: {p.stderr.strip()}")
for path, magic in ((png, b"\x89PNG"), (pfm, b"PF\n64 48\n"), (exr, b"\x76\x2f\x31\x01")):
    check(os.path.exists(path) and open(path, "rb").read(len(magic)) == magic, path)
for bad in (["--width", "0"], ["--height", "16385"], ["--integrate", "blend:0"],
            ["--extent", "0,0,0,1"], ["--direct", "maybe"]):
    p = render(os.path.join(models, "slab.gltf"), "-o", png, *bad)
    check(p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, f"{bad}: {p.stderr}")

# A failed GPU allocation (forced by the allocation limit at each of the renderer's sizes of
# allocation; the largest, the 528 x 491 float target and its read-back, are 4.1 MB): exit 1,
# one line, and nothing leaked — the validation layer, on, would report any object left at
# device destruction on stderr.
for limit in ("10000", "1000000", "4000000"):
    env = dict(os.environ, CAUSTICS_VALIDATION="1", CAUSTICS_GPU_ALLOCATION_LIMIT=limit)
    p = subprocess.run([caustics, "render", os.path.join(models, "brilliant.gltf"), "-o", png],
                       capture_output=True, text=True, timeout=300, env=env)
    lines = p.stderr.strip().splitlines()
    check(p.returncode == 1 and len(lines) == 1 and "OUT_OF_DEVICE_MEMORY" in p.stderr,
          f"allocation limit {limit}: exit {p.returncode}, stderr {p.stderr!r}")

finish()
