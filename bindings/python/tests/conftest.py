"""Shared set-up: the roam package from this source tree, the bundle, the bundled chair."""
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
BINDING_DIR = os.path.dirname(HERE)
SOURCE_ROOT = os.path.normpath(os.path.join(BINDING_DIR, "..", ".."))
sys.path.insert(0, BINDING_DIR)  # `import roam` and `import build_roam_cffi` from the source tree

import roam  # noqa: E402

HEADER = os.environ.get("ROAM_HEADER", os.path.join(SOURCE_ROOT, "plugin_api", "roam.h"))
SDK_DIR = os.environ.get("ROAM_SDK_DIR", os.path.join(SOURCE_ROOT, "sdk"))
CHAIR_OBJ = os.path.join(SDK_DIR, "data", "seats", "blendswap-cc-0-antiquechair.obj")


@pytest.fixture(scope="session")
def bundle():
    path = roam.default_bundle_path()
    assert path is not None, "no model bundle: set ROAM_BUNDLE"
    return path


@pytest.fixture(scope="session")
def chair_points():
    return roam.mesh.load_obj_points(CHAIR_OBJ, count=2000, seed=1)


@pytest.fixture(scope="module")
def ctx(bundle):
    with roam.Context(bundle) as context:
        yield context


@pytest.fixture(scope="module")
def chair(ctx, chair_points):
    return ctx.create_object(chair_points)


@pytest.fixture(scope="module")
def chair_goal(ctx, chair):
    return ctx.solve_goal(chair, "sit", timeout_ms=120000)
