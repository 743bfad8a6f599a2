#include "eval/physics_stability.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "gps/body_capsules.h"

namespace roam::sdk {
namespace {

using math::Vec3;

// A bone whose mean radius is below this (the bones ending in a tip: head, hands) still gets
// volume, so the head and hands can rest on a surface and carry mass.
constexpr float kMinBoneRadius = 0.02f;
// Drive strength per kg of the body below the joint (its subtree). The drive (below) is
// stable at any value, so this only sets how far a loaded joint gives. The weakest case is a
// standing ankle: ~1.8 kg of foot below it but the whole 78 kg body above; 2000/kg gives the
// two ankles ~7000 N·m/rad against the ~650 N·m/rad with which gravity topples the body.
constexpr float kDefaultStiffness = 2000.0f;  // N·m/rad per kg
constexpr float kDefaultDamping = 20.0f;      // N·m·s/rad per kg: ~critical for a limb, 2√(k·m·(0.2 m)²)
constexpr int kSolverIterations = 50;  // drifts change < 0.2 mm from 50 to 100; 10 adds ~8 mm
constexpr float kFriction = 1.0f;
// Collision groups: body parts collide only with the static world, never with each other
// (adjacent capsules overlap by construction).
constexpr int kBodyGroup = 64;  // the first bit past Bullet's predefined groups
constexpr int kStaticGroup = btBroadphaseProxy::StaticFilter;

btVector3 Bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }

Status Invalid(const char* what) { return Status::Error(ROAM_ERROR_INVALID_ARGUMENT, std::string("SimulateGoalPose: ") + what); }

Status Validate(const TriangleMesh& object, std::span<const Vec3> joints, const PhysicsOptions& o, const PhysicsResult* out) {
  if (out == nullptr) return Invalid("out is null");
  if (joints.size() != static_cast<size_t>(kCanonicalJointCount)) return Invalid("need one position per canonical joint");
  const auto finite = [](const Vec3& v) { return v.allFinite(); };
  if (!std::all_of(joints.begin(), joints.end(), finite)) return Invalid("non-finite joint position");
  if (!std::isfinite(o.seconds) || o.seconds <= 0.0f) return Invalid("seconds must be finite and positive");
  if (o.rate_hz < 1 || o.rate_hz > 10000) return Invalid("rate_hz must be in [1, 10000]");
  if (!std::isfinite(o.floor)) return Invalid("non-finite floor");
  if (!std::isfinite(o.density) || o.density <= 0.0f) return Invalid("density must be finite and positive");
  if (!std::isfinite(o.joint_stiffness) || o.joint_stiffness < 0.0f) return Invalid("joint_stiffness must be finite, >= 0");
  if (!std::isfinite(o.joint_damping) || o.joint_damping < 0.0f) return Invalid("joint_damping must be finite, >= 0");
  if (o.seconds * static_cast<float>(o.rate_hz) > 1e7f) return Invalid("too many steps");
  if (object.indices.size() % 3 != 0) return Invalid("mesh index count is not a multiple of 3");
  if (object.positions.size() > static_cast<size_t>(std::numeric_limits<int>::max() / 3)) return Invalid("mesh too large");
  const auto out_of_range = [&](uint32_t i) { return i >= object.positions.size(); };
  if (std::any_of(object.indices.begin(), object.indices.end(), out_of_range)) return Invalid("mesh index out of range");
  if (!std::all_of(object.positions.begin(), object.positions.end(), finite)) return Invalid("non-finite mesh position");
  return Status::Ok();
}

// The feet. Goal poses and the foot IK put the skeleton's sole on the floor: the line from
// the heel (kCanonicalAnkleHeight below the ankle and, as on a real ~26 cm foot, 5 cm behind
// it) through the toe joint to the toe end. The bone capsules around the ankle->toe and
// toe->toe-end bones would reach their radius below that line, so a planted foot would start
// 3 cm inside the floor; instead each foot is a sole capsule lying on the line (raised by its
// radius) plus a post from the ankle down to it, and each toe a capsule on the line too. The
// heel also keeps an upright stance from tipping backwards, which the toe alone lets it do
// (measured: 0.8 m mean drift). The sole follows the foot's frame, taken from the
// ankle->toe bone and the foot's lateral axis (that bone x the toe bone, which bending the toes
// leaves alone). False when the bones are degenerate: the bone capsules are used then.
constexpr float kHeelBehindAnkle = 0.05f;
constexpr float kSoleRadius = 0.025f;
constexpr float kToeRadius = 0.02f;

bool FootFrame(const Vec3& bone, const Vec3& toe_bone, math::Mat3* frame) {
  const Vec3 lateral = bone.cross(toe_bone);
  if (!(lateral.norm() > 1e-3f * bone.norm() * toe_bone.norm()) || !(bone.norm() > 1e-6f)) return false;
  frame->col(0) = bone.normalized();
  frame->col(1) = lateral.normalized();
  frame->col(2) = frame->col(0).cross(frame->col(1));
  return true;
}

// The heel point and the foot's up direction (the rest pose's +Y carried by the foot).
bool FootSole(const Vec3& ankle, const Vec3& toe, const Vec3& toe_end, Vec3* heel, Vec3* up) {
  const std::vector<Vec3>& rest = CanonicalSkeleton().rest_offsets;  // the same for both feet
  math::Mat3 at_rest, now;
  if (!FootFrame(rest[kLeftToeBase], rest[kLeftToeEnd], &at_rest) || !FootFrame(toe - ankle, toe_end - toe, &now)) return false;
  const math::Mat3 turn = now * at_rest.transpose();
  *heel = ankle + turn * Vec3(0.0f, -kCanonicalAnkleHeight, -kHeelBehindAnkle);
  *up = turn * Vec3::UnitY();
  return true;
}

// One joint's drive: three servos (one per Euler axis of the 6-DoF constraint) whose torque
// limit is recomputed every step as stiffness·|angle| + damping·|relative angular velocity|.
// That is a PD spring in statics (a loaded joint settles where k·θ balances the load), but
// unlike Bullet's own 6-DoF springs, which apply k·θ·dt explicitly and must be clipped for
// light bodies such as the hands and feet (leaving a standing ankle far too weak), a servo
// never pushes past its target velocity, so it cannot overshoot or explode at any stiffness.
struct Drive {
  btGeneric6DofSpring2Constraint* joint = nullptr;
  float stiffness = 0.0f;
  float damping = 0.0f;
};

void UpdateDrives(btDynamicsWorld* world, btScalar) {
  for (const Drive& d : *static_cast<std::vector<Drive>*>(world->getWorldUserInfo())) {
    d.joint->calculateTransforms();
    const btVector3 w = d.joint->getRigidBodyB().getAngularVelocity() - d.joint->getRigidBodyA().getAngularVelocity();
    for (int axis = 0; axis < 3; ++axis) {
      const btScalar speed = w.dot(d.joint->getAxis(axis));
      d.joint->setMaxMotorForce(3 + axis, d.stiffness * btFabs(d.joint->getAngle(axis)) + d.damping * btFabs(speed));
    }
  }
}

// Owns every Bullet object of one run. Members are destroyed in reverse order: the world
// first (after the bodies and constraints were taken out of it), then what it referenced.
struct Scene {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  std::vector<int> mesh_indices;
  std::vector<btScalar> mesh_vertices;
  std::unique_ptr<btTriangleIndexVertexArray> mesh_data;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // the mesh shape refers to mesh_data
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btGeneric6DofSpring2Constraint>> joints;
  std::vector<Drive> drives;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

