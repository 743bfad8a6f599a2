"""RoamError: any roam_result < 0, with the code's name and the context's last-error text."""
from ._native import ffi, lib


def result_string(code):
    """roam_result_string(code): a static English name ("ROAM_ERROR_PARSE: ..."). Any thread."""
    return ffi.string(lib.roam_result_string(int(code))).decode("utf-8", "replace")


class RoamError(Exception):
    """A roam_result < 0.

    code     the roam_result (an int, also as `result`, a roam.Result member when known)
    name     its name, e.g. "ROAM_ERROR_INVALID_HANDLE"
    message  what went wrong: roam_context_last_error() after the call (or, for a goal
             request, roam_goal_result.message), else roam_result_string()
    function the C function that returned it
    """

    def __init__(self, code, name=None, message=None, function=None):
        code = int(code)
        description = result_string(code)
        self.code = code
        self.name = name or description.split(":", 1)[0].strip()
        self.message = message or description
        self.function = function
        self.goal_result = None  # the GoalResult of a failed or cancelled goal request, when there is one
        super().__init__(code, self.name, self.message)

    @property
    def result(self):
        from .enums import Result
        try:
            return Result(self.code)
        except ValueError:
            return self.code

    def __str__(self):
        where = "%s: " % self.function if self.function else ""
        return "%s%s (%d): %s" % (where, self.name, self.code, self.message)
