#!/usr/bin/env python3
"""Checks a pose.json written by `roam_host goal` against the documented schema (docs/gps.md)
and that the pose sits on the given seat placement: python3 check_pose_json.py FILE SEAT_HEIGHT TY."""
import json
import math
import sys

path, seat_height, ty = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
with open(path) as f:
    pose = json.load(f)
for key in ("action", "joints", "root", "energy", "iterations", "milliseconds"):
    assert key in pose, f"missing key {key}"
assert pose["action"] in ("sit", "lie")
joints = pose["joints"]
assert len(joints) == 27, len(joints)
names = [j["name"] for j in joints]
assert joints[0]["parent"] is None
for j in joints:
    assert set(j) >= {"name", "parent", "position", "rotation"}, j.keys()
    assert j["parent"] is None or j["parent"] in names
    assert len(j["position"]) == 3 and len(j["rotation"]) == 4
    assert all(math.isfinite(v) for v in j["position"] + j["rotation"])
    assert abs(math.sqrt(sum(v * v for v in j["rotation"])) - 1.0) < 1e-3, "rotations are unit quaternions"
assert pose["root"]["translation"] == joints[0]["position"]
assert pose["root"]["rotation"] == joints[0]["rotation"]
assert pose["iterations"] > 0 and pose["milliseconds"] > 0 and math.isfinite(pose["energy"])
hips_above_floor = joints[0]["position"][1] - ty
assert seat_height < hips_above_floor < seat_height + 0.25, f"hips {hips_above_floor} m above the floor"
print(f"pose.json ok: {len(joints)} joints, hips {hips_above_floor:.3f} m above the floor")
