#!/usr/bin/python3
"""Plots and the results page of a roam-eval run (docs/results.md).

    /usr/bin/python3 eval_report.py OUT [--publish DOCS]

Reads OUT/summary.json and the CSVs roam-eval wrote there; writes the PNGs and results.md
into OUT, or with --publish into DOCS/results.md and DOCS/images/results/. Needs Debian's
python3-matplotlib (installed by sdk/setup.sh)."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Paper Table 2 (cm): Hip PE, Hand PE, Avg PE; None where the paper has "-".
PAPER = [("NSM (Starke et al. 2019)", 2.01, None, None), ("SAMP (Hassan et al. 2021)", 1.86, None, None),
         ("COUCH (Zhang et al. 2022)", 10.12, 10.47, None), ("ROAM, paper, no blending", 7.30, 21.37, 14.31),
         ("ROAM, paper", 1.33, 4.12, 2.73)]


def rows(out, name):
    with open(os.path.join(out, name)) as f:
        return list(csv.DictReader(f))


def curve_plot(summary, key, xmax, xlabel, title, path):
    steps = summary["curves"]["steps"]
    xs = [xmax * i / steps for i in range(steps + 1)]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for a in summary["ablations"]:
        style = "-" if a["name"] == "full" else "--" if a["name"].startswith("yaw") else "-."
        ax.plot(xs, a[key + "_curve"], style, label=f'{a["name"]} (AUC {a[key + "_auc"]:.3f})', linewidth=2 if a["name"] == "full" else 1)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("fraction of goal poses")
    ax.set_title(title)
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def shape_plot(change, path):
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    panels = [("root_translation_cm", "root translation change (cm)"), ("root_orientation_deg", "root orientation change (deg)"),
              ("joint_position_cm", "root-aligned joint change (cm)")]
    for ax, (key, label) in zip(axes, panels):
        for source, colour in (("procedural", "tab:blue"), ("shared", "tab:orange")):
            for backrest, marker in (("1", "o"), ("0", "x")):
                pts = [(float(r["chamfer_cm"]), float(r[key])) for r in change if r["source"] == source and r["backrest"] == backrest]
                if pts:
                    label = source + ("" if backrest == "1" else ", no backrest")
                    ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=14, c=colour, marker=marker, label=label)
        ax.set_xlabel("Chamfer distance to the reference object (cm)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def rotation_plot(rotation, path):
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    objects = sorted({r["object"] for r in rotation})
    for o in objects:
        pts = [(int(r["angle_deg"]), float(r["joint_mean_cm"])) for r in rotation if r["object"] == o]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", markersize=3, linewidth=1, label=o)
    ax.set_xlabel("object rotation about +Y (deg)")
    ax.set_ylabel("mean joint distance to the turned pose (cm)")
    ax.grid(alpha=0.3)
    if len(objects) <= 10:
        ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def goal_pe_plot(summary, path):
    ours = summary["goal_pe"]["all"]
    labels = [p[0] for p in PAPER] + ["ours, no blending", "ours"]
    values = [[p[1], p[2], p[3]] for p in PAPER] + [[ours[b][k] for k in ("hip", "hand", "avg")] for b in ("no_blending", "blending")]
    fig, ax = plt.subplots(figsize=(8, 4))
    width = 0.27
    for i, name in enumerate(("Hip PE", "Hand PE", "Avg PE")):
        xs = [j + (i - 1) * width for j in range(len(labels))]
        ax.bar(xs, [v[i] if v[i] is not None else 0 for v in values], width, label=name)
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels, rotation=20, ha="right", fontsize=7)
    ax.set_ylabel("cm (lower is better)")
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fmt(v):
    return "–" if v is None else f"{v:.2f}"


def page(summary, images, command):
    run = summary["run"]
    g = summary["goal_pe"]
    s = summary["shape_change"]
    rot = summary["rotation"]
    lines = ["# Results", "",
             "Every table and figure on this page comes from one run of `roam-eval` (sdk/tools/eval_main.cpp),",
             "plotted by `sdk/tools/report/eval_report.py`. The command that made this page:", "",
             "```sh", command, "```", "",
             f"- {run['objects']} unseen objects: {run['procedural']} procedural seats from the test seed split (never trained on) "
             f"and {run['objects'] - run['procedural']} shared real seats; seed {run['seed']}; {run['threads']} solver threads; "
             f"{run['seconds'] / 60:.1f} minutes on the machine it ran on.",
             "- Everything random is drawn from the seed: the run repeats exactly.",
             "- The sitting pairs of the shipped bundle, chosen by each seat's category (`PickReferences`).", "",
             "## Goal distance error (paper Table 2)", "",
             f"{g['all']['blending']['runs']} runs per row: each object's goal pose (full setting), {run['starts']} start(s) "
             "2–4 m away, within ±90° of the seat's front, facing the seat ±30°; the minimum error within 300 frames.", "",
             "| method | Hip PE (cm) | Hand PE (cm) | Avg PE (cm) | settled |", "|---|---|---|---|---|"]
    for name, hip, hand, avg in PAPER:
        lines.append(f"| {name} | {fmt(hip)} | {fmt(hand)} | {fmt(avg)} | – |")
    for source in ("all", "procedural", "shared"):
        if source not in g:
            continue
        for blend, label in (("no_blending", "no blending"), ("blending", "")):
            r = g[source][blend]
            name = f"**ours{', ' + label if label else ''}**" + ("" if source == "all" else f" ({source} only)")
            lines.append(f"| {name} | {r['hip']:.2f} | {r['hand']:.2f} | {r['avg']:.2f} | {100 * r['settled']:.0f} % |")
    lines += ["", f"![Goal PE]({images}/goal_pe.png)", "",
              "Not like for like: the paper's baselines are other systems on other objects; our runtime also steers the",
              "root onto its target (docs/animation.md), which the paper's l-NSM does not.", "",
              "## Ablations: penetration and physical stability (supplementary \"Quantitative Ablation\")", "",
              "Per setting, every object's goal pose. *Penetration*: how deep the capsule body (runtime/gps/body_capsules.h)",
              f"reaches into the seat's mesh; the curve is the fraction of poses within an allowed depth (0–{summary['curves']['penetration_max_cm']:.0f} cm).",
              "*Stability*: the pose as a Bullet ragdoll of the same capsules (sdk/eval/physics_stability.cpp; the feet get soles on the",
              "skeleton's sole line), every joint a ball joint held toward the pose by servo motors, on the seat's static triangle mesh,",
              f"1 s at 240 Hz; the curve is the fraction whose mean joint drift is within the allowed drift (0–{summary['curves']['drift_max_cm']:.0f} cm).",
              "AUC is the area under each curve, divided by its range (1 is best). *Plausible* is the goal-pose report's rule",
              "(sdk/seats/goal_metrics.h, docs/gps-report.md).", "",
              "| setting | what changes | plausible | penetration AUC | median depth (cm) | stability AUC | median drift (cm) | solve median / p90 (ms) |",
              "|---|---|---|---|---|---|---|---|"]
    for a in summary["ablations"]:
        lines.append(f"| `{a['name']}` | {a['description']} | {a['plausible']}/{a['objects']} | {a['penetration_auc']:.3f} | "
                     f"{a['penetration_median_cm']:.1f} | {a['stability_auc']:.3f} | {a['drift_median_cm']:.1f} | "
                     f"{a['solve_ms_median']:.0f} / {a['solve_ms_p90']:.0f} |")
    lines += ["", "Reading the table:",
              "- The capsule body is coarse: its pelvis reaches 16 cm below the hips, where the goal poses keep the hips 8–25 cm",
              "  above the seat, so a seated pose typically overlaps the seat by a few centimetres; the curve shows how many.",
              "- The ragdoll has no balance control. Poses perched on stools and bar stools, with nothing behind them, tip over",
              "  within the second; poses that overlap the seat are pushed out (split impulses, no launch) and drift by the overlap.",
              "- Plausible counts differ from docs/gps-report.md's 36/36: that report lets the solver pick any sitting pair",
              "  (`--any-pair`); here each seat gets its category's pair, as a host that names the category does.", "",
              f"![Penetration AUC]({images}/penetration_auc.png)", "", f"![Stability AUC]({images}/stability_auc.png)", "",
              "## Robustness to shape change (paper Fig. \"scatter\")", "",
              "Each goal pose against its reference pose, both in their object's own frame (footprint centre on the floor, the",
              "backrest-facing front along +Z), against the Chamfer distance between the object and the reference object.", "",
              "| measure | median | Pearson r with the Chamfer distance |", "|---|---|---|",
              f"| Chamfer distance | {s['chamfer_median_cm']:.1f} cm | – |",
              f"| root translation change | {s['root_translation_median_cm']:.1f} cm | {s['pearson_root_translation']:.2f} |",
              f"| root orientation change | {s['root_orientation_median_deg']:.1f}° | {s['pearson_root_orientation']:.2f} |",
              f"| root-aligned joint change | {s['joint_position_median_cm']:.1f} cm | {s['pearson_joint_position']:.2f} |",
              "", "Seats without a backrest (stools, benches: crosses in the figure) have no front to align, so their orientation",
              "change is arbitrary; the large orientation changes are theirs.", "",
              f"![Shape change]({images}/shape_change.png)", "",
              "## Object rotation", "",
              f"{rot['objects']} object(s) turned about +Y every {rot['step_deg']}° and solved again ({rot['solves']} solves): the pose",
              "should turn with the object (SE(3) equivariance). The figure is the mean joint distance between the solved pose and",
              f"the unturned object's pose turned the same way: {rot['joint_mean_cm']:.2f} cm on average, {rot['joint_max_cm']:.2f} cm at most; "
              f"{rot['plausible']}/{rot['solves']} plausible.", "",
              f"![Object rotation]({images}/rotation.png)", "",
              "## Files", "",
              "roam-eval's folder holds the rows behind every figure: `poses.csv` (setting × object), `goal_pe.csv` (runs),",
              "`shape_change.csv`, `rotation.csv` and `summary.json`.", ""]
    return "\n".join(lines)


def main():
    out = sys.argv[1]
    docs = sys.argv[sys.argv.index("--publish") + 1] if "--publish" in sys.argv else None
    summary = json.load(open(os.path.join(out, "summary.json")))
    image_dir = os.path.join(docs, "images", "results") if docs else out
    os.makedirs(image_dir, exist_ok=True)
    curve_plot(summary, "penetration", summary["curves"]["penetration_max_cm"], "allowed penetration (cm)",
               "Non-penetrating goal poses", os.path.join(image_dir, "penetration_auc.png"))
    curve_plot(summary, "stability", summary["curves"]["drift_max_cm"], "allowed mean joint drift (cm)",
               "Stable goal poses (Bullet, 1 s at 240 Hz)", os.path.join(image_dir, "stability_auc.png"))
    shape_plot(rows(out, "shape_change.csv"), os.path.join(image_dir, "shape_change.png"))
    rotation_plot(rows(out, "rotation.csv"), os.path.join(image_dir, "rotation.png"))
    goal_pe_plot(summary, os.path.join(image_dir, "goal_pe.png"))
    md_path = os.path.join(docs, "results.md") if docs else os.path.join(out, "results.md")
    with open(md_path, "w") as f:
        f.write(page(summary, "images/results" if docs else ".", summary["run"]["command"]))
    print(f"wrote {md_path} and 5 plots in {image_dir}")


if __name__ == "__main__":
    main()
