"""Tiny mesh helpers in pure Python + numpy: read an OBJ's `v` / `f` lines, sample its surface.

Context.create_object(mesh_path=...) lets the library do the same; these exist so a host can
hand the SDK a point cloud of its own making (the usual case in an engine). No C calls: any thread.
"""
import numpy as np


def load_obj(path):
    """(vertices (V, 3) float64, triangles (T, 3) int64) from an OBJ file: `v` and `f` lines only.
    Polygons are fanned into triangles; `f` indices may be negative and carry /vt/vn parts."""
    vertices, faces = [], []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v" and len(parts) >= 4:
                vertices.append([float(x) for x in parts[1:4]])
            elif parts[0] == "f" and len(parts) >= 4:
                index = [int(p.split("/")[0]) for p in parts[1:]]
                index = [i - 1 if i > 0 else len(vertices) + i for i in index]
                for k in range(1, len(index) - 1):
                    faces.append((index[0], index[k], index[k + 1]))
    v = np.asarray(vertices, dtype=np.float64).reshape(-1, 3)
    t = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    if t.size and (t.min() < 0 or t.max() >= len(v)):
        raise ValueError("%s: a face refers to a vertex that does not exist" % path)
    return v, t


def sample_surface(vertices, triangles, count, seed=1):
    """`count` points (count, 3) float32 on the triangles, area-weighted, uniform inside each
    triangle; the same seed gives the same points."""
    v = np.asarray(vertices, dtype=np.float64)
    t = np.asarray(triangles, dtype=np.int64)
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    if not np.isfinite(area).all() or area.sum() <= 0:
        raise ValueError("the mesh has no surface to sample")
    rng = np.random.default_rng(seed)
    chosen = rng.choice(len(t), size=count, p=area / area.sum())
    u, w = rng.random(count), rng.random(count)
    flip = u + w > 1.0
    u[flip], w[flip] = 1.0 - u[flip], 1.0 - w[flip]
    points = a[chosen] + u[:, None] * (b[chosen] - a[chosen]) + w[:, None] * (c[chosen] - a[chosen])
    return points.astype(np.float32)


def load_obj_points(path, count=2000, seed=1):
    """sample_surface(*load_obj(path), count, seed)."""
    return sample_surface(*load_obj(path), count, seed)
