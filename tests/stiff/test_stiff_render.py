#!/usr/bin/env python3
"""Stiff and extreme cases through `caustics render` (validation on), 128 x 96 pixels.

For every case: exit 0, no non-finite pixel, the stats' balance entering = exit + absorbed +
cut off to 1e-12, and with the direct light off the image flux (sum of Y x pixel area) within
[extent_flux (1 - tol), (extent_flux + partial_flux) (1 + tol)], tol = 3 % (pixels of ~1e-4 of
the extent against polygons of a few pixels; the gpu suite's render_models holds the 0.5 %).
Cases: n = 1, 1 + 1e-9, 4; dispersion 0, 1e-9, 5; light at 89.99 deg and at 1e-6 rad to the
plane; N = 1 and N = 1000; depth 64 with no flux cut-off; each mode on the strongest case.

n = 1 with the direct light on: the caustic is the light that went straight through, so the
plane is lit uniformly, shadow included: every pixel's luminance equals the direct irradiance
to 1e-4 (float accumulation), its shadow's edge too, since the shadow and the caustic's flat
polygons are both deposited by exact pixel coverage.

The same cube at 1e-4 m and 1e4 m scale, 1e6 m from the origin (tests/fuzz/seeds): rendered over
the scaled extent, the images equal the 1 cm cube's pixel by pixel (irradiance does not depend
on scale): relative L2 difference under 1e-3.

usage: test_stiff_render.py CAUSTICS MODELS_DIR SEEDS_DIR OUT_DIR
"""
import json
import math
import os
import struct
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

caustics, models, seeds, out = sys.argv[1:5]
os.makedirs(out, exist_ok=True)
cube = os.path.join(models, "cube.gltf")


def render(name, scene, *args):
    stats, pfm = os.path.join(out, name + ".json"), os.path.join(out, name + ".pfm")
    env = dict(os.environ, CAUSTICS_VALIDATION="1")
    p = subprocess.run([caustics, "render", scene, "--width", "128", "--height", "96",
                        "--stats", stats, "--pfm", pfm, *args],
                       capture_output=True, text=True, timeout=300, env=env)
    check(p.returncode == 0, f"{name}: exit {p.returncode}: {p.stderr.strip()}")
    if p.returncode != 0:
        return None, None
    s = json.load(open(stats))
    balance = s["entering_flux"] - s["exit_flux"] - s["absorbed_flux"] - s["cutoff_flux"]
    check(abs(balance) <= 1e-12 * s["entering_flux"], f"{name}: balance {balance}")
    check(s["nonfinite_pixels"] == 0, f"{name}: {s['nonfinite_pixels']} non-finite pixels")
    return s, read_pfm(pfm)


def read_pfm(path):
    data = open(path, "rb").read()
    head = data.split(b"\n", 3)
    w, h = map(int, head[1].split())
    vals = struct.unpack(f"<{w * h * 3}f", head[3][:w * h * 12])
    return w, h, vals


def luminance(img):
    w, h, v = img
    return [0.2126 * v[3 * i] + 0.7152 * v[3 * i + 1] + 0.0722 * v[3 * i + 2] for i in range(w * h)]


def bracket(name, s, img, tol=0.03):
    lo = s["extent_flux"] * (1 - tol)
    hi = (s["extent_flux"] + s["partial_flux"]) * (1 + tol)
    check(lo <= s["image_flux"] <= hi, f"{name}: image_flux {s['image_flux']:.6g} outside "
          f"[{lo:.6g}, {hi:.6g}]")
    print(f"{name:22s} image/extent - 1 = {s['image_flux'] / s['extent_flux'] - 1:+.4f} "
          f"(partial {s['partial_flux'] / s['extent_flux']:.3f}), plane/entering "
          f"{s['plane_flux'] / s['entering_flux']:.6f}, max {max(luminance(img)):.4g}, "
          f"{s['total_ms']:.0f} ms")


g = math.radians(89.99)
cases = {
    "ior1": ["--ior", "1"],
    "ior1+1e-9": ["--ior", "1.000000001"],
    "ior4": ["--ior", "4"],
    "dispersion0": ["--dispersion", "0", "--wavelengths", "7"],
    "dispersion1e-9": ["--dispersion", "1e-9", "--wavelengths", "7"],
    "dispersion5": ["--ior", "2.42", "--dispersion", "5", "--wavelengths", "7"],
    "grazing89.99": ["--light-dir", f"{math.sin(g)},{-math.cos(g)},0"],
    "plane1e-6": ["--light-dir", "1,-1e-6,0"],
    "N1": ["--wavelengths", "1"],
    "N1000": ["--dispersion", "0.5", "--wavelengths", "1000"],
    "depth64": ["--depth", "64", "--min-flux", "0"],
    "discrete": ["--ior", "2.42", "--dispersion", "5", "--integrate", "discrete"],
    "blend8": ["--ior", "2.42", "--dispersion", "5", "--integrate", "blend:8"],
}
for name, args in cases.items():
    s, img = render(name, cube, "--direct", "off", *args)
    if s:
        bracket(name, s, img)
        if name == "ior1":
            check(abs(s["plane_flux"] / s["entering_flux"] - 1) <= 1e-12, "ior 1: plane flux")

# n = 1 with the direct light: uniform irradiance.
s, img = render("ior1_direct", cube, "--ior", "1")
if s:
    e = s["direct_irradiance"]
    y = luminance(img)
    off = sorted(abs(v - e) / e for v in y)
    edge = sum(1 for v in off if v > 1e-3)
    mean = sum(off) / len(off)
    check(off[-1] <= 1e-4,
          f"ior 1 with direct light: worst deviation {off[-1]:.3g}, {edge} pixels off by more "
          "than 1e-3")
    print(f"ior 1, direct on: median |Y - E|/E {off[len(off) // 2]:.2g}, mean {mean:.2g}, {edge} "
          f"of {len(y)} pixels (the shadow's edge) off by > 1e-3, worst {off[-1]:.3g}")

# Same caustic up to scale.
ref, ref_img = render("scale_ref", cube, "--direct", "off")
if ref:
    x0, z0, x1, z1 = ref["extent"]
    for seed, k, (tx, tz) in (("cube_tiny_far", 1e-2, (1e6, -1e6)), ("cube_huge", 1e6, (0, 0))):
        ext = f"{tx + k * x0!r},{tz + k * z0!r},{tx + k * x1!r},{tz + k * z1!r}"
        s, img = render(seed, os.path.join(seeds, seed + ".gltf"), "--direct", "off",
                        "--extent", ext)
        if not s:
            continue
        a, b = luminance(ref_img), luminance(img)
        num = math.sqrt(sum((p - q) ** 2 for p, q in zip(a, b)))
        den = math.sqrt(sum(p * p for p in a))
        check(num <= 1e-3 * den, f"{seed}: relative L2 {num / den:.3g} against the 1 cm cube")
        check(abs(s["plane_flux"] / (k * k) / ref["plane_flux"] - 1) <= 1e-6, f"{seed}: flux")
        print(f"{seed:22s} relative L2 against the 1 cm cube {num / den:.2g}, plane flux / "
              f"scale^2 - ref {s['plane_flux'] / (k * k) / ref['plane_flux'] - 1:+.2g}")

finish()
