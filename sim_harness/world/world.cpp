#include "sim_harness/world/world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/config/scenario_loader.h"

namespace actformer::sim {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

Eigen::Vector3d size_of(ActorClass c, Rng& rng) {
  switch (c) {
    case ActorClass::kCar: return {rng.uniform(4.2, 4.9), rng.uniform(1.8, 2.0), rng.uniform(1.45, 1.7)};
    case ActorClass::kTruck: return {rng.uniform(7.0, 9.0), 2.5, rng.uniform(3.0, 3.5)};
    case ActorClass::kPedestrian: return {0.6, 0.6, rng.uniform(1.6, 1.9)};
    case ActorClass::kCyclist: return {1.8, 0.6, 1.7};
  }
  return {1, 1, 1};
}

}  // namespace

uint64_t World::sim_time_ns() const {
  return static_cast<uint64_t>(std::llround(static_cast<double>(frame_) * 1e9 / scenario_.rate_hz()));
}

void World::place(Mover& m) {
  const Path& path = paths_of(m)[m.path];
  const Eigen::Vector2d p = path.line.point_at(m.s), t = path.line.tangent_at(m.s);
  m.box.center = {p.x(), p.y(), 0.5 * m.box.size.z()};
  m.box.yaw = std::atan2(t.y(), t.x());
  m.box.velocity = t * m.speed;
}

void World::advance(Mover& m, double distance) {
  m.s += distance;
  const double crossing_probability = scenario_.pedestrians().crossing_probability();
  for (int guard = 0; guard < 16; ++guard) {
    const Path& path = paths_of(m)[m.path];
    if (m.s <= path.line.length()) break;
    if (path.successors.empty()) {
      m.s = path.line.length();
      m.speed = 0;
      break;
    }
    m.s -= path.line.length();
    std::vector<int> options = path.successors;
    if (m.walks) {
      const bool cross = m.rng.chance(crossing_probability);
      std::vector<int> preferred;
      for (int s : options) {
        if ((town_.walk[s].kind == PathKind::kCrossing) == cross) preferred.push_back(s);
      }
      if (!preferred.empty()) options = preferred;
    }
    m.path = options[m.rng.index(options.size())];
  }
  place(m);
}

double World::gap_ahead(const Mover& m) const {
  const Eigen::Vector2d heading(std::cos(m.box.yaw), std::sin(m.box.yaw));
  double gap = std::numeric_limits<double>::infinity();
  for (const Mover& o : movers_) {
    if (&o == &m || o.walks) continue;
    const Eigen::Vector2d rel = o.box.center.head<2>() - m.box.center.head<2>();
    const double along = rel.dot(heading);
    if (along <= 0 || along > 40) continue;
    const double lateral = std::abs(rel.x() * heading.y() - rel.y() * heading.x());
    const double alignment = std::cos(o.box.yaw - m.box.yaw);
    if (lateral > 1.8 || alignment < 0.7) continue;
    gap = std::min(gap, along - 0.5 * (m.box.size.x() + o.box.size.x()));
  }
  return gap;
}

void World::step() {
  const double dt = 1.0 / scenario_.rate_hz();
  std::vector<double> speeds(movers_.size());
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    const Mover& m = movers_[i];
    double target = m.desired_speed;
    if (!m.walks) {
      const double gap = gap_ahead(m);
      const double safe = 3.0 + 1.2 * m.speed;  // standstill gap + time headway
      if (gap < safe) target = std::clamp((gap - 3.0) / 1.2, 0.0, target);
    }
    speeds[i] = std::min(target, m.speed + 2.5 * dt);  // comfortable acceleration, immediate braking
  }
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    movers_[i].speed = speeds[i];
    advance(movers_[i], speeds[i] * dt);
  }
  ++frame_;
}