  ~Scene() {
    for (auto& j : joints) world.removeConstraint(j.get());
    for (auto& b : bodies) world.removeRigidBody(b.get());
  }

  btRigidBody* AddBody(std::unique_ptr<btCollisionShape> shape, float mass, const btVector3& inertia, const btTransform& at, int group,
                       int mask) {
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape.get(), inertia);
    info.m_startWorldTransform = at;
    info.m_friction = kFriction;
    shapes.push_back(std::move(shape));
    bodies.push_back(std::make_unique<btRigidBody>(info));
    btRigidBody* body = bodies.back().get();
    if (mass > 0.0f) body->setActivationState(DISABLE_DEACTIVATION);  // sleeping would freeze the drift
    world.addRigidBody(body, group, mask);
    return body;
  }
};

void AddStaticWorld(const TriangleMesh& object, float floor, Scene* s) {
  const auto add = [s](std::unique_ptr<btCollisionShape> shape) {
    s->AddBody(std::move(shape), 0.0f, btVector3(0, 0, 0), btTransform::getIdentity(), kStaticGroup,
               btBroadphaseProxy::AllFilter ^ kStaticGroup);
  };
  add(std::make_unique<btStaticPlaneShape>(btVector3(0, 1, 0), floor));
  if (object.indices.empty()) return;
  s->mesh_indices.assign(object.indices.begin(), object.indices.end());  // Bullet wants int indices
  for (const Vec3& p : object.positions) s->mesh_vertices.insert(s->mesh_vertices.end(), {p.x(), p.y(), p.z()});
  s->mesh_data = std::make_unique<btTriangleIndexVertexArray>(
      object.TriangleCount(), s->mesh_indices.data(), static_cast<int>(3 * sizeof(int)), static_cast<int>(object.positions.size()),
      s->mesh_vertices.data(), static_cast<int>(3 * sizeof(btScalar)));
  add(std::make_unique<btBvhTriangleMeshShape>(s->mesh_data.get(), true));
}

