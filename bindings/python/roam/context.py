"""Context: owns one roam_context, and every object, ticket, clip and character made from it.

Lifetimes follow Python references: each owned object keeps a strong reference to its Context,
so the context outlives them, and an object's destroy / release runs before the context's.
Garbage collection may run at any moment (inside a callback, on another thread), while the C
ABI wants one caller at a time: a finaliser that cannot call into C at once queues the destroy,
and the next call on the context performs it.

THREADS (roam.h): a context is externally synchronised. The binding takes a per-context lock
around every C call, so any Python thread may call a method, one at a time; the GIL is released
while C runs. Callbacks run on the thread that called step() / pump() (the logger: on the thread
that made the call which logs, possibly a goal worker). A callback must not call back into its
own context (roam.h does not promise re-entrant calls): that raises RuntimeError.
"""
import logging
import threading
import time

import numpy as np

from ._callbacks import _Sink  # importing it registers the extern "Python" trampolines
from ._native import ffi, lib
from ._util import c_float_array, c_string, float_ptr, floats, from_c, py_string
from .enums import Action, ExportFormat, LogItem, LogLevel, MotionFormat, Result, SeatCategory, coerce
from .errors import RoamError

_logger = logging.getLogger("roam")
_logger.addHandler(logging.NullHandler())
_PY_LEVELS = {0: logging.ERROR, 1: logging.WARNING, 2: logging.INFO}

MAX_JOINTS = lib.ROAM_MAX_JOINTS
CANONICAL_JOINT_COUNT = lib.ROAM_CANONICAL_JOINT_COUNT

# C destroy/release function and handle type of each owned kind.
_DESTROY = {
    "object": ("roam_object_destroy", "roam_object"),
    "ticket": ("roam_goal_release", "roam_goal_ticket"),
    "clip": ("roam_clip_destroy", "roam_clip"),
    "character": ("roam_character_destroy", "roam_character"),
}


class _LogRecord:
    """user_data of the context's logger."""

    def __init__(self, sink, logger):
        self.sink = sink
        self.logger = logger
        self.last_error = ""  # context creation has no last-error text: its logger line is kept

    def fire(self, level, item, message):
        text = py_string(message)
        if level == lib.ROAM_LOG_ERROR:
            self.last_error = text
        if self.logger is None:
            _logger.log(_PY_LEVELS.get(level, logging.INFO), "%s", text)
            return
        try:
            level, item = LogLevel(level), LogItem(item)
        except ValueError:
            pass  # a newer library's value: passed on as an int
        self.logger(level, item, text)


class _Owned:
    """Base of every Python object that owns a handle of a context (not the context itself)."""

    _kind = None

    def __init__(self, context, c_handle_type):
        self._context = context
        self._h = ffi.new(c_handle_type + " *")  # the handle; _h[0] is passed by value
        self._alive = False

    @property
    def context(self):
        return self._context

    @property
    def id(self):
        """The raw handle id (generation << 16 | slot + 1); 0 is never valid."""
        return int(self._h.id)

    def _released(self):
        """The C side is gone (destroyed, released, or the context closed)."""
        self._alive = False
        self._context._keep.pop((self._kind, self.id), None)

    def __del__(self):
        try:
            if self._alive:
                self._alive = False
                self._context._dispose(self._kind, self._h)
        except Exception:
            pass

    def __repr__(self):
        return "<roam.%s id=0x%x%s>" % (type(self).__name__, self.id, "" if self._alive else " (destroyed)")


class Skeleton:
    """roam_skeleton_info: joint_count, parents (J,) int32, names [str], rest_offsets (J, 3)."""

    def __init__(self, info):
        n = int(info.joint_count)
        self.joint_count = n
        self.parents = from_c(info.parents, np.int32, (MAX_JOINTS,))[:n].copy()
        self.names = [py_string(info.names[i]) for i in range(n)]
        self.rest_offsets = from_c(info.rest_offsets, np.float32, (MAX_JOINTS, 3))[:n].copy()

    def index(self, name):
        return self.names.index(name)


