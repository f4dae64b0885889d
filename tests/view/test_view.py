"""caustics view end to end, under Xvfb: screenshots, scripted input, drops, timings.

usage: test_view.py CAUSTICS MODELS_DIR TEST_DATA_DIR WORK_DIR

Every run must exit 0 with no validation message (CAUSTICS_VALIDATION=1 comes from meson).
Image comparisons are coarse and stated where they are made."""
import json
import os
import struct
import subprocess
import sys
import zlib

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import check, finish  # noqa: E402

exe, models, data, work = (os.path.abspath(a) for a in sys.argv[1:5])
brilliant = os.path.join(models, "brilliant.gltf")


def run(args, timeout=300):
    p = subprocess.run([exe, "view", *args], cwd=work, capture_output=True, text=True, timeout=timeout)
    check(p.returncode == 0, f"view {' '.join(args)}: exit {p.returncode}: {p.stderr.strip()}")
    check("validation" not in p.stderr.lower(), f"validation messages: {p.stderr.strip()}")
    return p


def script(name, text):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def timings(name):
    with open(os.path.join(work, name)) as f:
        t = json.load(f)
    return t, {fr["frame"]: fr for fr in t["frames"]}


def read_png(name):
    """8-bit RGB or RGBA, non-interlaced PNG -> (width, height, [(r, g, b)] rows top first)."""
    with open(os.path.join(work, name), "rb") as f:
        raw = f.read()
    assert raw[:8] == b"\x89PNG\r\n\x1a\n", name
    pos, idat = 8, b""
    while pos < len(raw):
        n, kind = struct.unpack(">I4s", raw[pos:pos + 8])
        body = raw[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), name
        elif kind == b"IDAT":
            idat += body
    ch = 3 if colour == 2 else 4
    data_ = zlib.decompress(idat)
    stride, prev, rows, p = w * ch, bytearray(w * ch), [], 0
    for _ in range(h):
        f, line = data_[p], bytearray(data_[p + 1:p + 1 + stride])
        p += 1 + stride
        for i in range(stride):
            a = line[i - ch] if i >= ch else 0
            b, c = prev[i], (prev[i - ch] if i >= ch else 0)
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                e = a + b - c
                pa, pb, pc = abs(e - a), abs(e - b), abs(e - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[k * ch:k * ch + 3]) for k in range(w)])
        prev = line
    return w, h, rows


def linear(v):
    v /= 255.0
    return v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4


LIN = [linear(v) for v in range(256)]


def blocks(rows, size):
    """Mean linear RGB of each size × size block."""
    h, w = len(rows), len(rows[0])
    out = {}
    for by in range(0, h - size + 1, size):
        for bx in range(0, w - size + 1, size):
            acc = [0.0, 0.0, 0.0]
            for y in range(by, by + size):
                for x in range(bx, bx + size):
                    for c in range(3):
                        acc[c] += LIN[rows[y][x][c]]
            out[(bx, by)] = [a / (size * size) for a in acc]
    return out


def chroma_match(ref, img, size=16):
    """Share of the reference's coloured blocks (mean linear r+g+b > 0.05 and (max − min) /
    sum > 0.2) where img's block is as bright within a factor 2 and its chromaticity rgb / sum
    is within 0.1 (each component)."""
    rb, ib = blocks(ref, size), blocks(img, size)
    coloured = [k for k, v in rb.items() if sum(v) > 0.05 and (max(v) - min(v)) / sum(v) > 0.2]
    good = 0
    for k in coloured:
        r, i = rb[k], ib[k]
        bright = 0.5 * sum(r) < sum(i) < 2.0 * sum(r)
        if bright and max(abs(r[c] / sum(r) - i[c] / sum(i)) for c in range(3)) < 0.1:
            good += 1
    return len(coloured), good / max(len(coloured), 1)


def mean_abs_diff(a, b, y0=0):
    n = total = 0
    for ra, rb in zip(a[y0:], b[y0:]):
        for pa, pb in zip(ra, rb):
            total += sum(abs(pa[c] - pb[c]) for c in range(3))
            n += 3
    return total / max(n, 1)


def count(rows, pred, y0=0, y1=None, x1=None):
    return sum(1 for row in rows[y0:y1] for p in row[:x1] if pred(p))


top = ["--top", "--gem", "off", "--direct", "off", "--overlay", "off"]

# ---- size: --frames N --screenshot, and a scripted resize --------------------------------
run([brilliant, "--size", "320x200", "--frames", "3", "--screenshot", "size.png"])
w, h, _ = read_png("size.png")
check((w, h) == (320, 200), f"screenshot size {w}x{h}, want 320x200")
s = script("resize.txt", "1 screenshot before_resize.png\n2 resize 200 150\n8 screenshot after_resize.png\n")
run([brilliant, "--size", "320x240", "--script", s])
check(read_png("before_resize.png")[:2] == (320, 240), "size before the resize")
check(read_png("after_resize.png")[:2] == (200, 150), "size after the resize")

