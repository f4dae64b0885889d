#!/usr/bin/env python3
"""Spectral behaviour of `caustics render` on the prism (validation on):

* No dispersion: with dispersion 0, three samples (the N = 3 wavelengths, forced with
  --lambdas) render as one sample does — relative L2 of linear RGB ≤ 1e-4 — and the caustic
  is white under D65: in every pixel brighter than 5 % of the peak, (max − min) / luminance of
  its RGB ≤ 1e-3 (the samples' D65 colours sum to white within 5e-4).
* Smoothness: along the discrete image's brightest row, from the rainbow's red end to its
  blue end (the outermost pixels brighter than 1 % of the row's peak whose red or blue channel
  exceeds 1.5 times both others), discrete N = 3 leaves gaps — pixels under 1 % of the peak on
  that span — where analytic N = 3 has none: the integral fills the spectrum between samples.

usage: test_render_spectrum.py CAUSTICS MODELS_DIR OUT_DIR
"""
import json
import os
import struct
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

caustics, models, out = sys.argv[1:4]
prism = os.path.join(models, "prism.gltf")


def render(name, *args):
    pfm, stats = os.path.join(out, name + ".pfm"), os.path.join(out, name + ".json")
    env = dict(os.environ, CAUSTICS_VALIDATION="1")
    p = subprocess.run([caustics, "render", prism, "--direct", "off", "--pfm", pfm, "--stats",
                        stats, *args], capture_output=True, text=True, timeout=300, env=env)
    check(p.returncode == 0, f"{name}: exit {p.returncode}: {p.stderr.strip()}")
    with open(pfm, "rb") as f:
        assert f.readline().strip() == b"PF"
        w, h = map(int, f.readline().split())
        f.readline()
        rgb = struct.unpack("<" + "f" * (3 * w * h), f.read()[: 12 * w * h])
    return w, h, rgb, json.load(open(stats))


def luminance(rgb, k):
    return 0.2126 * rgb[3 * k] + 0.7152 * rgb[3 * k + 1] + 0.0722 * rgb[3 * k + 2]


# --- no dispersion: N = 3 equals N = 1, and white
box = ["--extent", "-0.01,-0.02,0.03,0.02"]
w, h, one, _ = render("spectrum_d0_n1", "--dispersion", "0", "--wavelengths", "1", *box)
_, _, three, s3 = render("spectrum_d0_n3", "--dispersion", "0", "--lambdas",
                         "446.6666666667,580,713.3333333333", *box)
check(s3["traced_samples"] == 3, "three samples traced")
diff = sum((a - b) ** 2 for a, b in zip(one, three)) ** 0.5
norm = sum(a * a for a in one) ** 0.5
print(f"dispersion 0: N = 3 against N = 1, relative L2 {diff / norm:.3g}")
check(norm > 0 and diff <= 1e-4 * norm, "dispersion 0: N = 3 differs from N = 1")
peak = max(luminance(three, k) for k in range(w * h))
spread = max((max(three[3 * k:3 * k + 3]) - min(three[3 * k:3 * k + 3])) / luminance(three, k)
             for k in range(w * h) if luminance(three, k) > 0.05 * peak)
print(f"dispersion 0: largest (max - min) / luminance {spread:.3g}")
check(spread <= 1e-3, "dispersion 0: the caustic is not white")

# --- smoothness along the rainbow, both modes on the same extent
w, h, disc, sd = render("spectrum_discrete", "--integrate", "discrete")
extent = ["--extent", ",".join(map(str, sd["extent"]))]
_, _, anal, _ = render("spectrum_analytic", *extent)


def gaps(rgb, where=None):
    """Gap pixels along the rainbow; where = (row, span) found on the discrete image."""
    row = where[0] if where else max(range(h), key=lambda j: sum(luminance(rgb, j * w + i)
                                                                  for i in range(w)))
    lum = [luminance(rgb, row * w + i) for i in range(w)]
    top = max(lum)
    def dominant(i, channel):
        c = rgb[3 * (row * w + i):3 * (row * w + i) + 3]
        return lum[i] > 0.01 * top and c[channel] > 1.5 * max(c[(channel + 1) % 3],
                                                             c[(channel + 2) % 3])
    if where is None:
        # from the red end of the spectrum to its blue end
        reds = [i for i in range(w) if dominant(i, 0)]
        blues = [i for i in range(w) if dominant(i, 2)]
        span = (reds[0], blues[-1]) if blues[-1] > reds[0] else (blues[0], reds[-1])
    else:
        span = where[1]
    top = max(lum[span[0]:span[1] + 1])
    return (row, span), sum(1 for i in range(span[0], span[1] + 1) if lum[i] < 0.01 * top)


where, discrete_gaps = gaps(disc)
_, analytic_gaps = gaps(anal, where)
span = where[1]
print(f"rainbow columns {span[0]}..{span[1]}: gaps {discrete_gaps} px discrete, "
      f"{analytic_gaps} px analytic")
check(discrete_gaps > 10, "discrete N = 3 shows no gap (the test would not see one)")
check(analytic_gaps == 0, "analytic N = 3 leaves gaps in the rainbow")

finish()