class SeatObject(_Owned):
    """A roam_object: furniture as the goal-pose service sees it. Made by Context.create_object."""

    _kind = "object"

    def __init__(self, context):
        super().__init__(context, "roam_object")

    def destroy(self):
        """roam_object_destroy. Goals already submitted on it still complete. The context's thread.
        A second destroy (a stale handle) raises RoamError(ROAM_ERROR_INVALID_HANDLE)."""
        try:
            self._context._call("roam_object_destroy", self._h[0])
        finally:
            self._released()


class GoalReference:
    """A roam_goal_reference (a host reference pair). It lives as long as its context: roam.h has
    no function to destroy one."""

    def __init__(self, context):
        self._context = context
        self._h = ffi.new("roam_goal_reference *")

    @property
    def id(self):
        return int(self._h.id)


class GoalResult:
    """roam_goal_result as numpy arrays (copies; the C struct is kept for interact / set_goal).

    status (Result), action (Action), joint_count (27), root_translation (3,), local_rotations
    (27, 4) x y z w, world_positions (27, 3), world_rotations (27, 4), stage_energy (stage_count,),
    energy, iterations, milliseconds, reference_name, message. `hips` is world_positions[0].
    """

    def __init__(self, c_result):
        self._c = ffi.new("roam_goal_result *")
        self._c[0] = c_result[0] if ffi.typeof(c_result).kind == "pointer" else c_result
        c = self._c
        n = min(int(c.joint_count), MAX_JOINTS)
        self.status = _result_enum(c.status)
        self.action = _enum_or_int(Action, c.action)
        self.joint_count = n
        self.root_translation = from_c(c.root_translation, np.float32, (3,))
        self.local_rotations = from_c(c.local_rotations, np.float32, (MAX_JOINTS, 4))[:n].copy()
        self.world_positions = from_c(c.world_positions, np.float32, (MAX_JOINTS, 3))[:n].copy()
        self.world_rotations = from_c(c.world_rotations, np.float32, (MAX_JOINTS, 4))[:n].copy()
        stages = min(int(c.stage_count), lib.ROAM_MAX_GOAL_STAGES)
        self.stage_energy = from_c(c.stage_energy, np.float32, (lib.ROAM_MAX_GOAL_STAGES,))[:stages].copy()
        self.energy = float(c.energy)
        self.iterations = int(c.iterations)
        self.milliseconds = float(c.milliseconds)
        self.reference_name = py_string(c.reference_name)
        self.message = py_string(c.message)

    @property
    def ok(self):
        return self.status == Result.OK

    @property
    def hips(self):
        return self.world_positions[0]

    def __repr__(self):
        hips = "(%.3f, %.3f, %.3f)" % tuple(self.hips) if self.joint_count else "-"
        return "<roam.GoalResult %s %s hips=%s energy=%.4g ref=%r>" % (
            getattr(self.status, "name", self.status), getattr(self.action, "name", self.action), hips, self.energy,
            self.reference_name)


