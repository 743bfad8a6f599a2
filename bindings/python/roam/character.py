"""Characters: the animation runtime (l-NSM, blending, foot IK) behind roam_character_*.

Every method runs on "the context's thread" in roam.h's sense: any Python thread, one at a
time (the Context's lock sees to that). Pose and event callbacks run inside Context.step().
"""
import weakref

import numpy as np

from ._native import ffi, lib
from ._util import c_float_array, floats, from_c
from .context import CANONICAL_JOINT_COUNT, GoalResult, GoalTicket, _Owned
from .enums import Action, CharacterMode, EventType, coerce


class Pose:
    """A pose in numpy arrays: root_translation (3,) (world hips), local_rotations (J, 4) x y z w,
    model_positions (J, 3) metres; joint_count J. `hips` is root_translation."""

    def __init__(self, capacity):
        self.local_rotations = np.zeros((capacity, 4), np.float32)
        self.model_positions = np.zeros((capacity, 3), np.float32)
        self._c = ffi.new("roam_pose *")
        self._c[0] = lib.roam_pose_default()
        self._c.joint_capacity = capacity
        self._c.local_rotations = ffi.cast("float *", ffi.from_buffer(self.local_rotations))
        self._c.model_positions = ffi.cast("float *", ffi.from_buffer(self.model_positions))

    def _finish(self):
        n = int(self._c.joint_count)
        self.joint_count = n
        self.root_translation = from_c(self._c.root_translation, np.float32, (3,))
        self.local_rotations = self.local_rotations[:n]
        self.model_positions = self.model_positions[:n]
        del self._c  # the arrays now belong to the caller alone
        return self

    @classmethod
    def _copy_of(cls, c_pose):
        """A Pose copied out of a roam_pose that is valid only during a callback."""
        pose = cls.__new__(cls)
        n = int(c_pose.joint_count)
        pose.joint_count = n
        pose.root_translation = from_c(c_pose.root_translation, np.float32, (3,))
        pose.local_rotations = (np.frombuffer(ffi.buffer(c_pose.local_rotations, 16 * n), np.float32).reshape(n, 4).copy()
                                if c_pose.local_rotations != ffi.NULL else None)
        pose.model_positions = (np.frombuffer(ffi.buffer(c_pose.model_positions, 12 * n), np.float32).reshape(n, 3).copy()
                                if c_pose.model_positions != ffi.NULL else None)
        return pose

    @property
    def hips(self):
        return self.root_translation

    def __repr__(self):
        return "<roam.Pose %d joints, hips (%.3f, %.3f, %.3f)>" % ((self.joint_count,) + tuple(self.root_translation))


class CharacterState:
    """roam_character_state: mode (CharacterMode), frame, root_position (3,), root_yaw, hips (3,),
    foot_contacts (2,) left/right, blend_weight, goal_distance, action_values (4,) idle walk sit lie."""

    def __init__(self, c):
        try:
            self.mode = CharacterMode(int(c.mode))
        except ValueError:
            self.mode = int(c.mode)
        self.frame = int(c.frame)
        self.root_position = from_c(c.root_position, np.float32, (3,))
        self.root_yaw = float(c.root_yaw)
        self.hips = from_c(c.hips, np.float32, (3,))
        self.foot_contacts = from_c(c.foot_contacts, np.float32, (2,))
        self.blend_weight = float(c.blend_weight)
        self.goal_distance = float(c.goal_distance)
        self.action_values = from_c(c.action_values, np.float32, (4,))

    def __repr__(self):
        return "<roam.CharacterState %s frame %d hips (%.3f, %.3f, %.3f)>" % (
            (getattr(self.mode, "name", self.mode), self.frame) + tuple(self.hips))


