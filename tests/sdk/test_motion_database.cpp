// The motion database builder (sdk/motiondb): feature round trip, labels, augmentation.
#include <doctest/doctest.h>

#include <cmath>

#include "motiondb/clip_annotation.h"
#include "motiondb/clip_features.h"
#include "motiondb/motion_augment.h"
#include "motiondb/motion_database.h"
#include "motiondb/motion_labels.h"
#include "motiondb/motion_sources.h"
#include "test_paths.h"

namespace {

using namespace roam;
using namespace roam::sdk;
using math::Vec3;

// The bundled Bandai walk (sdk/data), labelled; needs no shared data.
LabelledClip BundledWalk() {
  MotionSource source{"bandai", "dataset-1_walk_normal_001", test::SdkDataPath("motion/bandai/dataset-1_walk_normal_001.bvh"), {}};
  LabelledClip c;
  c.name = source.name;
  Status s = LoadCanonicalClip(source, &c.clip);
  REQUIRE_MESSAGE(s.ok(), s.message);
  s = LabelClip(ClipAnnotation{}, LabelOptions{}, &c);
  REQUIRE_MESSAGE(s.ok(), s.message);
  return c;
}

struct Sample {
  std::vector<float> frame = std::vector<float>(lnsm::kFrameInputSize), goal = std::vector<float>(lnsm::kGoalInputSize),
                     gating = std::vector<float>(lnsm::kGatingInputSize), output = std::vector<float>(lnsm::kOutputSize);
  bool Write(const LabelledClip& c, int t) { return WriteClipSample(c, t, frame, goal, gating, output); }
};

}  // namespace

TEST_CASE("features built from a clip decode back to its joint positions within 1 mm") {
  const LabelledClip c = BundledWalk();
  Sample s;
  float worst_input = 0.0f, worst_output = 0.0f, worst_root = 0.0f;
  for (int t = 1; t + 1 < c.FrameCount(); ++t) {
    REQUIRE(s.Write(c, t));
    std::array<Vec3, lnsm::kJoints> decoded;
    REQUIRE(lnsm::DecodeFrameInputPositions(c.roots[t], s.frame, decoded));
    lnsm::DecodedOutput next;
    REQUIRE(lnsm::DecodeOutput(c.roots[t], lnsm::GoalView{}, s.frame, s.output, &next));
    for (int j = 0; j < lnsm::kJoints; ++j) {
      worst_input = std::max(worst_input, (decoded[j] - c.Positions(t)[j]).norm());
      worst_output = std::max(worst_output, (next.positions[j] - c.Positions(t + 1)[j]).norm());
    }
    worst_root = std::max(worst_root, (next.next_root.position - c.roots[t + 1].position).norm());
  }
  MESSAGE("round trip: input " << worst_input * 1000 << " mm, output " << worst_output * 1000 << " mm, root "
                                << worst_root * 1000 << " mm");
  CHECK(worst_input < 1e-3f);
  CHECK(worst_output < 1e-3f);
  CHECK(worst_root < 1e-3f);
  // The layout adds up to the sizes of docs/lnsm.md.
  CHECK(lnsm::kFrameInputSize == 428);
  CHECK(lnsm::kGoalInputSize == 211);
  CHECK(lnsm::kOutputSize == lnsm::kOutPhaseDelta + 1);
  CHECK_FALSE(s.Write(c, 0));  // no previous frame
  CHECK_FALSE(s.Write(c, c.FrameCount() - 1));
}

TEST_CASE("inverse pose outputs decode through the goal-joint frames") {
  const LabelledClip c = BundledWalk();
  // Any frame's pose works as a goal for the arithmetic.
  const int goal_frame = c.FrameCount() - 5, t = 40;
  lnsm::OutputTarget target;
  const auto keys = ClipKeys(c, t + 1);
  const auto v = ClipVelocities(c, t + 1);
  const auto v0 = ClipVelocities(c, t);
  target.root = c.roots[t];
  target.pose = {{c.Positions(t), lnsm::kJoints}, {c.Rotations(t), lnsm::kJoints}, v0};
  target.next_root = c.roots[t + 1];
  target.next_pose = {{c.Positions(t + 1), lnsm::kJoints}, {c.Rotations(t + 1), lnsm::kJoints}, v};
  target.next_keys = keys;
  target.goal.positions = {c.Positions(goal_frame), lnsm::kJoints};
  std::vector<float> out(lnsm::kOutputSize);
  REQUIRE(lnsm::WriteOutput(target, out));
  std::vector<float> frame(lnsm::kFrameInputSize);
  const auto keys_now = ClipKeys(c, t);
  REQUIRE(lnsm::WriteFrameInput(c.roots[t], target.pose, keys_now, frame));
  lnsm::DecodedOutput decoded;
  REQUIRE(lnsm::DecodeOutput(c.roots[t], target.goal, frame, out, &decoded));
  for (int j = 0; j < lnsm::kJoints; ++j) CHECK((decoded.inverse_positions[j] - c.Positions(t + 1)[j]).norm() < 1e-3f);
}

