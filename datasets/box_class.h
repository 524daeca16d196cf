#pragma once
// The class of an annotated box as the project counts it (the values are
// those of the simulator's actor classes and of msg::ObjectClass: car 0,
// truck 1, pedestrian 2, cyclist 3), and how each format's class names map
// to it. kOther: a class the project does not detect (barriers, cones, ...).

#include <string>
#include <string_view>

namespace actformer::datasets {

enum class BoxClass { kCar = 0, kTruck = 1, kPedestrian = 2, kCyclist = 3, kOther = 4 };

// nuScenes / V2X-Sim category names: vehicle.car and vehicle.emergency.* are
// cars; vehicle.truck, vehicle.bus.*, vehicle.trailer and
// vehicle.construction trucks; human.pedestrian.* pedestrians;
// vehicle.bicycle and vehicle.motorcycle cyclists; anything else kOther.
BoxClass box_class_of_nuscenes_category(std::string_view category);
// The category the V2X-Sim writer gives each class ("vehicle.car",
// "vehicle.truck", "human.pedestrian.adult", "vehicle.bicycle"; kOther: "movable_object.debris").
const char* nuscenes_category_of(BoxClass object_class);

}  // namespace actformer::datasets
