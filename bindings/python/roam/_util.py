"""numpy <-> C buffer helpers shared by the modules of the package."""
import os

import numpy as np

from ._native import ffi


def floats(values, count, what):
    """A tuple of `count` Python floats from any sequence / array (for fixed C arrays)."""
    a = np.asarray(values, dtype=np.float64).reshape(-1)
    if a.size != count:
        raise ValueError("%s needs %d numbers, got %d" % (what, count, a.size))
    return [float(x) for x in a]


def c_float_array(values, shape, what):
    """A C-contiguous float32 numpy array of exactly `shape` (no copy when it already is one)."""
    a = np.ascontiguousarray(values, dtype=np.float32)
    if a.shape != tuple(shape):
        raise ValueError("%s must have shape %s, got %s" % (what, tuple(shape), a.shape))
    return a


def float_ptr(array):
    """A `float *` into a contiguous float32 numpy array (the array must outlive its use)."""
    return ffi.cast("float *", ffi.from_buffer(array))


def from_c(c_array, dtype, shape):
    """A numpy copy of a fixed-size C array field (cdata `float[64][3]` and the like)."""
    count = int(np.prod(shape))
    return np.frombuffer(ffi.buffer(c_array), dtype=dtype, count=count).reshape(shape).copy()


def c_string(text):
    """`char[]` cdata for a str / bytes / os.PathLike (UTF-8), or NULL for None."""
    if text is None:
        return ffi.NULL
    if not isinstance(text, bytes):
        text = os.fsencode(text) if isinstance(text, os.PathLike) else str(text).encode("utf-8")
    return ffi.new("char[]", text)


def py_string(char_ptr_or_array):
    if ffi.typeof(char_ptr_or_array).kind == "pointer" and char_ptr_or_array == ffi.NULL:
        return ""
    return ffi.string(char_ptr_or_array).decode("utf-8", "replace")
