// Open-loop check of the shipped l-NSM on held-out clips: from the recorded state of every
// frame, the Eigen runtime predicts the next one; the joint position error of that one-step
// prediction (in the next root frame) is reported and bounded. The bounds sit above what the
// shipped model measured (docs/lnsm-model-card.md) so a broken model, feature or runtime
// change fails.
#include <doctest/doctest.h>

#include "lnsm/lnsm_network.h"
#include "motiondb/clip_features.h"
#include "motiondb/motion_labels.h"
#include "motiondb/motion_database.h"
#include "test_paths.h"

namespace {

using namespace roam;
using namespace roam::sdk;

// Set from the shipped model (docs/lnsm-model-card.md) with headroom.
constexpr double kWalkJointErrorBoundCm = 1.1;  // measured 0.82
constexpr double kSitJointErrorBoundCm = 0.7;   // measured 0.54

struct OpenLoop {
  double joint_error_cm = 0.0;   // mean over frames and joints, in the next root frame
  double world_error_cm = 0.0;   // the same in world space, through the predicted root
  double copy_error_cm = 0.0;    // copying this frame's pose as the next (no network), root frames
  double root_error_cm = 0.0;    // next root position
  double contact_accuracy = 0.0;
};

OpenLoop Evaluate(const lnsm::LnsmModel& model, const LabelledClip& c) {
  lnsm::LnsmWorkspace w;
  REQUIRE(w.Allocate(model, 1).ok());
  std::vector<float> frame(lnsm::kFrameInputSize), goal(lnsm::kGoalInputSize), gating(lnsm::kGatingInputSize),
      target(lnsm::kOutputSize), out(lnsm::kOutputSize);
  lnsm::LnsmStepJob job;
  job.model = &model;
  job.workspace = &w;
  job.frame_inputs = frame;
  job.goal_inputs = goal;
  job.gating_inputs = gating;
  job.outputs = out;
  OpenLoop r;
  int frames = 0;
  for (int t = 1; t + 1 < c.FrameCount(); ++t, ++frames) {
    REQUIRE(WriteClipSample(c, t, frame, goal, gating, target));
    REQUIRE(job.Run());
    lnsm::DecodedOutput predicted, truth;
    const lnsm::GoalView g = ClipGoal(c, t);
    REQUIRE(lnsm::DecodeOutput(c.roots[t], g, frame, out, &predicted));
    REQUIRE(lnsm::DecodeOutput(c.roots[t], g, frame, target, &truth));
    double e = 0.0;  // in the next root frame: the residuals' difference is the positions' difference
    for (int j = 0; j < lnsm::kJoints; ++j) {
      const int o = lnsm::kOutPose + j * lnsm::kJointFeatures;
      e += math::Vec3(out[o] - target[o], out[o + 1] - target[o + 1], out[o + 2] - target[o + 2]).norm();
    }
    r.joint_error_cm += 100.0 * e / lnsm::kJoints;
    double world = 0.0, copy = 0.0;
    for (int j = 0; j < lnsm::kJoints; ++j) {
      world += (predicted.positions[j] - c.Positions(t + 1)[j]).norm();
      copy += (c.roots[t].ToLocal(c.Positions(t)[j]) - c.roots[t + 1].ToLocal(c.Positions(t + 1)[j])).norm();
    }
    r.world_error_cm += 100.0 * world / lnsm::kJoints;
    r.copy_error_cm += 100.0 * copy / lnsm::kJoints;
    r.root_error_cm += 100.0 * (predicted.next_root.position - truth.next_root.position).norm();
    for (int side = 0; side < 2; ++side) r.contact_accuracy += ((out[lnsm::kOutContacts + side] > 0.5f) == (target[lnsm::kOutContacts + side] > 0.5f)) / 2.0;
  }
  r.joint_error_cm /= frames;
  r.world_error_cm /= frames;
  r.copy_error_cm /= frames;
  r.root_error_cm /= frames;
  r.contact_accuracy /= frames;
  return r;
}

const lnsm::LnsmModel& Shipped() {
  static const lnsm::LnsmModel model = [] {
    lnsm::LnsmModel m;
    const Status s = lnsm::LoadLnsmModelFile(test::SdkPath("models/roam_default.roam"), &m);
    REQUIRE_MESSAGE(s.ok(), s.message);
    return m;
  }();
  return model;
}

LabelledClip Load(const MotionSource& source) {
  LabelledClip c;
  c.name = source.name;
  ClipAnnotation a;
  const Status s = LoadAnnotatedClip(source, ROAM_MOTIONDB_ANNOTATIONS, &c.clip, &a);
  REQUIRE_MESSAGE(s.ok(), s.message);
  REQUIRE(LabelClip(a, LabelOptions{}, &c).ok());
  return c;
}

}  // namespace

TEST_CASE("l-NSM open loop: one-step error on the held-out bundled walk") {
  const LabelledClip c = Load({"bandai", "dataset-1_walk_normal_001", test::SdkDataPath("motion/bandai/dataset-1_walk_normal_001.bvh"), {}});
  const OpenLoop r = Evaluate(Shipped(), c);
  MESSAGE("held-out Bandai walk: joint error " << r.joint_error_cm << " cm (world " << r.world_error_cm
                                                << " cm; copying the pose: " << r.copy_error_cm << " cm), root " << r.root_error_cm << " cm, contacts "
                                                << 100 * r.contact_accuracy << "%");
  CHECK(r.joint_error_cm < kWalkJointErrorBoundCm);
  CHECK(r.joint_error_cm < 0.5 * r.copy_error_cm);  // the network knows where the body goes next
  CHECK(r.contact_accuracy > 0.8);
}

TEST_CASE("l-NSM open loop: one-step error on the held-out CMU get-up clip") {
  ROAM_REQUIRE_SHARED(path, "mocap/cmu/111_11.bvh");
  const LabelledClip c = Load({"cmu", "111_11", path, {}});
  REQUIRE(c.goal_frame >= 0);
  const OpenLoop r = Evaluate(Shipped(), c);
  MESSAGE("held-out CMU 111_11 (seated, gets up): joint error " << r.joint_error_cm << " cm (world " << r.world_error_cm
                                                                 << " cm; copying the pose: " << r.copy_error_cm << " cm), root " << r.root_error_cm
                                                                 << " cm, contacts " << 100 * r.contact_accuracy << "%");
  CHECK(r.joint_error_cm < kSitJointErrorBoundCm);
  CHECK(r.joint_error_cm < r.copy_error_cm);
}