TEST_CASE("foot contacts on a Bandai walk alternate with the gait") {
  const LabelledClip c = BundledWalk();
  const int n = c.FrameCount();
  double contact[2] = {0, 0};
  std::vector<int> onset_sides;
  for (int f = 0; f < n; ++f) {
    for (int side = 0; side < 2; ++side) {
      contact[side] += c.contacts[f][side];
      if (f > 0 && c.contacts[f][side] > 0.5f && c.contacts[f - 1][side] < 0.5f) onset_sides.push_back(side);
    }
  }
  const double left = contact[0] / n, right = contact[1] / n;
  MESSAGE("left foot in contact " << 100 * left << "%, right " << 100 * right << "%, " << onset_sides.size() << " onsets");
  CHECK(left >= 0.3);
  CHECK(left <= 0.7);
  CHECK(right >= 0.3);
  CHECK(right <= 0.7);
  // A walk steps left, right, left...: most consecutive onsets change foot.
  REQUIRE(onset_sides.size() >= 6);
  int alternations = 0;
  for (size_t i = 1; i < onset_sides.size(); ++i) alternations += onset_sides[i] != onset_sides[i - 1];
  CHECK(alternations >= 0.8 * (onset_sides.size() - 1));
  // The phase runs forward about one cycle per two steps, and the walk is labelled Walk.
  double walk = 0;
  for (int f = 0; f < n; ++f) walk += c.actions[f][lnsm::kWalk];
  CHECK(walk / n > 0.6);
  for (int f = 0; f + 1 < n; ++f) CHECK(c.phase_delta[f] > 0.0f);
}

TEST_CASE("a CMU sit clip gets a Sit range and its goal is the seated frame") {
  ROAM_REQUIRE_SHARED(path, "mocap/cmu/113_15.bvh");
  MotionSource source{"cmu", "113_15", path, {}};
  LabelledClip c;
  ClipAnnotation a;
  Status s = LoadAnnotatedClip(source, ROAM_MOTIONDB_ANNOTATIONS, &c.clip, &a);
  REQUIRE_MESSAGE(s.ok(), s.message);
  REQUIRE(LabelClip(a, LabelOptions{}, &c).ok());
  REQUIRE(c.goal_frame >= 0);
  CHECK(c.goal_action == lnsm::kSit);
  CHECK(c.actions[c.goal_frame][lnsm::kSit] == doctest::Approx(1.0f));
  CHECK(c.Positions(c.goal_frame)[kHips].y() < 0.65f);  // seated
  CHECK(c.actions[0][lnsm::kSit] == 0.0f);             // starts standing
  CHECK(c.actions.back()[lnsm::kSit] == 0.0f);         // and ends standing
  int sit_frames = 0;
  for (const auto& v : c.actions) sit_frames += v[lnsm::kSit] > 0.99f;
  MESSAGE("113_15: " << sit_frames << " fully seated frames of " << c.FrameCount());
  CHECK(sit_frames > 60);
}

TEST_CASE("annotation files are parsed strictly") {
  ClipAnnotation a;
  CHECK(ParseClipAnnotation("sit 10 20 50 60\ngoal 30\nseat 0.45 # comment\n", 100, &a).ok());
  CHECK(a.ranges.size() == 1);
  CHECK(a.ranges[0].ValueAt(15) == doctest::Approx(0.5f));
  CHECK(a.ranges[0].ValueAt(40) == 1.0f);
  CHECK(a.ranges[0].ValueAt(70) == 0.0f);
  CHECK(ParseClipAnnotation("sit 20 10\n", 100, &a).code == ROAM_ERROR_PARSE);       // FULL before START
  CHECK(ParseClipAnnotation("sit 10 20 30\n", 100, &a).code == ROAM_ERROR_PARSE);    // RELEASE without END
  CHECK(ParseClipAnnotation("goal 5\n", 100, &a).code == ROAM_ERROR_PARSE);          // goal without a range
  CHECK(ParseClipAnnotation("sit 1 2\ngoal 500\n", 100, &a).code == ROAM_ERROR_PARSE);  // outside the clip
  CHECK(ParseClipAnnotation("dance 1 2\n", 100, &a).code == ROAM_ERROR_PARSE);
  CHECK(ParseClipAnnotation("sit 1 2 junk\n", 100, &a).code == ROAM_ERROR_PARSE);
}