# ---- caustic colours where the headless render has them ----------------------------------
# Same trace, same fitted extent (square image, square plane texture), seen from straight
# above: per 16 × 16 block, the chromaticity must agree where the render is coloured.
subprocess.run([exe, "render", brilliant, "--width", "256", "--height", "256", "--direct", "off",
                "-o", os.path.join(work, "render.png")], check=True, timeout=300)
run([brilliant, "--size", "256x256", "--plane-size", "256", *top, "--frames", "2",
     "--screenshot", "view_top.png"])
_, _, ref = read_png("render.png")
_, _, img = read_png("view_top.png")
n, share = chroma_match(ref, img)
check(n >= 20, f"the render has {n} coloured blocks, want >= 20")
check(share >= 0.9, f"{share:.2f} of the coloured blocks match in colour, want >= 0.9")
# The caustic is symmetric about the light's plane of incidence (image rows), not across it.
n_flip, share_flip = chroma_match(ref, [row[::-1] for row in img])
check(share_flip < 0.5, f"a mirrored view still matches ({share_flip:.2f}): the measure is blind")

# ---- a scripted light move changes the caustic; nothing else re-traces -------------------
s = script("light.txt", "1 screenshot light0.png\n2 light 25 0\n5 screenshot light1.png\n"
                        "6 screenshot light2.png\n")
run([brilliant, "--size", "256x256", "--plane-size", "256", *top, "--script", s,
     "--timings", "light.json"])
_, _, l0 = read_png("light0.png")
_, _, l1 = read_png("light1.png")
_, _, l2 = read_png("light2.png")
check(mean_abs_diff(l0, l1) > 2.0, f"light move: mean |diff| {mean_abs_diff(l0, l1):.2f} <= 2")
check(mean_abs_diff(l1, l2) == 0.0, "an unchanged frame differs from the one before")
_, fr = timings("light.json")
check(fr[2]["retraced"] and fr[2]["reintegrated"], "the light move re-traced and re-integrated")
check(not any(fr[k]["retraced"] or fr[k]["reintegrated"] for k in (1, 3, 4, 5, 6)),
      "frames without a light move re-traced or re-integrated")

# ---- the interactive path (the benchmark's): a moving light is traced a frame ahead -------
# The benchmark moves the light a step per frame from light_first_frame to idle_first_frame
# (its summary says which). Each light frame starts the trace of its direction on a worker
# thread and shows the one before; the first shows nothing new, and the first idle frame
# shows the last direction.
p = run([brilliant, "--size", "320x240", "--bench", "--timings", "bench.json"])
summary = json.loads([line for line in p.stdout.splitlines() if line.startswith("{")][-1])
light, idle = summary["light_first_frame"], summary["idle_first_frame"]
_, fr = timings("bench.json")
check(idle - light >= 10, f"the benchmark moves the light for {idle - light} frames")
check(not fr[light]["retraced"] and not fr[light]["drawn"],
      f"the first light frame waits: {fr[light]}")
check(all(fr[k]["retraced"] and fr[k]["reintegrated"] and fr[k]["drawn"]
          for k in range(light + 1, idle + 1)),
      "every later light frame, and the first idle one, shows the direction traced before it")
check(not any(fr[k]["retraced"] for k in range(idle + 1, idle + 15)), "an idle frame re-traced")

# ---- camera-only motion: drawn, never re-traced or re-integrated; light: once ------------
s = script("camera.txt", "1 orbit 20 5\n2 pan 0.05 0.02\n3 zoom 2\n4 key UP\n5 light 5 0\n"
                         "6 light 5 0\n6 light 5 2\n6 key LEFT\n7 redraw\n")
run([brilliant, "--size", "320x240", "--script", s, "--timings", "camera.json"])
_, fr = timings("camera.json")
for k in (1, 2, 3, 4, 7):
    check(fr[k]["drawn"] and not fr[k]["retraced"] and not fr[k]["reintegrated"],
          f"camera or exposure frame {k}: {fr[k]}")
for k in (5, 6):
    check(fr[k]["drawn"] and fr[k]["retraced"] and fr[k]["reintegrated"], f"light frame {k}")
check(fr[0]["retraced"], "the first frame traces")

# ---- keys through the script path --------------------------------------------------------
s = script("keys.txt", "1 key EQUAL\n2 key M\n3 key RIGHT_BRACKET\n4 key P\n"
                       "5 screenshot nohelp.png\n6 key H\n7 screenshot help.png\n8 key MINUS\n")
