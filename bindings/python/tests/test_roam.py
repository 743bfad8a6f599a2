"""The Python binding against the real library: cdef = header, errors, goals, characters,
callbacks and lifetimes. Run by ctest (python.pytest) with ROAM_PYTHON_BUILD / ROAM_BUNDLE set."""
import gc
import math
import os
import re
import shutil
import subprocess
import threading
import time
import weakref

import numpy as np
import pytest

import build_roam_cffi
import roam
from roam import ffi, lib
from conftest import CHAIR_OBJ, HEADER

DT = 1.0 / roam.RUNTIME_FPS


def header_text():
    with open(HEADER, encoding="utf-8") as f:
        return f.read()


def grid_points(n=400, seed=3):
    """A box-ish cloud (no seat needed where only object creation is tested)."""
    rng = np.random.default_rng(seed)
    return (rng.random((n, 3)) * [0.5, 0.9, 0.5] - [0.25, 0.0, 0.25]).astype(np.float32)


# ---- the cdef is the header ---------------------------------------------------------------------

def test_every_roam_api_function_and_inline_helper_is_in_lib():
    text = header_text()
    api = build_roam_cffi.api_function_names(text)
    inline = build_roam_cffi.inline_function_names(text)
    assert len(api) >= 30 and len(set(api)) == len(api)
    assert len(inline) >= 15
    missing = [name for name in api + inline if not hasattr(lib, name)]
    assert missing == []
    # And nothing ROAM-ish in lib that the header does not declare (beyond its constants/enums).
    extra = [n for n in dir(lib) if n.startswith("roam_") and callable(getattr(lib, n)) and n not in api + inline]
    assert extra == []


def test_the_header_declares_exactly_what_libroam_exports():
    library = os.environ.get("ROAM_LIBRARY")
    nm = shutil.which("nm")
    if not library or not nm:
        pytest.skip("needs ROAM_LIBRARY (set by ctest) and nm")
    out = subprocess.run([nm, "-D", "--defined-only", library], check=True, capture_output=True, text=True).stdout
    exported = sorted(line.split()[-1] for line in out.splitlines() if line.split()[-1].startswith("roam_"))
    assert exported == sorted(build_roam_cffi.api_function_names(header_text()))


def test_struct_sizes_from_cffi_equal_the_compilers():
    text = header_text()
    defaults = build_roam_cffi.inline_function_names(text)
    checked = []
    for name in defaults:
        value = getattr(lib, name)()
        c_type = name[: -len("_default")]
        assert ffi.typeof(value) is ffi.typeof(c_type), name
        assert ffi.sizeof(c_type) == value.struct_size, c_type  # struct_size is the C compiler's sizeof
        checked.append(c_type)
    assert "roam_goal_result" in checked and "roam_pose" in checked and len(checked) == len(defaults)
    # Every typedef'd struct of the header is known to cffi with a layout the compiler verified.
    structs = set(re.findall(r"typedef struct (roam_\w+) \{", build_roam_cffi.strip_comments(text)))
    for s in structs:
        assert ffi.sizeof(s) > 0
    for handle in ("roam_clip", "roam_object", "roam_goal_reference", "roam_goal_ticket", "roam_character"):
        assert ffi.sizeof(handle) == 4


SYNTHETIC_HEADER = r"""
#ifndef X_H_
#define X_H_
#include <stdint.h>
#if defined(_WIN32)
#  define ROAM_API __declspec(dllexport)
#else
#  define ROAM_API __attribute__((visibility("default")))
#endif
#ifdef __cplusplus
#  define ROAM_ZERO_INIT {}
#else
#  define ROAM_ZERO_INIT {0}
#endif
#ifdef __cplusplus
extern "C" {
#endif
#define ROAM_MAKE(a, b) \
  (((uint32_t)(a) << 8) | (uint32_t)(b))
#define ROAM_V ROAM_MAKE(1, 2)   /* an expression: filled in by the compiler */
#define ROAM_N 4u                // a literal: kept
#define ROAM_F 2.5f
typedef struct roam_t { uint32_t struct_size; float v[ROAM_N]; } roam_t;
static inline roam_t roam_t_default(void) {
  roam_t t = ROAM_ZERO_INIT;
  if (ROAM_N) { t.struct_size = (uint32_t)sizeof(roam_t); }
  return t;
}
ROAM_API int roam_f(const roam_t* t);
#ifdef __cplusplus
}
#endif
#endif
"""


