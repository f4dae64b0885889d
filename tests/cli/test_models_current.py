#!/usr/bin/env python3
"""The committed models are exactly what tools/gemgen writes (deterministic, up to date).

usage: test_models_current.py GEMGEN MODELS_DIR
"""
import filecmp
import os
import subprocess
import sys
import tempfile

gemgen, models = sys.argv[1], sys.argv[2]
with tempfile.TemporaryDirectory() as out:
    subprocess.run([gemgen, out], check=True, stdout=subprocess.DEVNULL)
    written = sorted(f for f in os.listdir(out) if f.endswith((".gltf", ".glb")))
    committed = sorted(f for f in os.listdir(models) if f.endswith((".gltf", ".glb")))
    failed = 0
    if written != committed:
        print(f"FAIL: gemgen writes {written}, models/ holds {committed}", file=sys.stderr)
        failed += 1
    for f in written:
        if f in committed and not filecmp.cmp(os.path.join(out, f), os.path.join(models, f),
                                              shallow=False):
            print(f"FAIL: models/{f} differs from what gemgen writes now", file=sys.stderr)
            failed += 1
    print(f"{len(written) - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)
