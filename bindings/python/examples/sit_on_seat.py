#!/usr/bin/python3
"""A character walks up to a seat and sits on it, through the Python binding.

  /usr/bin/python3 bindings/python/examples/sit_on_seat.py [--mesh SEAT.obj] [--bundle B.roam]
      [--distance 2.5] [--angle 20] [--frames 300] [--points 2000] [--seed 1] [--quiet]

Reads the OBJ's `v` / `f` lines, samples a point cloud on its triangles (area-weighted, fixed
seed), asks for a sitting goal pose, puts a character `--distance` m in front of the seat,
and steps it at 30 Hz with roam_character_interact, printing the hips every frame. Exits 0 once
the character is seated (the ROAM_EVENT_SEATED event, then mode HOLDING), 1 otherwise.
"""
import argparse
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))  # bindings/python: the roam package

import roam  # noqa: E402

SOURCE_ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))


def default_mesh():
    sdk = os.environ.get("ROAM_SDK_DIR", os.path.join(SOURCE_ROOT, "sdk"))
    return os.path.join(sdk, "data", "seats", "blendswap-cc-0-antiquechair.obj")


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    parser.add_argument("--mesh", default=default_mesh())
    parser.add_argument("--bundle", default=roam.default_bundle_path())
    parser.add_argument("--distance", type=float, default=2.5, help="start distance in front of the seat (m)")
    parser.add_argument("--angle", type=float, default=20.0, help="start direction off the seat's front (degrees)")
    parser.add_argument("--frames", type=int, default=300)
    parser.add_argument("--points", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--quiet", action="store_true", help="no per-frame lines")
    args = parser.parse_args(argv)
    if not args.bundle:
        sys.exit("no model bundle: pass --bundle or set ROAM_BUNDLE")

    vertices, triangles = roam.mesh.load_obj(args.mesh)
    points = roam.mesh.sample_surface(vertices, triangles, args.points, seed=args.seed)
    print("seat %s: %d vertices, %d triangles -> %d points, %.2f x %.2f x %.2f m" % (
        os.path.basename(args.mesh), len(vertices), len(triangles), len(points), *(points.max(0) - points.min(0))))

    events = []

    def on_event(character, event, frame, log):
        log.append((event, frame))

    with roam.Context(args.bundle) as ctx:
        seat = ctx.create_object(points)
        started = time.perf_counter()
        goal = ctx.submit_goal(seat, "sit").wait(timeout_ms=120000)
        if goal is None:
            print("the goal pose did not finish in 120 s")
            return 1
        print("goal pose (%s) in %.0f ms: hips at %s, energy %.4f" % (
            goal.reference_name, 1000 * (time.perf_counter() - started), fmt(goal.hips), goal.energy))

        # The seat faces +Z: start on an arc in front of it, facing it.
        a = math.radians(args.angle)
        x, z = args.distance * math.sin(a), args.distance * math.cos(a)
        walker = ctx.create_character((x, 0.0, z), yaw=math.atan2(-x, -z), event_callback=on_event, user_data=events)
        walker.interact(goal, seat)
        seated_frame = None
        for frame in range(args.frames):
            ctx.step(1.0 / roam.RUNTIME_FPS)
            pose = walker.get_pose()
            if not args.quiet:
                print("frame %3d  hips %s  %s" % (frame, fmt(pose.hips), walker.get_state().mode.name.lower()))
            if seated_frame is None and any(event == roam.EventType.SEATED for event, _ in events):
                seated_frame = frame
            if seated_frame is not None and frame >= seated_frame + 10:
                break
        state = walker.get_state()
        error = float(((walker.get_pose().hips - goal.hips) ** 2).sum() ** 0.5)
        print("events: %s" % ", ".join("%s@%d" % (e.name.lower(), f) for e, f in events))
        if seated_frame is not None and state.mode == roam.CharacterMode.HOLDING:
            print("seated at frame %d (mode %s, hips %.1f cm from the goal)" % (seated_frame, state.mode.name, 100 * error))
            return 0
        print("not seated after %d frames (mode %s)" % (args.frames, state.mode.name))
        return 1


def fmt(v):
    return "(%+.3f, %+.3f, %+.3f)" % tuple(float(x) for x in v)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
