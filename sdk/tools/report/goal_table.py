#!/usr/bin/env python3
"""Markdown table of roam-goalcheck CSVs (docs/gps-report.md): per seat, the figures of the
seats as they come, the plausibility verdict, and the verdict under a random yaw + shift.
Plausible: roam-goalcheck's "plausible" column, the rule of sdk/seats/goal_metrics.h
(IsPlausibleGoal, HasBackrest)."""
import csv
import sys


def plausible(r):
    return r["plausible"] == "1"


plain = list(csv.DictReader(open(sys.argv[1])))
moved = {r["seat"]: r for r in csv.DictReader(open(sys.argv[2]))}
print("| seat | category | pair chosen | hip clearance (m) | points inside | deepest (m) | lowest sole (m) | facing cos | torso up | ms | plausible | moved: plausible |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in plain:
    hip = r["hip_clearance_m"]
    hip = "none below" if hip == "inf" else f"{float(hip):.3f}"
    m = moved.get(r["seat"])
    print(f"| {r['seat']} | {r['category']} | {r['reference']} | {hip} | {r['points_inside']} | {float(r['max_penetration_m']):.3f} | "
          f"{float(r['lowest_foot_m']):.3f} | {float(r['facing_cos']):.2f} | {float(r['torso_up']):.2f} | {float(r['ms']):.0f} | {'yes' if plausible(r) else '**no**'} | "
          f"{('yes' if plausible(m) else '**no**') if m else '-'} |")
ok = sum(plausible(r) for r in plain)
ok_moved = sum(plausible(r) for r in moved.values())
times = sorted(float(r["ms"]) for r in plain)
print()
print(f"Plausible: **{ok} / {len(plain)}** as the seats come, **{ok_moved} / {len(moved)}** under a random yaw and shift. "
      f"Time per goal pose (encode + solve, 2 threads): median {times[len(times) // 2]:.0f} ms, p90 {times[min(len(times) - 1, len(times) * 9 // 10)]:.0f} ms.")