def test_the_cdef_derivation_rules_on_a_synthetic_header():
    import cffi
    cdef = build_roam_cffi.header_cdef(SYNTHETIC_HEADER)
    lines = [line.strip() for line in cdef.splitlines() if line.strip()]
    assert "#define ROAM_V ..." in lines and "#define ROAM_N 4" in lines
    assert "static const float ROAM_F;" in lines
    assert "roam_t roam_t_default(void);" in lines and "int roam_f(const roam_t* t);" in lines
    for gone in ("ROAM_API", "extern", "ROAM_ZERO_INIT", "ROAM_MAKE", "X_H_", "{0}", "return", "/*", "//"):
        assert gone not in cdef, gone
    ffi_check = cffi.FFI()
    ffi_check.cdef(cdef)  # pycparser accepts it
    assert ffi_check.sizeof("roam_t") == 20
    assert build_roam_cffi.api_function_names(SYNTHETIC_HEADER) == ["roam_f"]
    assert build_roam_cffi.inline_function_names(SYNTHETIC_HEADER) == ["roam_t_default"]
    for bad in ("#pragma once\n", "#if ROAM_N > 1\n#endif\n", "#define ROAM_S \"text\"\n", "#ifdef X\n"):
        with pytest.raises(build_roam_cffi.HeaderError):
            build_roam_cffi.header_cdef(bad)


def test_defaults_carry_struct_size_and_abi_version_and_zeros_elsewhere():
    desc = lib.roam_context_desc_default()
    assert desc.abi_version == lib.ROAM_ABI_VERSION == roam.ABI_VERSION
    for name in build_roam_cffi.inline_function_names(header_text()):
        value = getattr(lib, name)()
        raw = bytes(ffi.buffer(ffi.addressof(value)))
        assert value.struct_size == ffi.sizeof(value)
        for field_name, field in ffi.typeof(value).fields:  # field by field: padding is not compared
            if field_name in ("struct_size", "abi_version"):
                continue
            size = ffi.sizeof(field.type)
            assert raw[field.offset:field.offset + size] == bytes(size), (name, field_name)


def test_constants_versions_and_result_strings():
    assert roam.RUNTIME_FPS == pytest.approx(30.0)
    assert (roam.OBJECT_MIN_POINTS, roam.OBJECT_MAX_POINTS) == (64, 1000000)
    assert roam.CANONICAL_JOINT_COUNT == 27 and roam.MAX_JOINTS == 64
    major, minor, _ = roam.version()
    assert (major, minor) == roam.unpack_version(roam.ABI_VERSION)[:2]
    assert roam.result_string(roam.Result.ERROR_PARSE).startswith("ROAM_ERROR_PARSE")
    assert roam.Result.ERROR_CANCELLED == lib.ROAM_ERROR_CANCELLED == -13
    assert roam.Action.SIT == 1 and roam.SeatCategory.ANY == 0 and roam.EventType.SEATED == 2
    assert roam.CharacterMode.HOLDING == lib.ROAM_CHARACTER_HOLDING


def test_raw_abi_rejects_a_foreign_struct_size_and_a_newer_header():
    out = ffi.new("roam_context **")
    desc = ffi.new("roam_context_desc *")
    desc[0] = lib.roam_context_desc_default()
    desc.struct_size -= 4
    assert lib.roam_context_create(desc, out) == lib.ROAM_ERROR_STRUCT_SIZE and out[0] == ffi.NULL
    desc[0] = lib.roam_context_desc_default()
    desc.abi_version = lib.roam_get_version() + (1 << 22)
    assert lib.roam_context_create(desc, out) == lib.ROAM_ERROR_VERSION_MISMATCH


# ---- errors ----------------------------------------------------------------------------------------

def test_no_bundle_means_unsupported():
    with roam.Context() as ctx:
        with pytest.raises(roam.RoamError) as e:
            ctx.create_object(grid_points())
        assert e.value.code == lib.ROAM_ERROR_UNSUPPORTED and e.value.name == "ROAM_ERROR_UNSUPPORTED"


