#!/usr/bin/python3
"""Markdown tables of the Depth Hints proof from its run folder (prove_depth_hints.sh).

Usage: proof_tables.py WORK_DIR RUN...

A run is a loss or a variant (depth-hints_conf, depth-hints_refmask, depth-hints@MODE: trained
on the hints of hole rule MODE), with ".seedN" for a further seed of the same; runs of one name are shown as mean +- sample standard deviation over
their seeds, then one row per seed. Runs whose evaluation is missing (a cut-short proof) are
left out and named.
"""
import json
import math
import os
import sys

METRICS = ["abs_rel", "sq_rel", "rmse", "rmse_log", "a1", "a2", "a3"]
HEADS = ["abs rel", "sq rel", "RMSE", "RMSE log", "δ<1.25", "δ<1.25²", "δ<1.25³"]


def overall(path, source):
    with open(path) as f:
        for summary in json.load(f)["overall"]:
            if summary["source"] == source:
                return summary
    raise SystemExit(f"{path}: no overall figures for {source}")


def mean_sd(values):
    mean = sum(values) / len(values)
    if len(values) < 2:
        return mean, None
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))


def cell(values, digits=3):
    mean, sd = mean_sd(values)
    return f"{mean:.{digits}f}" if sd is None else f"{mean:.{digits}f} ± {sd:.{digits}f}"


def share(value):
    return "-" if value is None else f"{100 * value:.1f} %"


def describe(name, train):
    """The run's name and what sets it apart."""
    notes = []
    if train.get("mask", "ours") != "ours":
        notes.append(f"--mask {train['mask']}")
    if train.get("min_hint_confidence", 0) > 0:
        notes.append(f"confidence >= {train['min_hint_confidence']}")
    return name + (f" ({', '.join(notes)})" if notes else "")


def run_name(run):
    return run.split(".seed")[0]


def load_run(work, part, run):
    folder = f"{work}/{part}/{run}"
    if not os.path.exists(f"{folder}.eval.json") or not os.path.exists(
            f"{folder}/train_summary.json"):
        return None
    with open(f"{folder}/train_summary.json") as f:
        train = json.load(f)
    epochs = []
    with open(f"{folder}/train_log.jsonl") as f:
        epochs = [json.loads(line) for line in f if line.strip()]
    return {"run": run, "train": train, "epochs": epochs, "eval": f"{folder}.eval.json"}


def thin_shares(r):
    thin = [e.get("thin_hint_used_share", 0) for e in r["epochs"]]
    if not thin or max(thin) == 0:
        return None, None
    return thin[0], thin[-1]


def table(groups, sources):
    header = ["run", "seeds", "pixels"] + HEADS + ["train time", "hint used, start → end"]
    if sources[-1][1] == "thin":
        header.append("hint used on thin, epoch 1 → last")
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for name, runs in groups:
        hinted = runs[0]["train"]["loss"] != "photometric"
        for source, label in sources:
            scores = [overall(r["eval"], source) for r in runs]
            row = [describe(name, runs[0]["train"]) if label == "all" else "", str(len(runs)),
                   label]
            row += [cell([s[m] for s in scores]) for m in METRICS]
            if label == "all":
                row.append(cell([r["train"]["seconds"] / 60 for r in runs], 1) + " min")
                if hinted and runs[0]["train"]["loss"] == "depth-hints":
                    start = mean_sd([r["train"]["hint_used_share_start"] for r in runs])[0]
                    end = mean_sd([r["train"]["hint_used_share_end"] for r in runs])[0]
                    row.append(f"{share(start)} → {share(end)}")
                else:
                    row.append("(always)" if hinted else "-")
                if len(header) > len(row):
                    shares = [thin_shares(r) for r in runs]
                    if hinted and all(s[0] is not None for s in shares):
                        row.append(f"{share(mean_sd([s[0] for s in shares])[0])} → "
                                   f"{share(mean_sd([s[1] for s in shares])[0])}")
                    else:
                        row.append("-")
            else:
                row += [""] * (len(header) - len(row))
            lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def seed_table(groups, sources):
    header = ["run", "seed"] + [f"{label} {h}" for _, label in sources
                                for h in ("abs rel", "RMSE", "δ<1.25")]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for name, runs in groups:
        if len(runs) < 2:
            continue
        for r in runs:
            row = [name, str(r["train"]["seed"])]
            for source, _ in sources:
                s = overall(r["eval"], source)
                row += [f"{s['abs_rel']:.3f}", f"{s['rmse']:.3f}", f"{s['a1']:.3f}"]
            lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines)


