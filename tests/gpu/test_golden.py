#!/usr/bin/env python3
"""Golden image of the default scene: `caustics render` of models/brilliant.gltf (analytic,
N = 3, direct light off) at 132×123 against tests/data/golden/brilliant.pfm.

Metric: relative L2 of linear RGB, ‖render − golden‖₂ / ‖golden‖₂ ≤ 2e-3, and the same total
luminous flux to 1e-3. The renderer is deterministic (its sample jitter is a hash of the pixel),
so on one driver the images agree to float rounding; the tolerance leaves room for another
conformant driver's rounding, not for a different picture. When the renderer changes on
purpose, look at the new image, then rewrite the golden with --update and say in the commit
why the new one is right.

usage: test_golden.py CAUSTICS MODELS_DIR GOLDEN.pfm OUT_DIR [--update]
"""
import os
import struct
import subprocess
import sys

caustics, models, golden, out = sys.argv[1:5]
update = "--update" in sys.argv[5:]
ARGS = ["--direct", "off", "--width", "132", "--height", "123"]


def read_pfm(path):
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = f.read()
    fmt = ("<" if scale < 0 else ">") + "f" * (3 * w * h)
    return w, h, struct.unpack(fmt, data[: 12 * w * h])


path = os.path.join(out, "golden_render.pfm")
env = dict(os.environ, CAUSTICS_VALIDATION="1")
p = subprocess.run([caustics, "render", os.path.join(models, "brilliant.gltf"), *ARGS,
                    "--pfm", golden if update else path], capture_output=True, text=True, env=env,
                   timeout=300)
if p.returncode != 0:
    print(f"FAIL: render exit {p.returncode}: {p.stderr.strip()}", file=sys.stderr)
    print("0 passed, 1 failed")
    sys.exit(1)
if update:
    print(f"wrote {golden}")
    sys.exit(0)
w, h, img = read_pfm(path)
gw, gh, ref = read_pfm(golden)
failed = 0
if (w, h) != (gw, gh):
    print(f"FAIL: size {w}x{h}, golden {gw}x{gh}", file=sys.stderr)
    failed += 1
else:
    diff = sum((a - b) ** 2 for a, b in zip(img, ref)) ** 0.5
    norm = sum(b * b for b in ref) ** 0.5
    rel = diff / norm
    lum = lambda v: sum(0.2126 * v[k] + 0.7152 * v[k + 1] + 0.0722 * v[k + 2]
                        for k in range(0, len(v), 3))
    flux_rel = abs(lum(img) / lum(ref) - 1)
    print(f"relative L2 {rel:.3g} (limit 2e-3), flux {flux_rel:.3g} (limit 1e-3)")
    if not rel <= 2e-3:
        print("FAIL: the render differs from the golden image", file=sys.stderr)
        failed += 1
    if not flux_rel <= 1e-3:
        print("FAIL: the render's flux differs from the golden image's", file=sys.stderr)
        failed += 1
print(f"{2 - failed} passed, {failed} failed")
sys.exit(1 if failed else 0)