class HostSkeleton:
    """roam_host_skeleton: the host's rig. names [str] (J), parents (J,) int (-1 for joint 0 only),
    rest_translations (J, 3) metres in the parent's frame, rest_rotations (J, 4) or None
    (identity), canonical_joints (J,) int or None (match by name). Copied at character creation."""

    def __init__(self, names, parents, rest_translations, rest_rotations=None, canonical_joints=None):
        self.names = [str(n) for n in names]
        n = len(self.names)
        self.parents = np.ascontiguousarray(parents, dtype=np.int32)
        if self.parents.shape != (n,):
            raise ValueError("parents must have one entry per name")
        self.rest_translations = c_float_array(rest_translations, (n, 3), "rest_translations")
        self.rest_rotations = None if rest_rotations is None else c_float_array(rest_rotations, (n, 4), "rest_rotations")
        self.canonical_joints = None if canonical_joints is None else np.ascontiguousarray(canonical_joints, dtype=np.int32)
        if self.canonical_joints is not None and self.canonical_joints.shape != (n,):
            raise ValueError("canonical_joints must have one entry per name")

    @property
    def joint_count(self):
        return len(self.names)

    def _to_c(self, keep):
        c = ffi.new("roam_host_skeleton *")
        c_names = [ffi.new("char[]", name.encode("utf-8")) for name in self.names]
        names = ffi.new("const char *[]", c_names)
        keep += [c, c_names, names]
        c.joint_count = len(self.names)
        c.names = names
        c.parents = ffi.cast("const int32_t *", ffi.from_buffer(self.parents))
        c.rest_translations = ffi.cast("const float *", ffi.from_buffer(self.rest_translations))
        if self.rest_rotations is not None:
            c.rest_rotations = ffi.cast("const float *", ffi.from_buffer(self.rest_rotations))
        if self.canonical_joints is not None:
            c.canonical_joints = ffi.cast("const int32_t *", ffi.from_buffer(self.canonical_joints))
        return c


class OccupancyMap:
    """roam_occupancy_map: cells (depth, width) uint8, nonzero = blocked; cell [k, i] covers
    x in [origin_x + i * cell_size, +cell_size) and z in [origin_z + k * cell_size, +cell_size)."""

    def __init__(self, cells, origin_x, origin_z, cell_size):
        self.cells = np.ascontiguousarray(cells, dtype=np.uint8)
        if self.cells.ndim != 2:
            raise ValueError("cells must be a (depth, width) array")
        self.origin_x, self.origin_z, self.cell_size = float(origin_x), float(origin_z), float(cell_size)

    def _to_c(self, keep):
        c = ffi.new("roam_occupancy_map *")
        keep.append(c)
        c.origin_x, c.origin_z, c.cell_size = self.origin_x, self.origin_z, self.cell_size
        c.depth, c.width = self.cells.shape
        c.cells = ffi.cast("const uint8_t *", ffi.from_buffer(self.cells)) if self.cells.size else ffi.NULL
        return c


class _CharacterCallbacks:
    """user_data of one character's pose and event callbacks."""

    def __init__(self, sink, character, pose_callback, event_callback, user_data):
        self.sink = sink
        self.character = weakref.ref(character)  # weak: the record must not keep the character alive
        self.pose_callback = pose_callback
        self.event_callback = event_callback
        self.user_data = user_data

    def fire(self, c_character, *args):
        character = self.character()
        if character is None:  # collected; its destroy is queued
            return
        if len(args) == 1:  # _roam_py_pose(character, pose)
            self.pose_callback(character, Pose._copy_of(args[0]), self.user_data)
        else:  # _roam_py_event(character, type, frame)
            event_type, frame = args
            try:
                event_type = EventType(int(event_type))
            except ValueError:
                event_type = int(event_type)
            self.event_callback(character, event_type, int(frame), self.user_data)


def _goal_struct(goal):
    """The roam_goal_result * behind a GoalResult, a finished GoalTicket, or None."""
    if goal is None:
        return ffi.NULL
    if isinstance(goal, GoalTicket):
        if goal.result is None:
            goal.wait(0)
        if goal.result is None:
            raise ValueError("the goal ticket has not finished yet: wait() for it first")
        goal = goal.result
    if not isinstance(goal, GoalResult):
        raise TypeError("expected a roam.GoalResult or roam.GoalTicket, got %r" % (goal,))
    return goal._c


