#include "datasets/v2x_sim_index.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace actformer::datasets {
namespace {

std::string row_of(const std::string& folder, const char* table, std::size_t row) {
  return folder + "/" + table + ".json: row " + std::to_string(row);
}

Status field_error(const std::string& folder, const char* table, std::size_t row, const char* field, const std::string& problem) {
  return Status::invalid_argument(row_of(folder, table, row) + ": field '" + field + "': " + problem);
}

}  // namespace

Result<AgentChannel> split_agent_channel(const std::string& channel) {
  const std::size_t pos = channel.rfind("_id_");
  std::size_t end = pos == std::string::npos ? pos : pos + 4;
  while (end != std::string::npos && end < channel.size() && end - pos - 4 < 6 && std::isdigit(static_cast<unsigned char>(channel[end]))) ++end;
  if (pos == std::string::npos || end == pos + 4) {
    return Status::invalid_argument("channel '" + channel + "' has no agent suffix _id_<a>");
  }
  AgentChannel out;
  out.agent = static_cast<uint32_t>(std::stoul(channel.substr(pos + 4, end - pos - 4)));
  out.name = channel.substr(0, pos) + channel.substr(end);
  return out;
}

Result<geometry::PinholeCamera> camera_of_sample_data(const NuscenesTables& tables, std::size_t sd, const std::string& folder) {
  const NuscenesSampleData& data = tables.sample_data[sd];
  const std::size_t cs = tables.calibrated_by_token.at(data.calibrated_sensor_token);
  const NuscenesCalibratedSensor& calibrated = tables.calibrated_sensors[cs];
  if (!calibrated.has_intrinsic) return field_error(folder, "calibrated_sensor", cs, "camera_intrinsic", "a camera needs a 3 x 3 intrinsic");
  const Eigen::Matrix3d& k = calibrated.intrinsic;
  if (k(0, 1) != 0 || k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || k(2, 2) != 1) {
    return field_error(folder, "calibrated_sensor", cs, "camera_intrinsic", "must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (no skew)");
  }
  if (data.width <= 0 || data.height <= 0 || data.width > 100000 || data.height > 100000) {
    return field_error(folder, "sample_data", sd, data.width <= 0 || data.width > 100000 ? "width" : "height", "must be in [1, 100000] pixels");
  }
  geometry::PinholeCamera camera;
  camera.width = static_cast<int>(data.width);
  camera.height = static_cast<int>(data.height);
  camera.fx = k(0, 0);
  camera.fy = k(1, 1);
  camera.cx = k(0, 2);
  camera.cy = k(1, 2);
  camera.vehicle_T_camera = calibrated.ego_T_sensor;
  const Status valid = camera.validate();
  if (!valid.is_ok()) return field_error(folder, "calibrated_sensor", cs, "camera_intrinsic", valid.message());
  return camera;
}

Result<std::vector<V2xSimSceneIndex>> index_v2x_sim(const NuscenesTables& t, const std::string& folder, const FileExists& exists) {
  std::vector<std::vector<std::size_t>> data_of_sample(t.samples.size()), annotations_of_sample(t.samples.size());
  for (std::size_t i = 0; i < t.sample_data.size(); ++i) data_of_sample[t.sample_by_token.at(t.sample_data[i].sample_token)].push_back(i);
  for (std::size_t i = 0; i < t.annotations.size(); ++i) annotations_of_sample[t.sample_by_token.at(t.annotations[i].sample_token)].push_back(i);

  std::vector<V2xSimSceneIndex> scenes;
  for (std::size_t s = 0; s < t.scenes.size(); ++s) {
    const NuscenesScene& scene = t.scenes[s];
    V2xSimSceneIndex index;
    index.scene.name = scene.name;
    // The samples, in order.
    std::set<std::size_t> seen;
    for (std::string token = scene.first_sample_token; !token.empty();) {
      const std::size_t row = t.sample_by_token.at(token);
      if (!seen.insert(row).second) return field_error(folder, "sample", row, "next", "the samples of scene '" + scene.name + "' loop");
      if (t.samples[row].scene_token != scene.token) {
        return field_error(folder, "sample", row, "scene_token", "the sample follows scene '" + scene.name + "' but names another scene");
      }
      index.frames.push_back({row, {}, annotations_of_sample[row]});
      index.scene.file_indices.push_back(static_cast<uint64_t>(std::max<int64_t>(0, t.samples[row].timestamp)));
      token = t.samples[row].next;
    }
    if (static_cast<int64_t>(index.frames.size()) != scene.nbr_samples) {
      return field_error(folder, "scene", s, "nbr_samples", "says " + std::to_string(scene.nbr_samples) + ", the chain of samples has " +
                                                                std::to_string(index.frames.size()));
    }
    // The agents (not the road-side unit) and, per sample, their cameras.
    std::vector<std::map<uint32_t, std::vector<std::pair<std::size_t, std::size_t>>>> cameras(index.frames.size());  // agent -> (sensor row, sd)
    std::set<uint32_t> agents;
    for (std::size_t f = 0; f < index.frames.size(); ++f) {
      for (std::size_t sd : data_of_sample[index.frames[f].sample]) {
        const NuscenesSampleData& data = t.sample_data[sd];
        const std::size_t sensor = t.sensor_by_token.at(t.calibrated_sensors[t.calibrated_by_token.at(data.calibrated_sensor_token)].sensor_token);
        auto channel = split_agent_channel(t.sensors[sensor].channel);
        if (!channel.is_ok()) return field_error(folder, "sensor", sensor, "channel", channel.status().message());
        if (channel->agent == 0) continue;
        agents.insert(channel->agent);
        if (t.sensors[sensor].modality != "camera" || !data.is_key_frame) continue;
        auto camera = camera_of_sample_data(t, sd, folder);
        if (!camera.is_ok()) return camera.status();
        if (!exists(data.filename)) return field_error(folder, "sample_data", sd, "filename", "no image file '" + data.filename + "'");
        auto& list = cameras[f][channel->agent];
        if (std::any_of(list.begin(), list.end(), [&](const auto& c) { return c.first == sensor; })) {
          return field_error(folder, "sample_data", sd, "calibrated_sensor_token", "a second key frame of channel '" + t.sensors[sensor].channel + "' in one sample");
        }
        list.emplace_back(sensor, sd);
      }
    }
    index.scene.agents.assign(agents.begin(), agents.end());
    for (std::size_t f = 0; f < index.frames.size(); ++f) {
      for (uint32_t agent : index.scene.agents) {
        auto list = cameras[f][agent];
        if (list.empty()) {
          return Status::invalid_argument(folder + "/sample_data.json: agent " + std::to_string(agent) + " of scene '" + scene.name +
                                          "' has no camera (a sample_data of a sensor of modality 'camera', is_key_frame true) in sample '" +
                                          t.samples[index.frames[f].sample].token + "'");
        }
        std::sort(list.begin(), list.end());
        V2xSimAgentFrame agent_frame{agent, {}};
        for (const auto& [sensor, sd] : list) agent_frame.cameras.push_back(sd);
        index.frames[f].agents.push_back(std::move(agent_frame));
      }
    }
    index.scene.frame_count = index.frames.size();
    scenes.push_back(std::move(index));
  }
  return scenes;
}

}  // namespace actformer::datasets
