#pragma once
// The feature model a partner's pose advertises, among the models an ego
// knows: the one whose name and digest both match the pose's, else none
// (the partner is then refused: feature_model_mismatch).

#include <vector>

#include "common/features/feature_model.h"
#include "common/pubsub/messages.h"

namespace actformer::ego {

// `own` first, then `others`; nullptr when neither matches.
const features::FeatureModel* advertised_model(const msg::AgentPose& pose, const features::FeatureModel& own,
                                               const std::vector<features::FeatureModel>& others);

}  // namespace actformer::ego
