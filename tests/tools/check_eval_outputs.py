#!/usr/bin/python3
"""Checks a roam-eval output folder (docs/results.md): every file is there and consistent.

    check_eval_outputs.py DIR OBJECTS STARTS

OBJECTS: how many objects the run had; STARTS: Goal PE starts per object. Exits non-zero
with a message on the first problem."""
import csv
import json
import os
import sys


def fail(message):
    print("check_eval_outputs: " + message)
    sys.exit(1)


def rows(path):
    if not os.path.exists(path):
        fail(f"missing {path}")
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    out, objects, starts = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    summary = json.load(open(os.path.join(out, "summary.json")))
    ablations = summary["ablations"]
    if [a["name"] for a in ablations][:1] != ["full"] or len(ablations) != 10:
        fail(f"expected 10 ablations with 'full' first, got {[a['name'] for a in ablations]}")
    steps = summary["curves"]["steps"]
    for a in ablations:
        for key in ("penetration", "stability"):
            curve = a[key + "_curve"]
            if len(curve) != steps + 1 or any(curve[i] > curve[i + 1] for i in range(steps)):
                fail(f"{a['name']}: the {key} curve is not {steps + 1} non-decreasing fractions")
            if not 0.0 <= a[key + "_auc"] <= 1.0 or not 0.0 <= curve[-1] <= 1.0:
                fail(f"{a['name']}: {key} AUC or fraction outside [0, 1]")
        if a["objects"] != objects:
            fail(f"{a['name']}: {a['objects']} objects, expected {objects}")
    poses = rows(os.path.join(out, "poses.csv"))
    if len(poses) != 10 * objects:
        fail(f"poses.csv has {len(poses)} rows, expected {10 * objects}")
    pe = rows(os.path.join(out, "goal_pe.csv"))
    if len(pe) != 2 * objects * starts:
        fail(f"goal_pe.csv has {len(pe)} rows, expected {2 * objects * starts}")
    for r in pe:
        for k in ("hip_pe_cm", "hand_pe_cm", "avg_pe_cm"):
            if not 0.0 <= float(r[k]) < 500.0:
                fail(f"goal_pe.csv: {k} = {r[k]} for {r['object']}")
    runs = summary["goal_pe"]["all"]["blending"]["runs"]
    if runs != objects * starts:
        fail(f"summary Goal PE over {runs} runs, expected {objects * starts}")
    if len(rows(os.path.join(out, "shape_change.csv"))) != objects:
        fail("shape_change.csv: one row per object expected")
    rotation = rows(os.path.join(out, "rotation.csv"))
    if len(rotation) != summary["rotation"]["solves"] or not rotation:
        fail("rotation.csv does not match the summary")
    for png in ("penetration_auc", "stability_auc", "shape_change", "rotation", "goal_pe"):
        path = os.path.join(out, png + ".png")
        if not os.path.exists(path):
            fail(f"missing {path}")
        with open(path, "rb") as f:
            head = f.read(8)
        if head != b"\x89PNG\r\n\x1a\n" or os.path.getsize(path) < 10000:
            fail(f"{path} is not a plotted PNG")
    page = open(os.path.join(out, "results.md")).read()
    for text in ("| ROAM, paper | 1.33 | 4.12 | 2.73 |", "| ROAM, paper, no blending | 7.30 | 21.37 | 14.31 |", "| **ours** |",
                 "`joint_optimisation`", "penetration_auc.png", "roam-eval"):
        if text not in page:
            fail(f"results.md lacks {text!r}")
    print(f"check_eval_outputs: {out} is complete ({objects} objects, {len(poses)} goal poses, {len(pe)} approach runs)")


if __name__ == "__main__":
    main()