def test_missing_bundle_file_raises_with_the_loggers_reason(tmp_path):
    with pytest.raises(roam.RoamError) as e:
        roam.Context(str(tmp_path / "nope.roam"))
    assert e.value.code < 0 and e.value.function == "roam_context_create"
    assert "nope.roam" in e.value.message


def test_nan_point_cloud_is_invalid_argument(ctx):
    points = grid_points()
    points[10, 1] = np.nan
    with pytest.raises(roam.RoamError) as e:
        ctx.create_object(points)
    assert e.value.code == roam.Result.ERROR_INVALID_ARGUMENT
    assert e.value.name == "ROAM_ERROR_INVALID_ARGUMENT" and e.value.function == "roam_object_create"
    assert e.value.message and e.value.message == ctx.last_error()


def test_too_few_points_is_invalid_argument_and_64_are_enough(ctx):
    with pytest.raises(roam.RoamError) as e:
        ctx.create_object(grid_points(63))
    assert e.value.code == lib.ROAM_ERROR_INVALID_ARGUMENT
    ctx.create_object(grid_points(64)).destroy()
    with pytest.raises(roam.RoamError) as e:
        ctx.create_object(np.zeros((0, 3), np.float32))
    assert e.value.code == lib.ROAM_ERROR_INVALID_ARGUMENT
    with pytest.raises(ValueError):
        ctx.create_object(np.zeros((100, 2), np.float32))  # a shape error never reaches C


def test_an_exception_in_the_logger_surfaces_after_the_call_that_logged():
    seen = []

    def logger(level, item, message):
        seen.append((level, item))
        if level == roam.LogLevel.ERROR:
            raise ZeroDivisionError("logger saw " + message)

    with roam.Context(logger=logger) as ctx:
        assert seen == [(roam.LogLevel.INFO, roam.LogItem.CONTEXT_CREATED)]
        with pytest.raises(ZeroDivisionError, match="logger saw .*roam_step: dt") as e:
            ctx.step(0.0)  # ROAM_ERROR_INVALID_ARGUMENT, logged as an error
        assert any("also failed: roam_step: ROAM_ERROR_INVALID_ARGUMENT" in note and "dt must be" in note
                   for note in e.value.__notes__)
        assert seen[-1] == (roam.LogLevel.ERROR, roam.LogItem.INVALID_ARGUMENT)
        ctx.step(DT)  # the context carries on


def test_stale_handles_after_destroy_are_invalid_handle(ctx):
    obj = ctx.create_object(grid_points())
    obj.destroy()
    with pytest.raises(roam.RoamError) as e:
        obj.destroy()
    assert e.value.code == lib.ROAM_ERROR_INVALID_HANDLE
    with pytest.raises(roam.RoamError) as e:
        ctx.submit_goal(obj)
    assert e.value.code == lib.ROAM_ERROR_INVALID_HANDLE
    walker = ctx.create_character((0.0, 0.0, 2.0))
    walker.destroy()
    with pytest.raises(roam.RoamError) as e:
        walker.get_state()
    assert e.value.code == lib.ROAM_ERROR_INVALID_HANDLE


def test_points_are_used_in_place_with_their_stride_and_float64_is_converted(ctx):
    xyzw = np.empty((500, 4), np.float32)
    xyzw[:, :3] = grid_points(500)
    xyzw[:, 3] = np.nan  # read only if the stride were ignored
    ctx.create_object(xyzw[:, :3]).destroy()  # point_stride = 16, no copy
    contiguous = xyzw[:, :3].copy()
    contiguous[7, 0] = np.inf
    with pytest.raises(roam.RoamError):
        ctx.create_object(contiguous)
    ctx.create_object(grid_points(300).astype(np.float64)).destroy()
    ctx.create_object(grid_points(300).tolist()).destroy()


# ---- goal poses --------------------------------------------------------------------------------------

