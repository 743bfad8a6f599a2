"""roam: Python binding of the ROAM SDK's C ABI (plugin_api/roam.h), over cffi in API mode.

    import roam
    with roam.Context(roam.default_bundle_path()) as ctx:
        chair = ctx.create_object(points)                 # (N, 3) numpy array, metres, Y up
        goal = ctx.submit_goal(chair, "sit").wait()       # GoalResult: world_positions (27, 3), ...
        walker = ctx.create_character((0.0, 0.0, 2.5), yaw=3.14159)
        walker.interact(goal, chair)
        for _ in range(300):
            ctx.step(1 / roam.RUNTIME_FPS)
        print(walker.get_state().mode)                     # CharacterMode.HOLDING

The raw cffi objects are roam.ffi and roam.lib (every roam_* function and roam_*_default()
helper of the header). Threads: see roam.context's docstring; in short, any Python thread may
call into a context, one at a time (the binding locks), callbacks run inside step() / pump().
Functions that take no context (version(), result_string()) are callable from any thread.
"""
import os

from ._native import ffi, lib
from .character import Character, CharacterState, HostSkeleton, OccupancyMap, Pose
from .context import (CANONICAL_JOINT_COUNT, MAX_JOINTS, Clip, ClipInfo, Context, GoalReference, GoalResult,
                      GoalTicket, SeatObject, Skeleton)
from .enums import (Action, CharacterMode, EventType, ExportFormat, LogItem, LogLevel, MotionFormat, Result,
                    SeatCategory)
from .errors import RoamError, result_string
from . import mesh

ABI_VERSION = lib.ROAM_ABI_VERSION  # the header's, compiled into the extension
RUNTIME_FPS = lib.ROAM_RUNTIME_FPS
OBJECT_MIN_POINTS = lib.ROAM_OBJECT_MIN_POINTS
OBJECT_MAX_POINTS = lib.ROAM_OBJECT_MAX_POINTS


def unpack_version(v):
    """(major, minor, patch) of a packed ROAM_MAKE_VERSION value. Any thread."""
    v = int(v)
    return (v >> 22, (v >> 12) & 0x3FF, v & 0xFFF)


def version():
    """roam_get_version() as (major, minor, patch): the library's ABI version. Any thread."""
    return unpack_version(lib.roam_get_version())


def default_bundle_path():
    """The shipped model bundle: $ROAM_BUNDLE, else sdk/models/roam_default.roam of this source
    tree, else $ROAM_SDK_DIR/models/roam_default.roam; None when none exists."""
    candidates = [os.environ.get("ROAM_BUNDLE")]
    here = os.path.dirname(os.path.abspath(__file__))
    candidates.append(os.path.join(here, "..", "..", "..", "sdk", "models", "roam_default.roam"))
    if os.environ.get("ROAM_SDK_DIR"):
        candidates.append(os.path.join(os.environ["ROAM_SDK_DIR"], "models", "roam_default.roam"))
    for path in candidates:
        if path and os.path.isfile(path):
            return os.path.normpath(path)
    return None


__all__ = [
    "ffi", "lib", "Context", "SeatObject", "GoalTicket", "GoalResult", "GoalReference", "Clip", "ClipInfo", "Skeleton",
    "Character", "CharacterState", "Pose", "HostSkeleton", "OccupancyMap", "RoamError", "Result", "LogLevel",
    "LogItem", "Action", "SeatCategory", "EventType", "CharacterMode", "MotionFormat", "ExportFormat", "mesh",
    "version", "unpack_version", "result_string", "default_bundle_path", "ABI_VERSION", "RUNTIME_FPS",
    "OBJECT_MIN_POINTS", "OBJECT_MAX_POINTS", "CANONICAL_JOINT_COUNT", "MAX_JOINTS",
]