class Character(_Owned):
    """A roam_character. Made by Context.create_character; destroyed by destroy() or when collected."""

    _kind = "character"

    def __init__(self, context):
        super().__init__(context, "roam_character")
        self.joint_count = CANONICAL_JOINT_COUNT

    @classmethod
    def _create(cls, context, position, yaw, pose_callback, event_callback, user_data, host_skeleton):
        character = cls(context)
        desc = ffi.new("roam_character_desc *")
        desc[0] = lib.roam_character_desc_default()
        desc.position = floats(position, 3, "position")
        desc.yaw = yaw
        keep = []
        if host_skeleton is not None:
            desc.host_skeleton = host_skeleton._to_c(keep)
            character.joint_count = host_skeleton.joint_count
        record = handle = None
        if pose_callback is not None or event_callback is not None:
            record = _CharacterCallbacks(context._sink, character, pose_callback, event_callback, user_data)
            handle = ffi.new_handle(record)
            desc.pose_callback = lib._roam_py_pose if pose_callback is not None else ffi.NULL
            desc.event_callback = lib._roam_py_event if event_callback is not None else ffi.NULL
            desc.user_data = handle
        with context._lock:
            context._call("roam_character_create", desc, character._h)
            character._alive = True
            if handle is not None:
                # The context holds the record until the C character is destroyed (even when the
                # destroy of a collected Character is queued).
                context._keep[("character", character.id)] = (record, handle)
        return character

    def set_control(self, move_direction=(0.0, 0.0, 0.0), speed=0.0, facing=(0.0, 0.0, 0.0), action=None):
        """roam_character_set_control: low-level steering from the next network frame; ends any
        interaction. move_direction / facing are world xz (y ignored; zero: stand / keep facing),
        speed 0..3 m/s, action None (walk/idle by speed), "sit" or "lie" (toward set_goal's goal).
        The context's thread."""
        control = ffi.new("roam_character_control *")
        control[0] = lib.roam_character_control_default()
        control.move_direction = floats(move_direction, 3, "move_direction")
        control.speed = speed
        control.facing = floats(facing, 3, "facing")
        control.action = 0 if action is None else coerce(Action, action, "action")
        self._context._call("roam_character_set_control", self._h[0], control)

    def set_goal(self, goal):
        """roam_character_set_goal: the goal a SIT / LIE control blends toward (a GoalResult or a
        finished GoalTicket); None clears it. The context's thread."""
        self._context._call("roam_character_set_goal", self._h[0], _goal_struct(goal))

    def interact(self, goal, obj=None, occupancy=None):
        """roam_character_interact: walk to the goal's approach point, turn, sit or lie.

        goal       a finished GoalResult (or GoalTicket) with status OK (copied by the library);
        obj        optional SeatObject: decides the side to approach a lying goal from;
        occupancy  optional OccupancyMap: the walk avoids blocked cells (grid A*).
        Raises RoamError(ROAM_ERROR_INVALID_ARGUMENT) for an unfinished goal or no free path.
        The context's thread."""
        desc = ffi.new("roam_interact_desc *")
        desc[0] = lib.roam_interact_desc_default()
        desc.goal = _goal_struct(goal)
        if obj is not None:
            desc.object = obj._h[0]
        keep = []
        if occupancy is not None:
            desc.map = occupancy._to_c(keep)
        self._context._call("roam_character_interact", self._h[0], desc)

    def stand_up(self):
        """roam_character_stand_up: leave the seat (only while settling or holding, else
        RoamError(ROAM_ERROR_INVALID_ARGUMENT)). The context's thread."""
        self._context._call("roam_character_stand_up", self._h[0])

    def get_state(self):
        """roam_character_get_state: a CharacterState. The context's thread."""
        out = ffi.new("roam_character_state *")
        out[0] = lib.roam_character_state_default()
        self._context._call("roam_character_get_state", self._h[0], out)
        return CharacterState(out)

    def get_pose(self):
        """roam_character_get_pose: the pose at the last step() (interpolated) as a Pose, on the
        canonical skeleton or the host skeleton. The library writes straight into the numpy
        arrays. The context's thread."""
        pose = Pose(self.joint_count)
        self._context._call("roam_character_get_pose", self._h[0], pose._c)
        return pose._finish()

    def destroy(self):
        """roam_character_destroy; a second call raises RoamError(ROAM_ERROR_INVALID_HANDLE). The
        context's thread."""
        try:
            self._context._call("roam_character_destroy", self._h[0])
        finally:
            self._released()
