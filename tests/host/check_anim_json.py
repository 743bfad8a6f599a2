#!/usr/bin/env python3
"""Checks an anim.json written by `roam_host animate` against the documented schema
(docs/animation.md §6) and that the character ended seated on its goal:
python3 check_anim_json.py FILE FRAMES."""
import json
import math
import sys

path, frames = sys.argv[1], int(sys.argv[2])
with open(path) as f:
    anim = json.load(f)
for key in ("fps", "goal", "joint_names", "frames", "events"):
    assert key in anim, f"missing key {key}"
assert anim["fps"] == 30.0, anim["fps"]
goal = anim["goal"]
for key in ("action", "joints", "root", "energy"):
    assert key in goal, f"goal: missing key {key}"
names = anim["joint_names"]
assert len(names) == 27 and names[0] == "Hips", names[:3]
assert [j["name"] for j in goal["joints"]] == names, "goal joints and joint_names agree"
assert len(anim["frames"]) == frames, len(anim["frames"])
for t, frame in enumerate(anim["frames"]):
    joints = frame["joints"]
    assert len(joints) == 27, (t, len(joints))
    assert all(len(p) == 3 and all(math.isfinite(v) for v in p) for p in joints), t
kinds = {"reached_approach", "seated", "lying", "stood_up"}
events = anim["events"]
assert all(set(e) == {"frame", "type"} and e["type"] in kinds and 0 <= e["frame"] <= frames for e in events), events
types = [e["type"] for e in events]
assert types[:2] == ["reached_approach", "seated"], types
assert events[0]["frame"] < events[1]["frame"], events
hips, target = anim["frames"][-1]["joints"][0], goal["joints"][0]["position"]
error = math.dist(hips, target)
assert error < 0.05, f"final hips {error:.3f} m from the goal's"
print(f"anim.json ok: {len(anim['frames'])} frames, events {types} at {[e['frame'] for e in events]}, final hips {100 * error:.1f} cm from the goal")