Status World::spawn_all() {
  const config::Scenario& sc = scenario_;
  std::vector<int> lanes, sidewalks;
  for (int i = 0; i < static_cast<int>(town_.drive.size()); ++i) {
    if (town_.drive[i].kind == PathKind::kDriveLane) lanes.push_back(i);
  }
  for (int i = 0; i < static_cast<int>(town_.walk.size()); ++i) {
    if (town_.walk[i].kind == PathKind::kSidewalk) sidewalks.push_back(i);
  }
  if (lanes.empty()) return Status::invalid_argument(sc.name() + ": the town has no drive lanes");

  auto clear_of_others = [&](const Mover& m) {
    for (const Mover& o : movers_) {
      if (o.walks == m.walks && (o.box.center - m.box.center).norm() < (m.walks ? 1.0 : 9.0)) return false;
    }
    return true;
  };
  auto add = [&](ActorClass c, bool connected, bool walks, double vmin, double vmax, const config::Spawn* spawn) -> Status {
    const uint32_t id = static_cast<uint32_t>(movers_.size());
    Mover m{{}, walks, 0, 0, 0, 0, Rng(sc.seed(), id)};
    m.box.id = id;
    m.box.actor_class = c;
    m.box.connected = connected;
    m.box.size = size_of(c, m.rng);
    m.desired_speed = m.speed = m.rng.uniform(vmin, vmax);
    if (spawn != nullptr && spawn->has_x_m() && spawn->has_y_m()) {
      const Eigen::Vector2d target(spawn->x_m(), spawn->y_m());
      const Eigen::Vector2d want(std::cos(spawn->heading_deg() * kDegToRad), std::sin(spawn->heading_deg() * kDegToRad));
      double best = std::numeric_limits<double>::infinity();
      for (int lane : lanes) {
        const Polyline& line = town_.drive[lane].line;
        const double s = line.project(target);
        const double d = (line.point_at(s) - target).norm();
        if (line.tangent_at(s).dot(want) > 0 && d < best) {
          best = d;
          m.path = lane;
          m.s = s;
        }
      }
      if (best > 15) {
        return Status::invalid_argument(sc.name() + ": connected.spawn[" + std::to_string(id) + "] is " +
                                        std::to_string(best) + " m from any lane heading that way");
      }
      place(m);
      movers_.push_back(std::move(m));
      return Status::ok();
    }
    const std::vector<int>& pool = walks ? sidewalks : lanes;
    if (pool.empty()) return Status::ok();  // no walkways: no pedestrians
    for (int attempt = 0; attempt < 200; ++attempt) {
      m.path = pool[m.rng.index(pool.size())];
      m.s = m.rng.uniform(0, paths_of(m)[m.path].line.length());
      place(m);
      if (clear_of_others(m)) break;
    }
    movers_.push_back(std::move(m));
    return Status::ok();
  };

  for (int k = 0; k < sc.connected().count(); ++k) {
    const config::Spawn* spawn = k < sc.connected().spawn_size() ? &sc.connected().spawn(k) : nullptr;
    if (Status s = add(ActorClass::kCar, true, false, sc.connected().speed_min_mps(), sc.connected().speed_max_mps(), spawn);
        !s.is_ok()) {
      return s;
    }
  }
  Rng mix(sc.seed(), 0x7a11c);
  for (int k = 0; k < sc.traffic().count(); ++k) {
    const ActorClass c = mix.chance(sc.traffic().truck_fraction()) ? ActorClass::kTruck : ActorClass::kCar;
    (void)add(c, false, false, sc.traffic().speed_min_mps(), sc.traffic().speed_max_mps(), nullptr);
  }
  for (int k = 0; k < sc.pedestrians().count(); ++k) {
    (void)add(ActorClass::kPedestrian, false, true, sc.pedestrians().speed_min_mps(), sc.pedestrians().speed_max_mps(),
              nullptr);
  }
  return Status::ok();
}

Result<World> World::create(const config::Scenario& scenario) {
  World world(scenario, build_town(scenario.town(), scenario.seed()));
  if (Status s = world.spawn_all(); !s.is_ok()) return s;
  return world;
}

std::vector<ActorBox> World::actors() const {
  std::vector<ActorBox> boxes;
  boxes.reserve(movers_.size());
  for (const Mover& m : movers_) boxes.push_back(m.box);
  return boxes;
}

geometry::Mat4 World::vehicle_pose(int connected_index) const {
  return vehicle_pose_of(movers_.at(static_cast<std::size_t>(connected_index)).box);
}

std::array<Eigen::Vector3d, 8> box_corners(const ActorBox& box) {
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::array<Eigen::Vector3d, 8> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sign((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
    corners[i] = box.center + yaw * sign.cwiseProduct(box.size);
  }
  return corners;
}

geometry::Mat4 vehicle_pose_of(const ActorBox& box) {
  return geometry::make_transform({box.center.x(), box.center.y(), 0.0}, box.yaw);
}

msg::Actor to_message(const ActorBox& box) {
  msg::Actor a;
  a.id(box.id);
  a.object_class(static_cast<msg::ObjectClass>(box.actor_class));
  a.center({box.center.x(), box.center.y(), box.center.z()});
  a.size({box.size.x(), box.size.y(), box.size.z()});
  a.yaw(box.yaw);
  a.velocity({box.velocity.x(), box.velocity.y()});
  a.connected(box.connected);
  return a;
}

ActorBox from_message(const msg::Actor& a) {
  ActorBox box;
  box.id = a.id();
  box.actor_class = static_cast<ActorClass>(a.object_class());
  box.center = {a.center()[0], a.center()[1], a.center()[2]};
  box.size = {a.size()[0], a.size()[1], a.size()[2]};
  box.yaw = a.yaw();
  box.velocity = {a.velocity()[0], a.velocity()[1]};
  box.connected = a.connected();
  return box;
}

msg::WorldState World::to_message() const {
  msg::WorldState state;
  state.frame_id(frame_);
  state.sim_time_ns(sim_time_ns());
  state.scenario_digest(digest_);
  state.last_frame(frame_ + 1 >= static_cast<uint64_t>(scenario_.frames()));
  std::vector<msg::Actor> actors;
  actors.reserve(movers_.size());
  for (const Mover& m : movers_) actors.push_back(sim::to_message(m.box));
  state.actors(std::move(actors));
  return state;
}

}  // namespace actformer::sim
