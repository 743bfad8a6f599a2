"""The C trampolines of roam.h's callback types (cffi `extern "Python"`, API mode).

Every registered callback passes a cffi handle as its user_data; the handle points at a
record with a `fire(*c_args)` method and a `sink` (the context's _Sink). A Python exception in
a callback must never unwind into C: it is caught here, stored on the sink, and re-raised by
the binding after the C call that fired the callback has returned.
"""
import threading

from ._native import ffi


class _Sink:
    """Per context: exceptions raised by its callbacks, waiting to be re-raised."""

    def __init__(self):
        self._lock = threading.Lock()  # the logger may be called from a worker thread
        self._errors = []

    def store(self, exc):
        with self._lock:
            self._errors.append(exc)

    def take(self):
        """The first stored exception (notes say how many more there were), or None."""
        with self._lock:
            errors, self._errors = self._errors, []
        if not errors:
            return None
        first = errors[0]
        if len(errors) > 1 and hasattr(first, "add_note"):
            first.add_note("roam: %d more callback exception(s) were dropped: %s" %
                           (len(errors) - 1, "; ".join(repr(e) for e in errors[1:4])))
        return first


def _dispatch(user_data, *args):
    try:
        record = ffi.from_handle(user_data)
    except BaseException:  # a handle cffi does not know: nothing safe to call
        return
    try:
        record.fire(*args)
    except BaseException as exc:  # KeyboardInterrupt included: re-raised after the C call
        try:
            record.sink.store(exc)
        except BaseException:
            pass


@ffi.def_extern()
def _roam_py_log(level, item, message, user_data):
    _dispatch(user_data, level, item, message)


@ffi.def_extern()
def _roam_py_goal_done(ticket, result, user_data):
    _dispatch(user_data, ticket, result)


@ffi.def_extern()
def _roam_py_pose(character, pose, user_data):
    _dispatch(user_data, character, pose)


@ffi.def_extern()
def _roam_py_event(character, event_type, frame, user_data):
    _dispatch(user_data, character, event_type, frame)

