#!/usr/bin/env python3
"""Times HintStore.hint() against a bare h5py read of the same chunk, on the images of a store.

  benchmark_reader.py STORE [--max-images N] [--repeats R] [--json]

On the first N done images (default 8): the bare read `store["hints/disparity"][row]` on an
already open dataset, `hint()` at the store's size, and `hint()` at monodepth2's 192x640 with a
flip; each the fastest of R passes (default 5) over the images, printed in wall and CPU milliseconds per
image with the ratio to the bare read. The reader's goal is a
ratio of at most 2; the script reports whether this run met it and always exits 0 after a run.
"""

import argparse
import json
import sys
import time

import h5py

import depth_hints_store

TRAINING_SIZE = (192, 640)


def best_pass(repeats, images, read):
    """(wall, CPU) milliseconds per image of the fastest of `repeats` passes over all images
    (one chunk after another, so HDF5's chunk cache never serves a repeat of the previous
    read). CPU time is this process's: on a shared machine it is the steadier figure."""
    best_wall = best_cpu = float("inf")
    for _ in range(repeats):
        wall, cpu = time.perf_counter(), time.process_time()
        for image in images:
            read(image)
        best_wall = min(best_wall, time.perf_counter() - wall)
        best_cpu = min(best_cpu, time.process_time() - cpu)
    return best_wall * 1e3 / len(images), best_cpu * 1e3 / len(images)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("store")
    parser.add_argument("--max-images", type=int, default=8)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args()
    if args.max_images < 1 or args.repeats < 1:
        parser.error("--max-images and --repeats must be at least 1")

    store = depth_hints_store.HintStore(args.store)
    images = store.images()[:args.max_images]
    if not images:
        print(f"{args.store}: no done image to read", file=sys.stderr)
        return 1
    store.hint(*images[0])  # opens the file and builds the lookup once, as a trainer's first read
    with h5py.File(args.store, "r") as file:
        disparity = file["hints/disparity"]
        height, width = disparity.shape[1:]
        rows = {image: store._row(*image)[0] for image in images}
        timings = {
            "bare h5py chunk read": best_pass(args.repeats, images,
                                              lambda image: disparity[rows[image]]),
            "hint()": best_pass(args.repeats, images, lambda image: store.hint(*image)),
            f"hint(size={TRAINING_SIZE}, flip=True)": best_pass(
                args.repeats, images,
                lambda image: store.hint(*image, size=TRAINING_SIZE, flip=True)),
        }
    bare_wall, bare_cpu = timings["bare h5py chunk read"]
    ratios = {kind: (wall / bare_wall, cpu / bare_cpu) for kind, (wall, cpu) in timings.items()}
    goal_met = max(wall for wall, _ in ratios.values()) <= 2.0
    if args.json:
        print(json.dumps({"store": args.store, "images": len(images), "repeats": args.repeats,
                          "hint_size": [int(height), int(width)],
                          "ms_per_image": {kind: {"wall": wall, "cpu": cpu}
                                           for kind, (wall, cpu) in timings.items()},
                          "ratio_to_bare_read": {kind: {"wall": wall, "cpu": cpu}
                                                 for kind, (wall, cpu) in ratios.items()},
                          "goal_met": goal_met}))
        return 0
    print(f"{args.store}: {len(images)} images of {width}x{height}, fastest of {args.repeats} "
          "passes, milliseconds per image (wall, CPU) and ratio to the bare read")
    for kind, (wall, cpu) in timings.items():
        wall_ratio, cpu_ratio = ratios[kind]
        print(f"  {kind:<36} {wall:8.3f} {cpu:8.3f} ms  {wall_ratio:5.2f}x {cpu_ratio:5.2f}x")
    print(f"goal (hint at most 2x the bare read, wall time): {'met' if goal_met else 'NOT met'} "
          "in this run")
    return 0

if __name__ == "__main__":
    sys.exit(main())
