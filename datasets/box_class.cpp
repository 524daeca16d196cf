#include "datasets/box_class.h"

namespace actformer::datasets {

BoxClass box_class_of_nuscenes_category(std::string_view category) {
  const auto starts = [&](std::string_view prefix) { return category.substr(0, prefix.size()) == prefix; };
  if (category == "vehicle.car" || starts("vehicle.emergency.")) return BoxClass::kCar;
  if (category == "vehicle.truck" || starts("vehicle.bus.") || category == "vehicle.trailer" || category == "vehicle.construction") {
    return BoxClass::kTruck;
  }
  if (starts("human.pedestrian.")) return BoxClass::kPedestrian;
  if (category == "vehicle.bicycle" || category == "vehicle.motorcycle") return BoxClass::kCyclist;
  return BoxClass::kOther;
}

const char* nuscenes_category_of(BoxClass object_class) {
  switch (object_class) {
    case BoxClass::kCar: return "vehicle.car";
    case BoxClass::kTruck: return "vehicle.truck";
    case BoxClass::kPedestrian: return "human.pedestrian.adult";
    case BoxClass::kCyclist: return "vehicle.bicycle";
    case BoxClass::kOther: break;
  }
  return "movable_object.debris";
}

}  // namespace actformer::datasets