def test_goal_pose_on_the_bundled_chair_is_finite_with_hips_above_the_floor(chair_goal, chair_points):
    g = chair_goal
    assert g.ok and g.status == roam.Result.OK and g.action == roam.Action.SIT and g.message == ""
    assert g.joint_count == 27
    assert g.world_positions.shape == (27, 3) and g.local_rotations.shape == (27, 4)
    assert g.world_rotations.shape == (27, 4) and g.world_positions.dtype == np.float32
    for a in (g.world_positions, g.local_rotations, g.world_rotations, g.root_translation):
        assert np.isfinite(a).all()
    np.testing.assert_allclose(np.linalg.norm(g.local_rotations, axis=1), 1.0, atol=1e-3)
    np.testing.assert_allclose(g.hips, g.root_translation, atol=1e-5)
    lo, hi = chair_points.min(0), chair_points.max(0)
    assert 0.25 < g.hips[1] < 1.0  # above the floor, around seat height
    assert lo[0] - 0.1 < g.hips[0] < hi[0] + 0.1 and lo[2] - 0.2 < g.hips[2] < hi[2] + 0.2
    assert g.world_positions[:, 1].min() > -0.05  # nothing below the floor
    assert g.iterations > 0 and g.milliseconds > 0 and len(g.stage_energy) >= 1 and g.reference_name


def test_ticket_poll_wait_cancel_release(ctx, chair):
    ticket = ctx.submit_goal(chair, "sit", seed=7)
    first = ticket.poll()
    assert first is None or first.ok  # usually still queued or running
    ticket.cancel()
    ticket.cancel()  # idempotent
    try:
        result = ticket.wait(30000)
        assert result.ok  # it finished before the cancel reached it
    except roam.RoamError as e:
        assert e.code == lib.ROAM_ERROR_CANCELLED and e.goal_result.status == roam.Result.ERROR_CANCELLED
    ticket.release()
    with pytest.raises(roam.RoamError) as e:
        ticket.poll()
    assert e.value.code == lib.ROAM_ERROR_INVALID_HANDLE


def test_goal_callback_gets_ticket_result_and_user_data_even_when_fire_and_forget(ctx, chair):
    calls = []
    token = object()
    kept = ctx.submit_goal(chair, "sit", callback=lambda t, r, u: calls.append((t, r, u)), user_data=token)
    # A second request whose ticket we drop at once: the context keeps it until its callback fired.
    ctx.submit_goal(chair, "sit", seed=2, callback=lambda t, r, u: calls.append((t, r, u)), user_data="second")
    gc.collect()
    kept.wait(60000)
    for _ in range(600):
        ctx.pump()
        if len(calls) == 2:
            break
        time.sleep(0.05)
    assert len(calls) == 2
    by_user = {id(u): (t, r) for t, r, u in calls}
    t, r = by_user[id(token)]
    assert t is kept and r.ok and r.world_positions.shape == (27, 3)
    assert "second" in [u for _, _, u in calls]
    assert ctx.pump() == 0  # each ticket fires once
    walker = ctx.create_character((-1.0, 0.0, 2.5))
    walker.interact(kept, chair)  # a finished ticket works where a GoalResult does
    walker.destroy()
    kept.release()


def test_an_exception_in_a_goal_callback_surfaces_from_pump(ctx, chair):
    def boom(ticket, result, user):
        raise ValueError("from the goal callback: %s" % user)

    ticket = ctx.submit_goal(chair, "sit", callback=boom, user_data="u1")
    ticket.wait(60000)
    with pytest.raises(ValueError, match="from the goal callback: u1"):
        ctx.pump()
    assert ctx.pump() == 0  # the process and the context carry on
    ticket.release()


# ---- characters ------------------------------------------------------------------------------------------

def test_a_character_steps_and_its_pose_changes(ctx):
    walker = ctx.create_character((0.0, 0.0, 0.0), yaw=0.0)
    ctx.step(DT)
    before = walker.get_pose()
    assert before.joint_count == 27 and before.model_positions.shape == (27, 3)
    assert before.local_rotations.shape == (27, 4) and np.isfinite(before.model_positions).all()
    walker.set_control(move_direction=(0.0, 0.0, 1.0), speed=1.2)
    for _ in range(45):
        ctx.step(DT)
    after = walker.get_pose()
    state = walker.get_state()
    assert np.abs(after.model_positions - before.model_positions).max() > 0.05
    assert after.hips[2] - before.hips[2] > 0.3  # walked toward +Z
    assert state.frame >= 45 and state.mode == roam.CharacterMode.CONTROLLED
    np.testing.assert_allclose(state.hips, after.hips, atol=1e-4)
    walker.destroy()