run([brilliant, "--size", "640x480", "--script", s, "--timings", "keys.json"])
_, fr = timings("keys.json")
check(fr[1]["retraced"] and fr[1]["wavelengths"] == 4, f"= raises N: {fr[1]}")
check(fr[2]["reintegrated"] and not fr[2]["retraced"] and fr[2]["mode"] == "discrete",
      f"M switches to discrete without a re-trace: {fr[2]}")
check(fr[3]["retraced"] and fr[3]["depth"] == 9, f"] raises the depth: {fr[3]}")
check(fr[4]["retraced"], "P re-traces (polarisation)")
check(fr[8]["wavelengths"] == 3, "- lowers N")
_, _, nohelp = read_png("nohelp.png")
_, _, helped = read_png("help.png")
white = lambda p: min(p) > 220
more = count(helped, white, 100, 460) - count(nohelp, white, 100, 460)
check(more > 2000, f"H shows the help: {more} more white pixels, want > 2000")

# ---- drops: a bad file shows its error and keeps the scene; a good one loads -------------
bad = os.path.join(data, "hostile", "not_json.gltf")
s = script("drop.txt", f"1 screenshot drop0.png\n2 drop {bad}\n3 screenshot drop1.png\n"
                       f"4 drop {os.path.join(models, 'prism.gltf')}\n6 screenshot drop2.png\n")
p = run([brilliant, "--size", "320x320", "--top", "--script", s, "--timings", "drop.json"])
check("not_json.gltf" in p.stderr, f"the bad file's error on stderr: {p.stderr.strip()}")
_, _, d0 = read_png("drop0.png")
_, _, d1 = read_png("drop1.png")
_, _, d2 = read_png("drop2.png")
red = lambda q: q[0] > 200 and q[1] < 130 and q[2] < 130
check(count(d1, red, 50, 100) > 50 and count(d0, red, 50, 100) == 0,
      "the error is shown in red under the readout")
check(mean_abs_diff(d0, d1, 110) == 0.0, "the scene changed after a bad drop")
check(mean_abs_diff(d0, d2, 110) > 1.0, "the dropped prism did not replace the brilliant")
t, fr = timings("drop.json")
check(not fr[2]["retraced"], "a bad drop re-traced")
check(fr[4]["retraced"] and t["scene"].endswith("prism.gltf"), "the good drop loaded")

# A file that loads but that the tracer refuses (a point light) is bad too: the scene stays.
untraceable = os.path.join(data, "hostile", "point_light.gltf")
s = script("drop_point.txt", f"1 screenshot point0.png\n2 drop {untraceable}\n"
                             f"4 screenshot point1.png\n")
p = run([brilliant, "--size", "320x320", "--top", "--script", s,
         "--timings", "drop_point.json"])
check("point light" in p.stderr, f"the refusal on stderr: {p.stderr.strip()}")
_, _, q0 = read_png("point0.png")
_, _, q1 = read_png("point1.png")
check(mean_abs_diff(q0, q1, 110) == 0.0, "an untraceable drop replaced the scene")
t, fr = timings("drop_point.json")
check(t["scene"].endswith("brilliant.gltf") and not fr[2]["retraced"],
      "an untraceable drop was loaded")

# ---- the plane hides what lies beyond it -------------------------------------------------
# A receiving plane above the gem (whose top is below y = 0.02) stands between the eye and the
# gem: drawn with or without the gem, the picture must be the same. The viewer skips the
# plane's depth test only when no line of sight can cross it; skipping it here would draw the
# gem over the plane. Twice: level with its normal towards the eye, and tilted with its normal
# away from the eye (the eye on the plane's negative side).
for name, plane in (("level", "y=0.02"), ("tilted", "-0.3,-1,0,-0.02")):
    for g in ("on", "off"):
        run([brilliant, "--plane", plane, "--size", "320x240", "--overlay", "off", "--gem", g,
             "--frames", "3", "--screenshot", f"beyond_{name}_{g}.png"])
    _, _, beyond_on = read_png(f"beyond_{name}_on.png")
    _, _, beyond_off = read_png(f"beyond_{name}_off.png")
    check(beyond_on == beyond_off, f"a gem beyond the {name} plane shows through it")
# And in front of the plane (the default scene), the gem does show.
for g in ("on", "off"):
    run([brilliant, "--size", "320x240", "--overlay", "off", "--gem", g, "--frames", "3",
         "--screenshot", f"front_{g}.png"])
_, _, front_on = read_png("front_on.png")
_, _, front_off = read_png("front_off.png")
check(front_on != front_off, "the gem in front of the plane is not drawn")

finish()