class GoalTicket(_Owned):
    """A roam_goal_ticket: one asynchronous goal-pose request. Made by Context.submit_goal.

    Garbage collection releases it (roam_goal_release) unless a completion callback is still
    due: then the context keeps the ticket until pump() fired it.
    """

    _kind = "ticket"

    def __init__(self, context):
        super().__init__(context, "roam_goal_ticket")
        self.result = None  # the GoalResult, once poll() or wait() saw the request end

    def _query(self, function, *args):
        out = ffi.new("roam_goal_result *")
        out[0] = lib.roam_goal_result_default()
        r, message = self._context._call(function, self._h[0], *args, out, check=False)
        if r in (lib.ROAM_NOT_READY, lib.ROAM_TIMEOUT):
            return None
        if r < 0 and out.status != r:  # not the request's outcome: a stale ticket, a bad context
            raise RoamError(r, message=message, function=function)
        self.result = GoalResult(out)
        if r < 0:
            error = RoamError(r, message=self.result.message or None, function=function)
            error.goal_result = self.result
            raise error
        return self.result

    def poll(self):
        """roam_goal_poll: None while queued or running, else the GoalResult. A failed or cancelled
        request raises RoamError (code = its status, .goal_result set). The context's thread."""
        return self._query("roam_goal_poll")

    def wait(self, timeout_ms=None):
        """roam_goal_wait: blocks until the request ends (None: no limit) and returns its GoalResult,
        or None when timeout_ms ran out first. Waits in slices of at most 100 ms so Ctrl-C and
        other threads get a turn. Callbacks do not fire here (only pump() fires them). Raises as
        poll() does. The context's thread."""
        deadline = None if timeout_ms is None else time.monotonic() + max(0, timeout_ms) / 1000.0
        while True:
            remaining = 100 if deadline is None else int(max(0.0, min(0.1, deadline - time.monotonic())) * 1000)
            result = self._query("roam_goal_wait", remaining)
            if result is not None:
                return result
            if deadline is not None and time.monotonic() >= deadline:
                return None

    @property
    def done(self):
        """True once the request ended (polls without raising). The context's thread."""
        try:
            return self.poll() is not None
        except RoamError as e:
            return e.goal_result is not None

    def cancel(self):
        """roam_goal_cancel: idempotent; a running request stops within one optimiser iteration.
        The context's thread."""
        self._context._call("roam_goal_cancel", self._h[0])

    def release(self):
        """roam_goal_release: frees the ticket (cancelling it if still pending); its callback will
        not fire and the handle is stale afterwards. The context's thread."""
        try:
            self._context._call("roam_goal_release", self._h[0])
        finally:
            self._released()


class _GoalCallback:
    """user_data of one goal request's completion callback."""

    def __init__(self, sink, ticket, callback, user_data):
        self.sink = sink
        self.ticket = ticket  # strong: a fire-and-forget ticket lives until its callback fired
        self.callback = callback
        self.user_data = user_data

    def fire(self, c_ticket, c_result):
        ticket, self.ticket = self.ticket, None
        ticket._context._keep.pop(("ticket", ticket.id), None)
        result = GoalResult(c_result)
        ticket.result = result
        self.callback(ticket, result, self.user_data)


class ClipInfo:
    """roam_clip_info."""

    def __init__(self, c):
        self.frame_count = int(c.frame_count)
        self.fps = float(c.fps)
        self.duration_seconds = float(c.duration_seconds)
        self.source_joint_count = int(c.source_joint_count)
        self.mapped_joint_count = int(c.mapped_joint_count)
        self.source_fps = float(c.source_fps)
        self.source_scale = float(c.source_scale)

    def __repr__(self):
        return "<roam.ClipInfo %d frames at %g fps>" % (self.frame_count, self.fps)


class Clip(_Owned):
    """A roam_clip (a motion clip on the canonical skeleton). Made by Context.load_clip / create_clip."""

    _kind = "clip"

    def __init__(self, context):
        super().__init__(context, "roam_clip")

    def info(self):
        """roam_clip_get_info. The context's thread."""
        out = ffi.new("roam_clip_info *")
        out[0] = lib.roam_clip_info_default()
        self._context._call("roam_clip_get_info", self._h[0], out)
        return ClipInfo(out)

    def get_pose(self, frame):
        """roam_clip_get_pose: frame `frame` as a roam.Pose (canonical skeleton). The context's thread."""
        from .character import Pose
        pose = Pose(CANONICAL_JOINT_COUNT)
        self._context._call("roam_clip_get_pose", self._h[0], int(frame), pose._c)
        return pose._finish()

    def export(self, path, format="auto"):
        """roam_clip_export: glTF 2.0 (.gltf/.glb) or BVH. The context's thread."""
        desc = ffi.new("roam_export_desc *")
        desc[0] = lib.roam_export_desc_default()
        desc.format = coerce(ExportFormat, format, "format")
        c_path = c_string(path)
        desc.path = c_path
        self._context._call("roam_clip_export", self._h[0], desc)

    def destroy(self):
        """roam_clip_destroy; a second call raises RoamError(ROAM_ERROR_INVALID_HANDLE). The context's thread."""
        try:
            self._context._call("roam_clip_destroy", self._h[0])
        finally:
            self._released()