def test_interact_sits_on_the_chair_then_stands_up_with_events_and_user_data(ctx, chair, chair_goal):
    events, poses = [], []
    token = {"name": "walker"}
    walker = ctx.create_character(
        (0.6, 0.0, 2.4), yaw=math.atan2(-0.6, -2.4),
        pose_callback=lambda c, p, u: poses.append((c, p.hips.copy(), u)),
        event_callback=lambda c, e, f, u: events.append((c, e, f, u)), user_data=token)
    walker.interact(chair_goal, chair)
    steps = 0
    while steps < 300 and roam.EventType.SEATED not in [e for _, e, _, _ in events]:
        ctx.step(DT)
        steps += 1
    assert [e for _, e, _, _ in events] == [roam.EventType.REACHED_APPROACH, roam.EventType.SEATED]
    assert all(c is walker and u is token for c, _, _, u in events)
    assert len(poses) == steps and all(c is walker and u is token for c, _, u in poses)
    assert walker.get_state().mode in (roam.CharacterMode.SETTLING, roam.CharacterMode.HOLDING)
    assert np.linalg.norm(walker.get_pose().hips - chair_goal.hips) < 0.1
    walker.stand_up()
    for _ in range(300):
        ctx.step(DT)
        if events[-1][1] == roam.EventType.STOOD_UP:
            break
    assert events[-1][1] == roam.EventType.STOOD_UP
    with pytest.raises(roam.RoamError) as e:
        walker.stand_up()  # not sitting any more
    assert e.value.code == lib.ROAM_ERROR_INVALID_ARGUMENT
    walker.destroy()


def test_interact_with_an_unfinished_or_failed_goal_is_rejected(ctx, chair):
    walker = ctx.create_character((0.0, 0.0, 2.0))
    empty = roam.GoalResult(lib.roam_goal_result_default())
    with pytest.raises(roam.RoamError) as e:
        walker.interact(empty, chair)
    assert e.value.code == lib.ROAM_ERROR_INVALID_ARGUMENT
    with pytest.raises(roam.RoamError) as e:
        ctx.step(0.0)
    assert e.value.code == lib.ROAM_ERROR_INVALID_ARGUMENT
    walker.destroy()


def test_an_exception_in_a_pose_callback_surfaces_from_step_without_crashing(ctx):
    seen = []

    def bad(character, pose, user):
        seen.append(user)
        raise KeyError("pose callback failed")

    walker = ctx.create_character((3.0, 0.0, 3.0), pose_callback=bad, user_data=41)
    try:
        with pytest.raises(KeyError, match="pose callback failed"):
            ctx.step(DT)
        with pytest.raises(KeyError):
            ctx.step(DT)  # still registered, still caught, the process lives on
        assert seen == [41, 41]
    finally:
        walker.destroy()
    ctx.step(DT)  # nothing pending any more


def test_a_callback_that_calls_back_into_its_context_gets_runtime_error(ctx):
    walker = ctx.create_character((-3.0, 0.0, 3.0), pose_callback=lambda c, p, u: c.get_state())
    try:
        with pytest.raises(RuntimeError, match="inside a callback"):
            ctx.step(DT)
    finally:
        walker.destroy()


def test_a_character_dropped_inside_a_callback_is_destroyed_after_the_step(ctx):
    others = [ctx.create_character((4.0, 0.0, 4.0))]
    stale = ffi.new("roam_character *", [others[0].id])

    queued = []

    def drop(character, pose, user):
        if others:
            others.clear()
            gc.collect()  # the finaliser runs inside roam_step: its destroy must wait for the step
            queued.append(len(ctx._deferred))

    walker = ctx.create_character((-4.0, 0.0, -4.0), pose_callback=drop)
    try:
        ctx.step(DT)
        assert queued == [1] and ctx._deferred == []  # queued inside, done right after
        state = ffi.new("roam_character_state *")
        state[0] = lib.roam_character_state_default()
        with ctx._lock:
            assert lib.roam_character_get_state(ctx._ptr, stale[0], state) == lib.ROAM_ERROR_INVALID_HANDLE
    finally:
        walker.destroy()


