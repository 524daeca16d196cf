#pragma once
// The deterministic simulated world: actors moving on the town's paths at a
// fixed time step. Connected vehicles (the ego is connected vehicle 0) have
// actor ids 0..N-1, then unconnected traffic, then pedestrians. The same
// scenario (including its seed) gives a bit-identical sequence of frames.
//
// Kinematics: each actor follows its path at its desired speed; a vehicle
// slows behind another one heading the same way (gap-keeping), and picks a
// successor path from its own seeded stream at the end of each path.
// Crossing traffic inside an intersection is not arbitrated (vehicles may
// overlap there briefly).

#include <cstdint>
#include <vector>

#include "actformer/config/scenario.pb.h"
#include "actformer/msg/world_state.h"
#include "common/config/scenario_loader.h"
#include "common/core/status.h"
#include "common/geometry/rigid_transform.h"
#include "sim_harness/world/rng.h"
#include "sim_harness/world/town.h"

namespace actformer::sim {

enum class ActorClass { kCar = 0, kTruck = 1, kPedestrian = 2, kCyclist = 3 };

struct ActorBox {
  uint32_t id = 0;
  ActorClass actor_class = ActorClass::kCar;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    // length, width, height
  double yaw = 0;
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  bool connected = false;
};

class World {
 public:
  // Fails when the scenario cannot be populated (no lanes, spawn far from any lane).
  static Result<World> create(const config::Scenario& scenario);

  // Advances one frame (1 / rate_hz seconds).
  void step();

  uint64_t frame_id() const { return frame_; }
  uint64_t sim_time_ns() const;
  const Town& town() const { return town_; }
  const config::Scenario& scenario() const { return scenario_; }
  std::vector<ActorBox> actors() const;
  int num_connected() const { return scenario_.connected().count(); }
  // world_T_vehicle of connected vehicle k (vehicle frame: x forward, z up, origin on the ground).
  geometry::Mat4 vehicle_pose(int connected_index) const;

  msg::WorldState to_message() const;

 private:
  struct Mover {
    ActorBox box;
    bool walks;
    int path;
    double s;
    double desired_speed;
    double speed;
    Rng rng;
  };

  World(const config::Scenario& scenario, Town town)
      : scenario_(scenario), digest_(config::scenario_digest(scenario)), town_(std::move(town)) {}
  const std::vector<Path>& paths_of(const Mover& m) const { return m.walks ? town_.walk : town_.drive; }
  void place(Mover& m);
  void advance(Mover& m, double distance);
  double gap_ahead(const Mover& m) const;
  Status spawn_all();

  config::Scenario scenario_;
  uint64_t digest_;
  Town town_;
  std::vector<Mover> movers_;
  uint64_t frame_ = 0;
};

// The 8 corners of a box, world frame; corner i has +x half-size iff bit 0
// is set, +y iff bit 1, +z iff bit 2.
std::array<Eigen::Vector3d, 8> box_corners(const ActorBox& box);

// world_T_vehicle of a vehicle: on the ground under its box centre, x along its heading.
geometry::Mat4 vehicle_pose_of(const ActorBox& box);

// Converts between ActorBox and the message's Actor.
msg::Actor to_message(const ActorBox& box);
ActorBox from_message(const msg::Actor& actor);

}  // namespace actformer::sim