def reprojection_curves(groups):
    lines = []
    for name, runs in groups:
        if name not in ("photometric", "depth-hints") and "@" not in name:
            continue
        for r in runs:
            curve = " ".join(f"{e['reprojection']:.3f}" for e in r["epochs"])
            lines.append(f"- {r['run']}: {curve}")
    return "\n".join(lines)


def hint_accuracy(path):
    with open(path) as f:
        accuracy = json.load(f)
    header = ["hints", "pixels", "coverage", "EPE (px)", "bad-1", "bad-3", "abs rel"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for name, parts in accuracy.items():
        for part in ("all", "thin"):
            p = parts[part]
            lines.append("| " + " | ".join(
                [name if part == "all" else "", part, f"{p['coverage']:.3f}", f"{p['epe']:.3f}",
                 f"{p['bad1']:.3f}", f"{p['bad3']:.3f}", f"{p['abs_rel']:.3f}"]) + " |")
    return "\n".join(lines)


def groups_of(work, part, runs, missing):
    groups = {}
    for run in runs:
        r = load_run(work, part, run)
        if r is None:
            missing.append(f"{part}/{run}")
            continue
        groups.setdefault(run_name(run), []).append(r)
    return list(groups.items())


def main():
    work, runs = sys.argv[1], sys.argv[2:]
    missing = []
    real = groups_of(work, "real", runs, missing)
    synth = groups_of(work, "synth", runs, missing)
    if not real and not synth:
        raise SystemExit(f"{work}: no run has been trained and evaluated")
    setting = (real or synth)[0][1][0]["train"]
    steps = {part: groups[0][1][0]["train"]["steps"] for part, groups in
             (("real", real), ("synth", synth)) if groups}
    print(f"Setting: {setting['width']}x{setting['height']}, batch {setting['batch_size']}, "
          + ", ".join(f"{n} steps per {part} run" for part, n in steps.items())
          + f", {setting['torch_threads']} torch thread(s); several seeds: mean ± sample "
          "standard deviation.\n")
    if missing:
        print("Not finished (left out): " + ", ".join(missing) + "\n")
    if real:
        print("Part 1, real KITTI frames (TRAINING images: the 16 pairs trained on, scored on "
              "the frames with LiDAR, Eigen protocol, Garg crop, 80 m cap, stereo scale 5.4):\n")
        modes = sorted({name.split("@")[1] for name, _ in real if "@" in name})
        for mode in ["reference"] + modes:
            suffix = "" if mode == "reference" else f"@{mode}"
            hints = overall(f"{work}/real/hints{suffix}.eval.json", "fused")
            print(f"The hints themselves (--holes {mode}): coverage {hints['coverage']:.3f}, " +
                  ", ".join(f"{h} {hints[m]:.3f}" for m, h in zip(METRICS, HEADS)) + "\n")
        print(table(real, [("network", "all")]))
        print("\n" + seed_table(real, [("network", "all")]))
    if synth:
        print("\nPart 2, synthetic held-out (a street not trained on, exact depth, no crop, 80 m "
              "cap, stereo scale 5.4; thin = pole/sign/bollard pixels only):\n")
        sources = [("network", "all"), ("network thin", "thin")]
        print(table(synth, sources))
        print("\n" + seed_table(synth, sources))
        print("\nTraining reprojection loss per epoch on the synthetic street:\n")
        print(reprojection_curves(synth))
    accuracy = f"{work}/synth/hint_accuracy.json"
    if os.path.exists(accuracy):
        print("\nThe synthetic training street's hints against its exact disparity, by hole rule "
              "(all pixels and thin structures; EPE, bad-1/-3 and abs rel over hinted pixels):\n")
        print(hint_accuracy(accuracy))


if __name__ == "__main__":
    main()
