#include "ego/advertised_model.h"

namespace actformer::ego {

const features::FeatureModel* advertised_model(const msg::AgentPose& pose, const features::FeatureModel& own,
                                               const std::vector<features::FeatureModel>& others) {
  const auto matches = [&pose](const features::FeatureModel& m) {
    return m.digest == pose.feature_model_digest() && m.name() == pose.feature_model();
  };
  if (matches(own)) return &own;
  for (const features::FeatureModel& m : others) {
    if (matches(m)) return &m;
  }
  return nullptr;
}

}  // namespace actformer::ego
