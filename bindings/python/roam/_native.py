"""Finds and loads the compiled cffi module `_roam_cffi` (built by build_roam_cffi.py).

Where it is looked for, in order:
  1. the directory in the environment variable ROAM_PYTHON_BUILD (CMake's
     build/bindings/python; the ctest tests set it);
  2. an already importable top-level module `_roam_cffi` (on sys.path / PYTHONPATH);
  3. build/bindings/python of the source tree this package sits in.
"""
import importlib
import importlib.machinery
import importlib.util
import os
import sys

MODULE_NAME = "_roam_cffi"
_HERE = os.path.dirname(os.path.abspath(__file__))
_SOURCE_ROOT = os.path.normpath(os.path.join(_HERE, "..", "..", ".."))


def _from_dir(directory):
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = os.path.join(directory, MODULE_NAME + suffix)
        if os.path.isfile(path):
            spec = importlib.util.spec_from_file_location(MODULE_NAME, path)
            module = importlib.util.module_from_spec(spec)
            sys.modules[MODULE_NAME] = module
            spec.loader.exec_module(module)
            return module
    return None


def _load():
    if MODULE_NAME in sys.modules:
        return sys.modules[MODULE_NAME]
    build = os.environ.get("ROAM_PYTHON_BUILD")
    if build:
        module = _from_dir(build)
        if module is None:
            raise ImportError("ROAM_PYTHON_BUILD=%s holds no %s*.so (build the roam_python target)" % (build, MODULE_NAME))
        return module
    try:
        return importlib.import_module(MODULE_NAME)
    except ImportError:
        pass
    module = _from_dir(os.path.join(_SOURCE_ROOT, "build", "bindings", "python"))
    if module is not None:
        return module
    raise ImportError("the roam extension %s is not built: cmake --build build --target roam_python, then set "
                      "ROAM_PYTHON_BUILD=build/bindings/python (bindings/python/README.md)" % MODULE_NAME)


_module = _load()
ffi = _module.ffi
lib = _module.lib