TEST_CASE("mirroring swaps the sides and twice gives the clip back") {
  const LabelledClip c = BundledWalk();
  LabelledClip m;
  m.clip = MirrorClip(c.clip);
  REQUIRE(LabelClip(ClipAnnotation{}, LabelOptions{}, &m).ok());
  for (int f = 0; f < c.FrameCount(); f += 17) {
    for (int j = 0; j < lnsm::kJoints; ++j) {
      Vec3 p = c.Positions(f)[j];
      p.x() = -p.x();
      CHECK((m.Positions(f)[MirrorJoint(j)] - p).norm() < 1e-4f);
    }
  }
  const Clip twice = MirrorClip(m.clip);
  for (size_t i = 0; i < twice.local_rotations.size(); ++i)
    CHECK(twice.local_rotations[i].coeffs().isApprox(c.clip.local_rotations[i].coeffs(), 1e-6f));
}

TEST_CASE("seat-height retargeting moves the pelvis and keeps the feet") {
  const LabelledClip c = BundledWalk();
  LabelledClip lifted;
  lifted.clip = c.clip;
  std::vector<float> lift(c.FrameCount());
  for (int f = 0; f < c.FrameCount(); ++f) lift[f] = -0.08f * std::sin(f * 0.05f) * std::sin(f * 0.05f);  // down to 8 cm
  REQUIRE(LiftPelvis(lift, true, &lifted.clip).ok());
  REQUIRE(LabelClip(ClipAnnotation{}, LabelOptions{}, &lifted).ok());
  float worst_ankle = 0.0f, worst_hips = 0.0f;
  for (int f = 0; f < c.FrameCount(); ++f) {
    for (int ankle : {kLeftFoot, kRightFoot}) worst_ankle = std::max(worst_ankle, (lifted.Positions(f)[ankle] - c.Positions(f)[ankle]).norm());
    worst_hips = std::max(worst_hips, std::fabs(lifted.Positions(f)[kHips].y() - c.Positions(f)[kHips].y() - lift[f]));
  }
  MESSAGE("ankles moved at most " << worst_ankle * 1000 << " mm");
  CHECK(worst_ankle < 2e-3f);
  CHECK(worst_hips < 1e-5f);
  // Without keep_feet the whole body moves.
  Clip raised = c.clip;
  REQUIRE(LiftPelvis(std::vector<float>(c.FrameCount(), 0.4f), false, &raised).ok());
  CHECK(raised.root_translations[10].y() == doctest::Approx(c.clip.root_translations[10].y() + 0.4f));
  CHECK(LiftPelvis(std::vector<float>(3, 0.0f), true, &raised).code == ROAM_ERROR_INVALID_ARGUMENT);
}

TEST_CASE("the whole database: minutes per action and a held-out split") {
  ROAM_REQUIRE_SHARED(data, "mocap");
  MotionDatabaseOptions o;
  o.data_dir = std::string(ROAM_SHARED_DATA_DIR);
  o.annotation_dir = ROAM_MOTIONDB_ANNOTATIONS;
  MotionDatabase db;
  Status s = BuildMotionDatabase(o, &db);
  REQUIRE_MESSAGE(s.ok(), s.message);
  MESSAGE(db.source_clips << " clips, " << db.TotalFrames() << " frames; minutes idle/walk/sit/lie recorded "
                          << db.source.minutes[0] << "/" << db.source.minutes[1] << "/" << db.source.minutes[2] << "/"
                          << db.source.minutes[3] << ", augmented " << db.augmented.minutes[0] << "/" << db.augmented.minutes[1]
                          << "/" << db.augmented.minutes[2] << "/" << db.augmented.minutes[3]);
  CHECK(db.source_clips == 500);
  for (int a = 0; a < lnsm::kActionCount; ++a) CHECK(db.augmented.minutes[a] > db.source.minutes[a]);
  CHECK(db.augmented.minutes[lnsm::kSit] > 3.0);
  int sit_goals = 0, lie_goals = 0;
  bool validation_sit = false;
  for (const LabelledClip& c : db.clips) {
    sit_goals += c.goal_frame >= 0 && c.goal_action == lnsm::kSit;
    lie_goals += c.goal_frame >= 0 && c.goal_action == lnsm::kLie;
    validation_sit = validation_sit || (c.validation && c.goal_action == lnsm::kSit && c.goal_frame >= 0);
    // A source clip is wholly on one side of the split.
    for (const LabelledClip& d : db.clips)
      if (d.name == c.name) REQUIRE(d.validation == c.validation);
  }
  CHECK(sit_goals >= 4 * 10);
  CHECK(lie_goals >= 20 * 6);
  CHECK(validation_sit);
}