Status Simulate(const TriangleMesh& object, std::span<const Vec3> p, const PhysicsOptions& o, PhysicsResult* out) {
  const std::vector<int>& parents = CanonicalSkeleton().parents;
  const int n = kCanonicalJointCount;
  const auto scene = std::make_unique<Scene>();
  Scene& s = *scene;
  s.world.setGravity(btVector3(0, btScalar(-9.81), 0));
  s.world.getSolverInfo().m_numIterations = kSolverIterations;
  // Bullet pushes penetrating contacts apart at erp2 x depth per step; above 240 Hz erp2
  // shrinks with the step so that speed stays 48 x depth m/s: a penetrating pose is pushed out
  // about as at 240 Hz, not flung harder (random poses started inside the box with stiff joints,
  // 2 s at 2000 Hz: worst drift 52 m without this, 14 m with).
  s.world.getSolverInfo().m_erp2 = std::min(btScalar(0.2), btScalar(0.2 * 240.0 / o.rate_hz));
  // Goal poses overlap the seat by a centimetre or two (the capsules are a coarse body:
  // docs/results.md's penetration curve). Split impulses push every overlap out by position
  // alone, so that start does not launch the body: it settles, and the drift shows by how much.
  s.world.getSolverInfo().m_splitImpulse = 1;
  s.world.getSolverInfo().m_splitImpulsePenetrationThreshold = btScalar(1);
  AddStaticWorld(object, o.floor, &s);

  // Segments: one compound body per joint with children, a capsule per child bone.
  std::vector<btRigidBody*> segment(n, nullptr);
  std::vector<float> mass(n, 0.0f);
  for (int j = 0; j < n; ++j) {
    if (std::find(parents.begin(), parents.end(), j) == parents.end()) continue;  // a tip
    auto compound = std::make_unique<btCompoundShape>();
    std::vector<btScalar> masses;
    const auto add_capsule = [&](const Vec3& from, const Vec3& to, float r) {
      const btVector3 bone = Bt(to - from);
      const btScalar length = bone.length();
      btTransform local(btQuaternion::getIdentity(), Bt(0.5f * (from + to) - p[j]));  // compound frame: at p_j, world axes
      if (length > btScalar(1e-6)) local.setRotation(shortestArcQuat(btVector3(0, 1, 0), bone / length));
      s.shapes.push_back(std::make_unique<btCapsuleShape>(r, length));
      compound->addChildShape(local, s.shapes.back().get());
      masses.push_back(math::kPi * r * r * (length + 4.0f / 3.0f * r) * o.density);
      mass[j] += masses.back();
    };
    for (int c = j + 1; c < n; ++c) {
      if (parents[c] != j) continue;
      Vec3 heel, up;
      if ((j == kLeftFoot || j == kRightFoot) && FootSole(p[j], p[c], p[c + 1], &heel, &up)) {
        const Vec3 lift = kSoleRadius * up;
        add_capsule(heel + lift, p[c] + lift, kSoleRadius);
        const float post = gps::kCanonicalBodyRadius[j];  // ends its own radius above the sole
        add_capsule(p[j], 0.5f * (heel + p[c]) + post * up, post);
      } else if ((j == kLeftToeBase || j == kRightToeBase) && FootSole(p[parents[j]], p[j], p[c], &heel, &up)) {
        add_capsule(p[j] + kToeRadius * up, p[c] + kToeRadius * up, kToeRadius);
      } else {
        add_capsule(p[j], p[c], std::max(0.5f * (gps::kCanonicalBodyRadius[j] + gps::kCanonicalBodyRadius[c]), kMinBoneRadius));
      }
    }
    // Re-centre the children on the centre of mass and principal axes, so the body's
    // transform is where Bullet integrates about.
    btTransform principal;
    btVector3 inertia;
    compound->calculatePrincipalAxisTransform(masses.data(), principal, inertia);
    const btTransform to_principal = principal.inverse();
    for (int i = 0; i < compound->getNumChildShapes(); ++i) {
      compound->updateChildTransform(i, to_principal * compound->getChildTransform(i), i + 1 == compound->getNumChildShapes());
    }
    const btTransform at = btTransform(btQuaternion::getIdentity(), Bt(p[j])) * principal;
    segment[j] = s.AddBody(std::move(compound), mass[j], inertia, at, kBodyGroup, kStaticGroup);
  }
  // Mass below each joint (its subtree), children after parents, so sum backwards.
  std::vector<float> below = mass;
  for (int j = n - 1; j > 0; --j) below[parents[j]] += below[j];

  const float k_per_kg = o.joint_stiffness > 0.0f ? o.joint_stiffness : kDefaultStiffness;
  const float c_per_kg = o.joint_damping > 0.0f ? o.joint_damping : kDefaultDamping;
  for (int c = 1; c < n; ++c) {
    if (segment[c] == nullptr) continue;  // tips ride on their parent's body
    btRigidBody *a = segment[parents[c]], *b = segment[c];
    // Frames at the joint with world axes, so the pose's own relative orientation is zero.
    const btTransform at(btQuaternion::getIdentity(), Bt(p[c]));
    s.joints.push_back(std::make_unique<btGeneric6DofSpring2Constraint>(*a, *b, a->getWorldTransform().inverse() * at,
                                                                        b->getWorldTransform().inverse() * at));
    btGeneric6DofSpring2Constraint* joint = s.joints.back().get();
    joint->setLinearLowerLimit(btVector3(0, 0, 0));
    joint->setLinearUpperLimit(btVector3(0, 0, 0));
    joint->setAngularLowerLimit(btVector3(1, 1, 1));  // lower > upper: free, the servos hold it
    joint->setAngularUpperLimit(btVector3(-1, -1, -1));
    for (int axis = 0; axis < 3; ++axis) {
      joint->setParam(BT_CONSTRAINT_STOP_ERP, btScalar(0.8), axis);  // keep the bones attached
      joint->enableMotor(3 + axis, true);
      joint->setServo(3 + axis, true);
      joint->setServoTarget(3 + axis, 0);
      joint->setTargetVelocity(3 + axis, btScalar(10));  // rad/s: the fastest it returns
      joint->setMaxMotorForce(3 + axis, 0);
    }
    s.world.addConstraint(joint, true);
    s.drives.push_back({joint, k_per_kg * below[c], c_per_kg * below[c]});
  }
  s.world.setInternalTickCallback(UpdateDrives, &s.drives, true);

  // Each joint's position in the frame of the body that carries it.
  std::vector<btRigidBody*> carrier(n);
  std::vector<btVector3> local(n);
  for (int j = 0; j < n; ++j) {
    carrier[j] = segment[j] != nullptr ? segment[j] : segment[parents[j]];
    local[j] = carrier[j]->getWorldTransform().invXform(Bt(p[j]));
  }

  const btScalar dt = btScalar(1) / btScalar(o.rate_hz);
  const long steps = std::lround(static_cast<double>(o.seconds) * o.rate_hz);
  for (long i = 0; i < steps; ++i) s.world.stepSimulation(dt, 0, dt);  // maxSubSteps 0: exactly one step of dt

  *out = PhysicsResult{};
  for (const float m : mass) out->body_mass += m;
  double sum = 0.0;
  for (int j = 0; j < n; ++j) {
    const btVector3 now = carrier[j]->getWorldTransform() * local[j];
    const float drift = (now - Bt(p[j])).length();
    out->joint_drift[j] = std::isfinite(drift) ? drift : std::numeric_limits<float>::infinity();
    sum += out->joint_drift[j];
    out->max_drift = std::max(out->max_drift, out->joint_drift[j]);
  }
  out->mean_drift = static_cast<float>(sum / n);
  return Status::Ok();
}

}  // namespace

Status SimulateGoalPose(const TriangleMesh& object, std::span<const math::Vec3> joint_positions, const PhysicsOptions& options,
                        PhysicsResult* out) {
  ROAM_RETURN_IF_ERROR(Validate(object, joint_positions, options, out));
  return CatchAsStatus("SimulateGoalPose", ROAM_ERROR_INTERNAL, [&] { return Simulate(object, joint_positions, options, out); });
}

}  // namespace roam::sdk