def _result_enum(value):
    return _enum_or_int(Result, value)


def _enum_or_int(enum_class, value):
    try:
        return enum_class(int(value))
    except ValueError:
        return int(value)


class Context:
    """A roam_context (roam_context_create / roam_context_destroy).

    bundle_path   the model bundle (.roam); None: no models (object, goal and character calls
                  then raise RoamError(ROAM_ERROR_UNSUPPORTED)). roam.default_bundle_path() finds
                  the shipped one.
    worker_threads, max_pending_goals, max_goal_tickets, max_objects, max_characters, max_clips:
                  roam_context_desc's fields (0: the library's default).
    logger        callable(level: LogLevel, item: LogItem, message: str); None: Python's
                  `logging` logger "roam". Called on the thread that made the call which logs
                  (possibly a goal worker); its exceptions are re-raised by the next call.

    Any thread may create a context (roam_context_create). Use it as a context manager, call
    close(), or let garbage collection destroy it.
    """

    def __init__(self, bundle_path=None, *, worker_threads=0, max_characters=0, max_objects=0, max_clips=0,
                 max_pending_goals=0, max_goal_tickets=0, logger=None):
        self._ptr = None
        self._lock = threading.RLock()
        self._depth = 0          # C calls in progress on the lock holder's thread
        self._deferred = []      # (kind, handle cdata) whose destroy waits for the lock
        self._keep = {}          # (kind, id) -> callback records the C side still points at
        self._sink = _Sink()
        self._log_record = _LogRecord(self._sink, logger)
        self._log_handle = ffi.new_handle(self._log_record)
        desc = ffi.new("roam_context_desc *")
        desc[0] = lib.roam_context_desc_default()
        desc.logger.func = lib._roam_py_log
        desc.logger.user_data = self._log_handle
        c_bundle = c_string(bundle_path)
        desc.bundle_path = c_bundle
        desc.worker_threads = worker_threads
        desc.max_characters = max_characters
        desc.max_objects = max_objects
        desc.max_clips = max_clips
        desc.max_pending_goals = max_pending_goals
        desc.max_goal_tickets = max_goal_tickets
        out = ffi.new("roam_context **")
        r = lib.roam_context_create(desc, out)
        if r >= 0:
            self._ptr = out[0]
        self.bundle_path = bundle_path
        self._raise_callback_error(r, "roam_context_create", self._log_record.last_error or None)
        if r < 0:
            raise RoamError(r, message=self._log_record.last_error or None, function="roam_context_create")

    # ---- lifetime --------------------------------------------------------------------------
    @property
    def closed(self):
        return self._ptr is None

    def close(self):
        """roam_context_destroy: destroys everything the context owns; objects, tickets and
        characters made from it are dead afterwards. Idempotent. The context's thread."""
        with self._lock:
            if self._ptr is None:
                return
            if self._depth:
                raise RuntimeError("roam: Context.close() called from inside one of its callbacks")
            ptr, self._ptr = self._ptr, None
            self._deferred.clear()
            lib.roam_context_destroy(ptr)
            self._keep.clear()  # after the destroy: no callback can fire any more
        self._sink.take()  # a logger exception during destroy has no call left to surface from

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            if self._ptr is not None:
                ptr, self._ptr = self._ptr, None
                lib.roam_context_destroy(ptr)
                self._keep.clear()
        except Exception:
            pass

    def __repr__(self):
        return "<roam.Context %s%s>" % (self.bundle_path or "(no bundle)", " closed" if self.closed else "")

    # ---- calling into C ----------------------------------------------------------------------
    def _call(self, function, *args, check=True):
        """Calls lib.<function>(context, *args) under the context's lock. Returns the roam_result
        (check=True raises RoamError for < 0), or (result, last-error text) when check=False.
        Exceptions stored by callbacks during the call are raised first."""
        with self._lock:
            if self._ptr is None:
                raise RoamError(lib.ROAM_ERROR_INVALID_HANDLE, message="the context is closed", function=function)
            if self._depth:
                raise RuntimeError("roam: %s called from inside a callback of the same context; roam.h does not "
                                   "promise re-entrant calls: record what you need and act after step()/pump()" % function)
            self._depth += 1
            try:
                r = getattr(lib, function)(self._ptr, *args)
                message = py_string(lib.roam_context_last_error(self._ptr)) if r < 0 else None
            finally:
                self._depth -= 1
            self._flush_deferred()
        self._raise_callback_error(r, function, message)
        if not check:
            return r, message
        if r < 0:
            raise RoamError(r, message=message, function=function)
        return r

    def _raise_callback_error(self, r, function, message=None):
        exc = self._sink.take()
        if exc is None:
            return
        if r < 0 and hasattr(exc, "add_note"):
            exc.add_note("roam: the C call also failed: %s" % RoamError(r, message=message, function=function))
        raise exc

    def _dispose(self, kind, handle):
        """From a finaliser: destroy now when this thread can call C, else at the next call."""
        if self._ptr is None:
            return
        if self._lock.acquire(blocking=False):
            try:
                if self._depth == 0 and self._ptr is not None:
                    self._destroy_now(kind, handle)
                    return
            finally:
                self._lock.release()
        self._deferred.append((kind, handle))

    def _destroy_now(self, kind, handle):
        function, _ = _DESTROY[kind]
        self._depth += 1
        try:
            getattr(lib, function)(self._ptr, handle[0])
        finally:
            self._depth -= 1
        self._keep.pop((kind, int(handle.id)), None)

    def _flush_deferred(self):
        while self._deferred and self._ptr is not None:
            kind, handle = self._deferred.pop(0)
            self._destroy_now(kind, handle)

    # ---- library facts -----------------------------------------------------------------------
    def last_error(self):
        """roam_context_last_error: the text of the last error on this context ("" if none). It is
        not cleared by successful calls. The context's thread."""
        with self._lock:
            return "" if self._ptr is None else py_string(lib.roam_context_last_error(self._ptr))

    def skeleton(self):
        """roam_get_skeleton: the canonical skeleton every pose uses. The context's thread."""
        info = ffi.new("roam_skeleton_info *")
        info[0] = lib.roam_skeleton_info_default()
        self._call("roam_get_skeleton", info)
        return Skeleton(info)

    # ---- objects -------------------------------------------------------------------------------
    def create_object(self, points=None, *, mesh_path=None, sample_count=0, sample_seed=0, yaw=0.0,
                      translation=(0.0, 0.0, 0.0)):
        """roam_object_create: a SeatObject from a point cloud or a mesh file (exactly one).

        points  an (N, 3) array (metres, Y up, floor at y = 0), 64 <= N <= 10^6. float32 rows
                with contiguous x y z are used in place, strided rows included (an (N, 4)
                array's [:, :3] goes in as point_stride = 16); anything else is converted to
                contiguous float32 first. A wrong shape raises ValueError; NaN, too few or too
                many points raise RoamError(ROAM_ERROR_INVALID_ARGUMENT) from the library.
        mesh_path  .obj / .gltf / .glb, sampled with sample_count points (0: 2000) and
                sample_seed (0: 1).
        yaw, translation  placement in the world (turn about +Y, then move).
        Encodes the object on the calling thread (a few ms). The context's thread.
        """
        desc = ffi.new("roam_object_desc *")
        desc[0] = lib.roam_object_desc_default()
        keep = []
        if points is not None:
            a = np.asarray(points)
            if a.ndim != 2 or a.shape[1] != 3:
                raise ValueError("points must be an (N, 3) array, got shape %s" % (a.shape,))
            if (a.dtype == np.float32 and a.strides[1] == 4 and a.strides[0] >= 12 and a.strides[0] % 4 == 0
                    and a.shape[0] > 0):
                desc.points = ffi.cast("const float *", a.__array_interface__["data"][0])
                desc.point_stride = a.strides[0]
            else:
                a = np.ascontiguousarray(a, dtype=np.float32)
                desc.points = ffi.cast("const float *", ffi.from_buffer(a)) if a.size else ffi.NULL
                desc.point_stride = 0
            keep.append(a)
            desc.point_count = a.shape[0]
        c_mesh = c_string(mesh_path)
        desc.mesh_path = c_mesh
        desc.sample_count = sample_count
        desc.sample_seed = sample_seed
        desc.yaw = yaw
        desc.translation = floats(translation, 3, "translation")
        obj = SeatObject(self)
        self._call("roam_object_create", desc, obj._h)
        obj._alive = True
        del keep
        return obj

    # ---- goal poses -------------------------------------------------------------------------------
    def submit_goal(self, obj, action="sit", *, category="any", reference=None, seed=0, yaw_starts=0, threads=0,
                    callback=None, user_data=None):
        """roam_goal_submit: queues a goal-pose request on `obj` and returns its GoalTicket.

        action    "sit" / "lie" (or roam.Action); category "any" / "chair" / "sofa" / "stool";
        reference a GoalReference (None: chosen by action and category); seed, yaw_starts, threads
                  as in roam_goal_desc (0: defaults).
        callback  optional callable(ticket, result: GoalResult, user_data), fired by pump() on
                  the pumping thread once the request ended (done, failed or cancelled) unless the
                  ticket was released first.
        Raises RoamError: ROAM_ERROR_QUEUE_FULL (try again after some ended),
        ROAM_ERROR_CAPACITY (release finished tickets), ROAM_ERROR_INVALID_HANDLE. The context's thread.
        """
        desc = ffi.new("roam_goal_desc *")
        desc[0] = lib.roam_goal_desc_default()
        desc.object = obj._h[0]
        desc.action = coerce(Action, action, "action") if action is not None else 0
        desc.category = coerce(SeatCategory, category, "category") if category is not None else 0
        if reference is not None:
            desc.reference = reference._h[0]
        desc.seed = seed
        desc.yaw_starts = yaw_starts
        desc.threads = threads
        ticket = GoalTicket(self)
        record = handle = None
        if callback is not None:
            record = _GoalCallback(self._sink, ticket, callback, user_data)
            handle = ffi.new_handle(record)
            desc.callback = lib._roam_py_goal_done
            desc.user_data = handle
        with self._lock:  # the ticket id is known only after the call: keep the record from the start
            self._call("roam_goal_submit", desc, ticket._h)
            ticket._alive = True
            if handle is not None:
                self._keep[("ticket", ticket.id)] = (record, handle)
        return ticket

    def solve_goal(self, obj, action="sit", *, timeout_ms=None, **kwargs):
        """submit_goal + wait + release: the GoalResult (RoamError when it failed). The context's thread."""
        ticket = self.submit_goal(obj, action, **kwargs)
        try:
            result = ticket.wait(timeout_ms)
            if result is None:
                raise RoamError(lib.ROAM_ERROR_CANCELLED, message="the goal did not end within %s ms" % timeout_ms,
                                function="roam_goal_wait")
            return result
        finally:
            if ticket._alive:
                ticket.release()

    def pump(self, max_callbacks=0):
        """roam_pump: fires the callbacks of requests that ended (at most max_callbacks, 0: all) on
        this thread; returns how many fired. The context's thread."""
        fired = ffi.new("uint32_t *")
        self._call("roam_pump", max_callbacks, fired)
        return int(fired[0])

    def create_goal_reference(self, obj, root_translation, local_rotations, *, action="sit", category="any", name=None):
        """roam_goal_reference_create: a host reference pair (a canonical pose on `obj`): hips at
        root_translation (3,), local_rotations (27, 4) x y z w. The context's thread."""
        desc = ffi.new("roam_goal_reference_desc *")
        desc[0] = lib.roam_goal_reference_desc_default()
        desc.action = coerce(Action, action, "action")
        desc.category = coerce(SeatCategory, category, "category")
        desc.object = obj._h[0]
        desc.root_translation = floats(root_translation, 3, "root_translation")
        rotations = c_float_array(local_rotations, (CANONICAL_JOINT_COUNT, 4), "local_rotations")
        desc.local_rotations = float_ptr(rotations)
        c_name = c_string(name)
        desc.name = c_name
        reference = GoalReference(self)
        self._call("roam_goal_reference_create", desc, reference._h)
        return reference

    def export_goal(self, result, path, obj=None, format="auto"):
        """roam_goal_export: a finished goal pose (and obj's mesh, when it came from one) as glTF /
        GLB. The context's thread."""
        desc = ffi.new("roam_export_desc *")
        desc[0] = lib.roam_export_desc_default()
        desc.format = coerce(ExportFormat, format, "format")
        c_path = c_string(path)
        desc.path = c_path
        handle = obj._h[0] if obj is not None else ffi.new("roam_object *")[0]
        self._call("roam_goal_export", result._c, handle, desc)

    # ---- clips -------------------------------------------------------------------------------------
    def load_clip(self, path, *, asf_path=None, format="auto", target_fps=0.0):
        """roam_clip_load: a BVH or ASF/AMC clip retargeted onto the canonical skeleton. The context's thread."""
        desc = ffi.new("roam_clip_desc *")
        desc[0] = lib.roam_clip_desc_default()
        desc.format = coerce(MotionFormat, format, "format")
        c_path, c_asf = c_string(path), c_string(asf_path)
        desc.path, desc.asf_path = c_path, c_asf
        desc.target_fps = target_fps
        clip = Clip(self)
        self._call("roam_clip_load", desc, clip._h)
        clip._alive = True
        return clip

    def create_clip(self, root_translations, local_rotations, fps=None):
        """roam_clip_create: a clip from recorded poses, root_translations (F, 3) and local_rotations
        (F, 27, 4); fps defaults to ROAM_RUNTIME_FPS. The context's thread."""
        roots = np.ascontiguousarray(root_translations, dtype=np.float32)
        if roots.ndim != 2 or roots.shape[1] != 3:
            raise ValueError("root_translations must be (F, 3), got %s" % (roots.shape,))
        rotations = c_float_array(local_rotations, (roots.shape[0], CANONICAL_JOINT_COUNT, 4), "local_rotations")
        desc = ffi.new("roam_clip_frames_desc *")
        desc[0] = lib.roam_clip_frames_desc_default()
        desc.frame_count = roots.shape[0]
        desc.fps = lib.ROAM_RUNTIME_FPS if fps is None else fps
        desc.root_translations = float_ptr(roots) if roots.size else ffi.NULL
        desc.local_rotations = float_ptr(rotations) if rotations.size else ffi.NULL
        clip = Clip(self)
        self._call("roam_clip_create", desc, clip._h)
        clip._alive = True
        return clip

    # ---- characters ----------------------------------------------------------------------------------
    def create_character(self, position=(0.0, 0.0, 0.0), yaw=0.0, *, pose_callback=None, event_callback=None,
                         user_data=None, host_skeleton=None):
        """roam_character_create: a Character standing at `position` (x, y, z; y ignored), facing
        `yaw` radians about +Y (0: +Z).

        pose_callback   callable(character, pose: Pose, user_data), once per step();
        event_callback  callable(character, event: EventType, frame: int, user_data);
                        both on the thread calling step(), inside it.
        host_skeleton   a roam.HostSkeleton: poses then come out on that rig.
        Raises RoamError: ROAM_ERROR_UNSUPPORTED (the bundle has no motion network),
        ROAM_ERROR_CAPACITY, ROAM_ERROR_INVALID_ARGUMENT (a bad host skeleton). The context's thread.
        """
        from .character import Character
        return Character._create(self, position, yaw, pose_callback, event_callback, user_data, host_skeleton)

    def step(self, dt):
        """roam_step: advances every character by dt seconds (0 < dt <= 1; the network runs at
        ROAM_RUNTIME_FPS, at most 8 frames per call). Pose and event callbacks fire inside; an
        exception one of them raised is re-raised here after the step. The context's thread."""
        self._call("roam_step", dt)