def test_skeleton_and_recorded_clip_round_trip(ctx, tmp_path):
    skeleton = ctx.skeleton()
    assert skeleton.joint_count == 27 and skeleton.parents[0] == -1
    assert all(skeleton.parents[i] < i for i in range(1, 27)) and all(skeleton.names)
    walker = ctx.create_character((5.0, 0.0, -5.0))
    walker.set_control(move_direction=(1.0, 0.0, 0.0), speed=1.0)
    roots, rotations = [], []
    for _ in range(12):
        ctx.step(DT)
        pose = walker.get_pose()
        roots.append(pose.root_translation)
        rotations.append(pose.local_rotations)
    clip = ctx.create_clip(np.array(roots), np.array(rotations))
    info = clip.info()
    assert info.frame_count == 12 and info.fps == pytest.approx(roam.RUNTIME_FPS)
    np.testing.assert_allclose(clip.get_pose(5).root_translation, roots[5], atol=1e-4)
    out = tmp_path / "walk.gltf"
    clip.export(str(out))
    assert out.stat().st_size > 1000
    clip.destroy()
    walker.destroy()


# ---- lifetimes ----------------------------------------------------------------------------------------------

def test_objects_keep_their_context_alive_and_gc_collects_all(bundle, chair_points):
    log = []
    ctx = roam.Context(bundle, logger=lambda level, item, message: log.append(item))
    assert roam.LogItem.CONTEXT_CREATED in log
    context_ref = weakref.ref(ctx)
    seat = ctx.create_object(chair_points)
    walker = ctx.create_character((0.0, 0.0, 2.5), yaw=math.pi, event_callback=lambda *a: None)
    del ctx
    gc.collect()
    assert context_ref() is not None  # held by the seat and the walker
    walker.context.step(DT)  # still works
    walker.set_control(move_direction=(0, 0, -1), speed=0.5)
    walker.context.step(DT)
    assert walker.get_state().frame >= 1
    seat2 = seat.context.create_object(chair_points[::2])
    assert roam.LogItem.CONTEXT_DESTROYED not in log
    del seat, walker, seat2
    gc.collect()
    assert context_ref() is None
    assert log[-1] == roam.LogItem.CONTEXT_DESTROYED  # destroyed once, after everything it owned


def test_close_makes_owned_objects_dead_but_harmless(bundle):
    ctx = roam.Context(bundle)
    obj = ctx.create_object(grid_points())
    walker = ctx.create_character((0.0, 0.0, 1.0), pose_callback=lambda *a: None)
    ctx.close()
    ctx.close()  # idempotent
    with pytest.raises(roam.RoamError) as e:
        obj.destroy()
    assert e.value.code == lib.ROAM_ERROR_INVALID_HANDLE and "closed" in e.value.message
    with pytest.raises(roam.RoamError):
        walker.get_pose()
    del obj, walker
    gc.collect()


def test_two_threads_share_a_context_one_call_at_a_time(ctx):
    errors = []

    def worker(seed):
        try:
            for k in range(8):
                ctx.create_object(grid_points(200, seed * 100 + k)).destroy()
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=worker, args=(s,)) for s in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []


def test_mesh_sampling_is_area_weighted_and_deterministic():
    v, t = roam.mesh.load_obj(CHAIR_OBJ)
    assert v.shape == (4990, 3) and t.shape == (9904, 3)
    a = roam.mesh.sample_surface(v, t, 1000, seed=5)
    b = roam.mesh.sample_surface(v, t, 1000, seed=5)
    assert a.dtype == np.float32 and a.shape == (1000, 3) and np.array_equal(a, b)
    assert (a.min(0) >= v.min(0) - 1e-5).all() and (a.max(0) <= v.max(0) + 1e-5).all()
    # Two triangles, one with 9x the area of the other: about 90 % of the samples land on it.
    square_v = np.array([[0, 0, 0], [3, 0, 0], [0, 0, 3], [10, 0, 0], [11, 0, 0], [10, 0, 1]], float)
    points = roam.mesh.sample_surface(square_v, np.array([[0, 1, 2], [3, 4, 5]]), 4000, seed=1)
    assert 0.87 < (points[:, 0] < 5).mean() < 0.93
