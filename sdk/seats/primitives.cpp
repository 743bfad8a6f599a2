#include "seats/primitives.h"

#include <algorithm>
#include <cmath>

namespace roam::sdk {
namespace {

constexpr float kPi = math::kPi;

// A uniformly distributed unit vector in the plane (rejection from the square): sqrt only,
// no sin/cos, so it is the same on every libm.
void RandomCircleDirection(Xoshiro256& rng, float* a, float* b) {
  for (;;) {
    const float x = rng.Uniform(-1.0f, 1.0f), y = rng.Uniform(-1.0f, 1.0f);
    const float n2 = x * x + y * y;
    if (n2 > 1.0f || n2 < 1e-6f) continue;
    const float inv = 1.0f / std::sqrt(n2);
    *a = x * inv;
    *b = y * inv;
    return;
  }
}

// A uniform point on the side of a Y-axis tube of radius r, half-length hl, and its outward
// normal: the side shared by cylinders and capsules.
void SampleTubeSide(float r, float hl, Xoshiro256& rng, Vec3* p, Vec3* n) {
  float a, b;
  RandomCircleDirection(rng, &a, &b);
  *p = Vec3(r * a, rng.Uniform(-hl, hl), r * b);
  *n = Vec3(a, 0.0f, b);
}

Vec3 RandomSphereDirection(Xoshiro256& rng) {
  for (;;) {
    const Vec3 v(rng.Uniform(-1.0f, 1.0f), rng.Uniform(-1.0f, 1.0f), rng.Uniform(-1.0f, 1.0f));
    const float n2 = v.squaredNorm();
    if (n2 > 1.0f || n2 < 1e-6f) continue;
    return v / std::sqrt(n2);
  }
}

float Sign(bool positive) { return positive ? 1.0f : -1.0f; }

// Local-space surface sample of a rounded box.
void SampleRoundedBox(const Vec3& h, float r, Xoshiro256& rng, Vec3* p, Vec3* n) {
  const float face[3] = {8.0f * h.y() * h.z(), 8.0f * h.x() * h.z(), 8.0f * h.x() * h.y()};  // both faces per axis
  const float edge[3] = {4.0f * kPi * r * h.x(), 4.0f * kPi * r * h.y(), 4.0f * kPi * r * h.z()};
  const float corner = 4.0f * kPi * r * r;
  float u = rng.UnitFloat() * (face[0] + face[1] + face[2] + edge[0] + edge[1] + edge[2] + corner);
  for (int k = 0; k < 3; ++k) {
    if (u < face[k]) {
      const int j = (k + 1) % 3, l = (k + 2) % 3;
      const float s = Sign(rng.Chance(0.5f));
      (*p)[k] = s * (h[k] + r);
      (*p)[j] = rng.Uniform(-h[j], h[j]);
      (*p)[l] = rng.Uniform(-h[l], h[l]);
      *n = Vec3::Zero();
      (*n)[k] = s;
      return;
    }
    u -= face[k];
  }
  for (int i = 0; i < 3; ++i) {
    if (u < edge[i]) {  // quarter cylinder along axis i
      const int j = (i + 1) % 3, l = (i + 2) % 3;
      float a, b;
      RandomCircleDirection(rng, &a, &b);
      a = std::fabs(a);
      b = std::fabs(b);
      const float sj = Sign(rng.Chance(0.5f)), sl = Sign(rng.Chance(0.5f));
      (*p)[i] = rng.Uniform(-h[i], h[i]);
      (*p)[j] = sj * (h[j] + r * a);
      (*p)[l] = sl * (h[l] + r * b);
      *n = Vec3::Zero();
      (*n)[j] = sj * a;
      (*n)[l] = sl * b;
      return;
    }
    u -= edge[i];
  }
  const Vec3 d = RandomSphereDirection(rng);  // the eight corners form one sphere
  for (int k = 0; k < 3; ++k) (*p)[k] = Sign(d[k] >= 0.0f) * h[k] + r * d[k];
  *n = d;
}

// Triangles are oriented outward by the convexity of every primitive: the face normal must
// point away from the primitive's centre. Zero-area triangles (poles, r = 0) are dropped.
void AddOutward(TriangleMesh* mesh, uint32_t a, uint32_t b, uint32_t c, const Vec3& centre) {
  const Vec3& pa = mesh->positions[a];
  const Vec3 cross = (mesh->positions[b] - pa).cross(mesh->positions[c] - pa);
  if (cross.squaredNorm() < 1e-20f) return;
  const Vec3 centroid = (pa + mesh->positions[b] + mesh->positions[c]) / 3.0f;
  if (cross.dot(centroid - centre) >= 0.0f) {
    mesh->indices.insert(mesh->indices.end(), {a, b, c});
  } else {
    mesh->indices.insert(mesh->indices.end(), {a, c, b});
  }
}

void AddQuad(TriangleMesh* mesh, uint32_t a, uint32_t b, uint32_t c, uint32_t d, const Vec3& centre) {
  AddOutward(mesh, a, b, c, centre);
  AddOutward(mesh, a, c, d, centre);
}

// Grid coordinates along one axis of the outer box [−(h+r), h+r]: the rounded bands get
// kBandSteps steps each (≤ 15° of arc per step, sagitta < 1 % of r), the flat part one step.
std::vector<float> AxisValues(float h, float r) {
  constexpr int kBandSteps = 3;
  std::vector<float> values;
  if (r > 0.0f) {
    for (int k = 0; k < kBandSteps; ++k) values.push_back(-(h + r) + r * k / kBandSteps);
  }
  values.push_back(-h);
  values.push_back(h);
  if (r > 0.0f) {
    for (int k = 1; k <= kBandSteps; ++k) values.push_back(h + r * k / kBandSteps);
  }
  return values;
}

// Rounded box: each face of the outer box (half extents h + r) is gridded and every grid
// point x mapped to q + r·(x − q)/|x − q|, q = x clamped to the inner box: that map is onto
// the rounded surface, flat on the faces, circular on edges and spherical on corners.
void AppendRoundedBox(const Primitive& prim, TriangleMesh* mesh) {
  const Vec3& h = prim.half_extents;
  const float r = prim.radius;
  for (int k = 0; k < 3; ++k) {
    const int j = (k + 1) % 3, l = (k + 2) % 3;
    const std::vector<float> vj = AxisValues(h[j], r), vl = AxisValues(h[l], r);
    for (float s : {-1.0f, 1.0f}) {
      const uint32_t base = static_cast<uint32_t>(mesh->positions.size());
      for (float xj : vj) {
        for (float xl : vl) {
          Vec3 x;
          x[k] = s * (h[k] + r);
          x[j] = xj;
          x[l] = xl;
          const Vec3 q = x.cwiseMax(-h).cwiseMin(h);
          const Vec3 d = x - q;
          const Vec3 local = r > 0.0f ? Vec3(q + r * d.normalized()) : q;
          mesh->positions.push_back(prim.centre + prim.rotation * local);
        }
      }
      const uint32_t nl = static_cast<uint32_t>(vl.size());
      for (uint32_t a = 0; a + 1 < vj.size(); ++a) {
        for (uint32_t b = 0; b + 1 < nl; ++b) {
          AddQuad(mesh, base + a * nl + b, base + (a + 1) * nl + b, base + (a + 1) * nl + b + 1, base + a * nl + b + 1, prim.centre);
        }
      }
    }
  }
}

// Rings of a surface of revolution about local y: ring i has radius radii[i] at height ys[i].
void AppendRevolution(const Primitive& prim, const std::vector<float>& radii, const std::vector<float>& ys, TriangleMesh* mesh) {
  constexpr int kSegments = 40;
  const uint32_t base = static_cast<uint32_t>(mesh->positions.size());
  for (size_t i = 0; i < radii.size(); ++i) {
    for (int s = 0; s < kSegments; ++s) {
      const float angle = 2.0f * kPi * s / kSegments;
      const Vec3 local(radii[i] * std::cos(angle), ys[i], radii[i] * std::sin(angle));
      mesh->positions.push_back(prim.centre + prim.rotation * local);
    }
  }
  for (uint32_t i = 0; i + 1 < radii.size(); ++i) {
    for (uint32_t s = 0; s < kSegments; ++s) {
      const uint32_t t = (s + 1) % kSegments;
      AddQuad(mesh, base + i * kSegments + s, base + (i + 1) * kSegments + s, base + (i + 1) * kSegments + t, base + i * kSegments + t,
              prim.centre);
    }
  }
  // Caps: fans to a centre vertex where the first or last ring is not a point.
  for (size_t end : {size_t{0}, radii.size() - 1}) {
    if (radii[end] <= 0.0f) continue;
    const uint32_t centre_index = static_cast<uint32_t>(mesh->positions.size());
    mesh->positions.push_back(prim.centre + prim.rotation * Vec3(0.0f, ys[end], 0.0f));
    const uint32_t ring = base + static_cast<uint32_t>(end) * kSegments;
    for (uint32_t s = 0; s < kSegments; ++s) AddOutward(mesh, centre_index, ring + s, ring + (s + 1) % kSegments, prim.centre);
  }
}

}  // namespace

float Primitive::SignedDistance(const Vec3& p) const {
  const Vec3 local = rotation.transpose() * (p - centre);
  switch (kind) {
    case PrimitiveKind::kRoundedBox: {
      const Vec3 q = local.cwiseAbs() - half_extents;
      return q.cwiseMax(0.0f).norm() + std::min(q.maxCoeff(), 0.0f) - radius;
    }
    case PrimitiveKind::kCylinder: {
      const float radial = std::sqrt(local.x() * local.x() + local.z() * local.z()) - radius;
      const float axial = std::fabs(local.y()) - half_extents.y();
      const float outside = std::sqrt(std::max(radial, 0.0f) * std::max(radial, 0.0f) + std::max(axial, 0.0f) * std::max(axial, 0.0f));
      return outside + std::min(std::max(radial, axial), 0.0f);
    }
    case PrimitiveKind::kCapsule: {
      const float y = std::clamp(local.y(), -half_extents.y(), half_extents.y());
      return (local - Vec3(0.0f, y, 0.0f)).norm() - radius;
    }
  }
  return 1e30f;
}

float Primitive::SurfaceArea() const {
  const Vec3& h = half_extents;
  const float r = radius;
  switch (kind) {
    case PrimitiveKind::kRoundedBox:
      return 8.0f * (h.x() * h.y() + h.y() * h.z() + h.z() * h.x()) + 4.0f * kPi * r * (h.x() + h.y() + h.z()) + 4.0f * kPi * r * r;
    case PrimitiveKind::kCylinder:
      return 4.0f * kPi * r * h.y() + 2.0f * kPi * r * r;
    case PrimitiveKind::kCapsule:
      return 4.0f * kPi * r * h.y() + 4.0f * kPi * r * r;
  }
  return 0.0f;
}

void Primitive::SampleSurfacePoint(Xoshiro256& rng, Vec3* point, Vec3* normal) const {
  Vec3 p = Vec3::Zero(), n = Vec3::UnitY();
  const float r = radius, hl = half_extents.y();
  switch (kind) {
    case PrimitiveKind::kRoundedBox:
      SampleRoundedBox(half_extents, r, rng, &p, &n);
      break;
    case PrimitiveKind::kCylinder: {
      const float side = 4.0f * kPi * r * hl, caps = 2.0f * kPi * r * r;
      if (rng.UnitFloat() * (side + caps) < side) {
        SampleTubeSide(r, hl, rng, &p, &n);
      } else {
        float a, b;
        do {
          a = rng.Uniform(-1.0f, 1.0f);
          b = rng.Uniform(-1.0f, 1.0f);
        } while (a * a + b * b > 1.0f);
        const float s = Sign(rng.Chance(0.5f));
        p = Vec3(r * a, s * hl, r * b);
        n = Vec3(0.0f, s, 0.0f);
      }
      break;
    }
    case PrimitiveKind::kCapsule: {
      const float side = 4.0f * kPi * r * hl, ends = 4.0f * kPi * r * r;
      if (rng.UnitFloat() * (side + ends) < side) {
        SampleTubeSide(r, hl, rng, &p, &n);
      } else {
        n = RandomSphereDirection(rng);  // upper half of the sphere goes to the upper end
        p = r * n + Vec3(0.0f, n.y() >= 0.0f ? hl : -hl, 0.0f);
      }
      break;
    }
  }
  *point = centre + rotation * p;
  *normal = rotation * n;
}

void Primitive::AppendMesh(TriangleMesh* mesh) const {
  switch (kind) {
    case PrimitiveKind::kRoundedBox:
      AppendRoundedBox(*this, mesh);
      return;
    case PrimitiveKind::kCylinder:
      AppendRevolution(*this, {radius, radius}, {-half_extents.y(), half_extents.y()}, mesh);
      return;
    case PrimitiveKind::kCapsule: {
      constexpr int kRings = 10;  // per hemisphere
      std::vector<float> radii, ys;
      for (int k = 0; k <= kRings; ++k) {  // bottom pole to equator, then equator to top pole
        const float angle = 0.5f * kPi * k / kRings;
        radii.push_back(radius * std::sin(angle));
        ys.push_back(-half_extents.y() - radius * std::cos(angle));
      }
      for (int k = kRings; k >= 0; --k) {
        const float angle = 0.5f * kPi * k / kRings;
        radii.push_back(radius * std::sin(angle));
        ys.push_back(half_extents.y() + radius * std::cos(angle));
      }
      AppendRevolution(*this, radii, ys, mesh);
      return;
    }
  }
}

void Primitive::Bounds(Vec3* lo, Vec3* hi) const {
  // Exact: the inner box (or segment, or disc) swept by the ball of `radius`.
  Vec3 extent = Vec3::Zero();
  const Vec3 axis = rotation.col(1);
  switch (kind) {
    case PrimitiveKind::kRoundedBox:
      extent = rotation.cwiseAbs() * half_extents + Vec3::Constant(radius);
      break;
    case PrimitiveKind::kCylinder:  // segment plus a disc of `radius` normal to the axis
      for (int i = 0; i < 3; ++i) extent[i] = std::fabs(axis[i]) * half_extents.y() + radius * std::sqrt(std::max(0.0f, 1.0f - axis[i] * axis[i]));
      break;
    case PrimitiveKind::kCapsule:
      extent = axis.cwiseAbs() * half_extents.y() + Vec3::Constant(radius);
      break;
  }
  *lo = centre - extent;
  *hi = centre + extent;
}

Primitive MakeBox(const Vec3& centre, const Vec3& half_extents, float rounding, const Mat3& rotation) {
  Primitive p;
  p.kind = PrimitiveKind::kRoundedBox;
  p.centre = centre;
  p.rotation = rotation;
  // The rounding grows the box: keep the outer size as asked by shrinking the inner box.
  const float r = std::min(rounding, 0.95f * half_extents.minCoeff());
  p.half_extents = half_extents - Vec3::Constant(r);
  p.radius = r;
  return p;
}

Primitive MakeCylinder(const Vec3& centre, float half_length, float radius, const Mat3& rotation) {
  Primitive p;
  p.kind = PrimitiveKind::kCylinder;
  p.centre = centre;
  p.rotation = rotation;
  p.half_extents = Vec3(radius, half_length, radius);
  p.radius = radius;
  return p;
}

Primitive MakeCapsule(const Vec3& a, const Vec3& b, float radius) {
  Primitive p;
  p.kind = PrimitiveKind::kCapsule;
  p.centre = 0.5f * (a + b);
  const Vec3 axis = b - a;
  const float length = axis.norm();
  // Any right-handed frame whose y is the segment direction.
  const Vec3 y = length > 0.0f ? Vec3(axis / length) : Vec3::UnitY();
  const Vec3 helper = std::fabs(y.x()) < 0.9f ? Vec3::UnitX() : Vec3::UnitZ();
  const Vec3 z = helper.cross(y).normalized();
  const Vec3 x = y.cross(z);
  p.rotation.col(0) = x;
  p.rotation.col(1) = y;
  p.rotation.col(2) = z;
  p.half_extents = Vec3(radius, 0.5f * length, radius);
  p.radius = radius;
  return p;
}

Mat3 TiltAboutX(const Vec3& up) {
  const Vec3 y = Vec3(0.0f, up.y(), up.z()) / std::sqrt(up.y() * up.y() + up.z() * up.z());
  Mat3 r;
  r.col(0) = Vec3::UnitX();
  r.col(1) = y;
  r.col(2) = Vec3(0.0f, -y.z(), y.y());
  return r;
}

}  // namespace roam::sdk
