#include "sim_harness/render/frame_view.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <opencv2/imgproc.hpp>

#include "common/config/scenario_loader.h"
#include "sim_harness/render/scene_renderer.h"

namespace actformer::sim {
namespace {

cv::Scalar bgr(const cv::Vec3b& c) { return {double(c[0]), double(c[1]), double(c[2])}; }

// The top view's legend colours (for people; the camera images use the scene's paints).
cv::Scalar legend_color(const ActorBox& actor) {
  if (actor.connected) return {60, 210, 60};
  switch (actor.actor_class) {
    case ActorClass::kPedestrian: return {40, 90, 235};
    case ActorClass::kTruck: return {200, 120, 40};
    case ActorClass::kCyclist: return {200, 60, 200};
    case ActorClass::kCar: break;
  }
  return {200, 200, 200};
}

}  // namespace

void draw_ground_truth(const geometry::PinholeCamera& camera, const geometry::Mat4& world_T_camera,
                       const std::vector<ActorBox>& actors, CameraBuffers& buffers) {
  std::set<int32_t> visible;
  for (int y = 0; y < buffers.instance.rows; ++y) {
    const int32_t* row = buffers.instance.ptr<int32_t>(y);
    for (int x = 0; x < buffers.instance.cols; ++x) visible.insert(row[x]);
  }
  const geometry::Mat4 camera_T_world = geometry::inverse_rigid(world_T_camera);
  static const int edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                   {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (const ActorBox& actor : actors) {
    if (!visible.count(actor_instance(actor.id))) continue;
    std::array<Eigen::Vector3d, 8> cam;
    const auto corners = box_corners(actor);
    for (int i = 0; i < 8; ++i) cam[i] = (camera_T_world * corners[i].homogeneous()).head<3>();
    for (const auto& e : edges) {
      Eigen::Vector3d a = cam[e[0]], b = cam[e[1]];
      const double near = 0.1;
      if (a.z() < near && b.z() < near) continue;
      if (a.z() < near) a = a + (b - a) * ((near - a.z()) / (b.z() - a.z()));
      if (b.z() < near) b = b + (a - b) * ((near - b.z()) / (a.z() - b.z()));
      auto pixel = [&](const Eigen::Vector3d& p) {  // cv::line clips; keep ints in range
        return cv::Point(static_cast<int>(std::clamp(camera.fx * p.x() / p.z() + camera.cx, -1e5, 1e5)),
                         static_cast<int>(std::clamp(camera.fy * p.y() / p.z() + camera.cy, -1e5, 1e5)));
      };
      cv::line(buffers.rgb, pixel(a), pixel(b), actor.connected ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 255, 255), 2,
               cv::LINE_AA);
    }
  }
}

cv::Mat draw_top_view(const World& world, const Eigen::Vector2d& center, double half_extent_m, int pixels,
                      int focus_vehicle) {
  cv::Mat view(pixels, pixels, CV_8UC3, cv::Scalar(40, 40, 40));
  const double scale = pixels / (2 * half_extent_m);
  auto to_px = [&](const Eigen::Vector2d& p) {  // north up
    return cv::Point(static_cast<int>(std::lround((p.x() - center.x() + half_extent_m) * scale)),
                     static_cast<int>(std::lround((center.y() + half_extent_m - p.y()) * scale)));
  };
  auto polygon = [&](const std::vector<Eigen::Vector2d>& points, const cv::Scalar& color) {
    std::vector<cv::Point> px;
    for (const auto& p : points) px.push_back(to_px(p));
    cv::fillConvexPoly(view, px, color, cv::LINE_AA);
  };
  for (const GroundPatch& patch : world.town().ground) {
    polygon({patch.corners.begin(), patch.corners.end()}, bgr(surface_color(patch.surface)));
  }
  for (const Building& b : world.town().buildings) {
    const Eigen::Vector2d h = 0.5 * b.size;
    polygon({b.center + Eigen::Vector2d(-h.x(), -h.y()), b.center + Eigen::Vector2d(h.x(), -h.y()),
             b.center + Eigen::Vector2d(h.x(), h.y()), b.center + Eigen::Vector2d(-h.x(), h.y())},
            cv::Scalar(150, 170, 190));
  }
  // Camera footprints of the focus vehicle: each camera's horizontal FOV to 60 m.
  const config::Scenario& scenario = world.scenario();
  const geometry::Mat4 world_T_vehicle = world.vehicle_pose(focus_vehicle);
  cv::Mat overlay = view.clone();
  for (const geometry::PinholeCamera& cam : config::camera_rig_of(scenario)) {
    const geometry::Mat4 world_T_camera = world_T_vehicle * cam.vehicle_T_camera;
    const Eigen::Vector3d origin = world_T_camera.topRightCorner<3, 1>();
    std::vector<Eigen::Vector2d> fan = {origin.head<2>()};
    for (double u : {0.0, double(cam.width)}) {
      const Eigen::Vector3d ray_cam((u - cam.cx) / cam.fx, 0, 1);
      const Eigen::Vector3d ray = world_T_camera.topLeftCorner<3, 3>() * ray_cam;
      fan.push_back(origin.head<2>() + 60.0 * ray.head<2>().normalized());
    }
    polygon(fan, cv::Scalar(0, 200, 255));
  }
  cv::addWeighted(overlay, 0.75, view, 0.25, 0, view);
  for (const ActorBox& actor : world.actors()) {
    const cv::RotatedRect r(to_px(actor.center.head<2>()), cv::Size2f(float(actor.size.x() * scale), float(actor.size.y() * scale)),
                            float(-actor.yaw * 180.0 / 3.14159265358979323846));
    cv::Point2f corners[4];
    r.points(corners);
    std::vector<cv::Point> px(corners, corners + 4);
    cv::fillConvexPoly(view, px, legend_color(actor), cv::LINE_AA);
    if (actor.connected) {
      cv::putText(view, std::to_string(actor.id), to_px(actor.center.head<2>()) + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX,
                  0.5, actor.id == uint32_t(focus_vehicle) ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
  }
  // The focus vehicle's BEV range.
  const geometry::BevGridSpec grid = config::bev_grid_of(scenario);
  std::vector<cv::Point> range;
  for (const auto& [x, y] : {std::pair{grid.x_min, grid.y_min}, {grid.x_max, grid.y_min}, {grid.x_max, grid.y_max}, {grid.x_min, grid.y_max}}) {
    const Eigen::Vector4d p = world_T_vehicle * Eigen::Vector4d(x, y, 0, 1);
    range.push_back(to_px(p.head<2>()));
  }
  cv::polylines(view, range, true, cv::Scalar(0, 0, 255), 2, cv::LINE_AA);
  cv::putText(view, "BEV top view, vehicle " + std::to_string(focus_vehicle) + " (red: BEV range, orange: cameras)",
              {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return view;
}

cv::Mat tile_cameras(const std::vector<cv::Mat>& images, const std::vector<std::string>& names, int columns) {
  const int rows = (static_cast<int>(images.size()) + columns - 1) / columns;
  const int w = images.at(0).cols, h = images.at(0).rows;
  cv::Mat tiled(rows * h, columns * w, CV_8UC3, cv::Scalar(0, 0, 0));
  for (std::size_t i = 0; i < images.size(); ++i) {
    cv::Mat cell = tiled(cv::Rect(static_cast<int>(i % columns) * w, static_cast<int>(i / columns) * h, w, h));
    images[i].copyTo(cell);
    cv::putText(cell, names[i], {10, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  }
  return tiled;
}

}  // namespace actformer::sim
