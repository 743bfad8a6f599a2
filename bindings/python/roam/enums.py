"""The enums of roam.h as Python IntEnums, generated from the compiled header (never retyped).

Names lose their common prefix: ROAM_ACTION_SIT -> Action.SIT, ROAM_SEAT_ANY -> SeatCategory.ANY,
ROAM_ERROR_INVALID_HANDLE -> Result.ERROR_INVALID_HANDLE.
"""
import enum

from ._native import ffi, lib


def _common_prefix(names):
    prefix = names[0]
    for name in names[1:]:
        while not name.startswith(prefix):
            prefix = prefix[:-1]
    return prefix[:prefix.rfind("_") + 1]


def _from_ctype(class_name, c_type, prefix=None):
    members = ffi.typeof(c_type).relements
    prefix = prefix or _common_prefix(sorted(members))
    ordered = sorted(members.items(), key=lambda item: item[1])
    return enum.IntEnum(class_name, {name[len(prefix):]: value for name, value in ordered}, module=__name__)


# roam_result's enum is anonymous: its members are the ROAM_OK / ROAM_NOT_READY / ROAM_TIMEOUT /
# ROAM_ERROR_* integer constants of the module.
_RESULT_NAMES = sorted((n for n in dir(lib) if n in ("ROAM_OK", "ROAM_NOT_READY", "ROAM_TIMEOUT") or n.startswith("ROAM_ERROR_")),
                       key=lambda n: -getattr(lib, n))
Result = enum.IntEnum("Result", {n[len("ROAM_"):]: getattr(lib, n) for n in _RESULT_NAMES}, module=__name__)
Result.__doc__ = "roam_result: 0 ok, > 0 a status, < 0 an error."

LogLevel = _from_ctype("LogLevel", "roam_log_level")
LogItem = _from_ctype("LogItem", "roam_log_item")
MotionFormat = _from_ctype("MotionFormat", "roam_motion_format")
ExportFormat = _from_ctype("ExportFormat", "roam_export_format")
Action = _from_ctype("Action", "roam_action")
SeatCategory = _from_ctype("SeatCategory", "roam_seat_category")
EventType = _from_ctype("EventType", "roam_character_event_type", prefix="ROAM_EVENT_")
CharacterMode = _from_ctype("CharacterMode", "roam_character_mode", prefix="ROAM_CHARACTER_")


def coerce(enum_class, value, what):
    """An enum member from a member, an int or a case-insensitive name ("sit", "chair")."""
    if isinstance(value, enum_class):
        return value
    if isinstance(value, str):
        try:
            return enum_class[value.upper()]
        except KeyError:
            raise ValueError("%s: %r is none of %s" % (what, value, ", ".join(m.name.lower() for m in enum_class))) from None
    return enum_class(int(value))
