// Reference pairs: one reference pose on one reference object per action (paper §3.1). The
// goal-pose service transfers a reference pose onto any new seat. The shipped pairs live in
// the model bundle as a model of kind "goal_references" (docs/gps.md "Reference pairs");
// hosts can add their own through the C ABI.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "bundle/model_bundle.h"
#include "gps/pose_priors.h"
#include "gps/spd_energy.h"
#include "ndf/ndf.h"

namespace roam::gps {

enum class GoalAction : int { kSit = 1, kLie = 2 };
const char* GoalActionName(GoalAction action);  // "sit", "lie"

struct GoalReference {
  std::string name;               // e.g. "sit_chair"
  GoalAction action = GoalAction::kSit;
  std::string category;           // "chair", "sofa", or a host's own word
  SpdPose pose;                   // on the reference object, world metres
  std::vector<math::Vec3> cloud;  // the reference object's surface points, world metres
};

struct GoalReferenceSet {
  std::vector<GoalReference> references;
  JointLimits limits;  // E_a's bounds, from the motion data (shared by every action)
};

inline constexpr std::string_view kGoalReferencesKind = "goal_references";
inline constexpr int kMaxReferenceCloudPoints = 1000000;

// Reads a "goal_references" model. ROAM_ERROR_UNSUPPORTED for another kind; ROAM_ERROR_PARSE
// for a missing key or tensor, a wrong shape, an unknown action, a non-finite pose or a cloud
// with fewer than 64 points.
Status LoadGoalReferences(const bundle::ModelData& data, GoalReferenceSet* out);
// The shipped-bundle layout every offline user of goal poses reads (tools, tests, benches):
// the file's "ndf" model and its "goal_references" model, both required.
Status ReadGoalBundle(const std::string& path, ndf::NdfModel* model, GoalReferenceSet* references);
// The inverse, for the offline builder (sdk/tools/references_main.cpp).
bundle::ModelData GoalReferencesToModel(const GoalReferenceSet& set, std::string model_name);

}  // namespace roam::gps
