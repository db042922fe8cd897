#!/usr/bin/python3
"""The hints' own accuracy against the synthetic generator's exact disparity, on all pixels and on
thin structures (the generator's thin_mask_0X), for stores of a synthetic drive made at the
images' size (prove_depth_hints.sh makes them).

Usage: hint_accuracy.py KITTI_ROOT NAME=STORE[@MIN_CONFIDENCE] ...

Prints one JSON object: per NAME and pixel set ("all", "thin"), pooled over the store's done rows:
pixels, coverage (share with a hint), epe (mean |d - d_true| in px over hinted pixels), bad1 and
bad3 (share of hinted pixels off by more than 1 / 3 px) and abs_rel (mean |z - z_true| / z_true of
the depth). With @MIN_CONFIDENCE, hints whose stored confidence is below it count as holes, as the
trainer's --min-hint-confidence does.
"""
import json
import os
import sys

import h5py
import numpy as np
from PIL import Image


def read_png(path):
    try:
        return np.array(Image.open(path))
    except OSError as error:
        raise SystemExit(f"{path}: cannot read: {error}")


def score(root, store_path, min_confidence):
    sums = {part: dict(pixels=0, hinted=0, abs_err=0.0, bad1=0, bad3=0, abs_rel=0.0)
            for part in ("all", "thin")}
    with h5py.File(store_path, "r") as store:
        index = store["index"]
        sequences = index["sequence"].asstr()[:]
        frames, sides, status = index["frame"][:], index["side"][:], index["status"][:]
        has_confidence = "confidence" in store["hints"]
        if min_confidence > 0 and not has_confidence:
            raise SystemExit(f"{store_path}: no /hints/confidence to threshold")
        for row in range(len(frames)):
            if status[row] != 1:
                continue
            side = "02" if sides[row] in (b"l", "l") else "03"
            stem = f"{int(frames[row]):010d}.png"
            folder = os.path.join(root, sequences[row])
            truth = read_png(os.path.join(folder, f"disparity_{side}", stem)) / 256.0
            thin = read_png(os.path.join(folder, f"thin_mask_{side}", stem)) > 0
            raw = store["hints/disparity"][row].astype(np.float64)
            if raw.shape != truth.shape:
                raise SystemExit(f"{store_path}: row {row} is {raw.shape}, its truth {truth.shape}"
                                 " (make the store at the images' size)")
            hinted = raw > 0
            if min_confidence > 0:
                hinted &= store["hints/confidence"][row] >= min_confidence
            disparity = raw / 16.0
            for part, where in (("all", np.ones_like(hinted)), ("thin", thin)):
                s = sums[part]
                used = hinted & where & (truth > 0)
                s["pixels"] += int((where & (truth > 0)).sum())
                s["hinted"] += int(used.sum())
                err = np.abs(disparity[used] - truth[used])
                s["abs_err"] += float(err.sum())
                s["bad1"] += int((err > 1).sum())
                s["bad3"] += int((err > 3).sum())
                # depth = f b / d, so |z - z_true| / z_true = |d_true / d - 1|
                s["abs_rel"] += float(np.abs(truth[used] / disparity[used] - 1).sum())
    result = {}
    for part, s in sums.items():
        n = max(s["hinted"], 1)
        result[part] = dict(pixels=s["pixels"], coverage=s["hinted"] / max(s["pixels"], 1),
                            epe=s["abs_err"] / n, bad1=s["bad1"] / n, bad3=s["bad3"] / n,
                            abs_rel=s["abs_rel"] / n)
    return result


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    root = sys.argv[1]
    out = {}
    for arg in sys.argv[2:]:
        name, _, spec = arg.partition("=")
        # A store's name may hold '@' itself: only a number after the last one is a threshold.
        path, at, threshold = spec.rpartition("@")
        if not at or not threshold.isdigit():
            path, threshold = spec, ""
        out[name] = score(root, path, int(threshold) if threshold else 0)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
