#include "sim_harness/render/appearance.h"

#include <algorithm>
#include <cmath>

#include "sim_harness/world/rng.h"

namespace actformer::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Domains of the appearance seed, so lighting, paints and noise draw independent streams.
constexpr uint64_t kLightingDomain = 0x6c69676874696e67ull;
constexpr uint64_t kPaintDomain = 0x7061696e74730000ull;
constexpr uint64_t kSceneMix = 0x9a3f1c5e7b2d4068ull;

struct Paint {
  cv::Vec3b bgr;
  int weight;  // relative frequency
};

// Car paints, roughly by how common they are on the road. Greys close to the
// road (72) and the buildings' tones (150-220) are there on purpose.
const Paint kCarPaints[] = {
    {{235, 236, 233}, 20},  // white
    {{214, 222, 228}, 5},   // pearl / off-white
    {{28, 28, 30}, 15},     // black
    {{58, 60, 62}, 6},      // dark grey
    {{74, 73, 71}, 6},      // graphite, the road's grey
    {{108, 110, 110}, 6},   // mid grey
    {{172, 174, 172}, 10},  // silver
    {{186, 176, 160}, 4},   // light blue-grey, a building's tone
    {{88, 40, 22}, 6},      // dark blue
    {{160, 96, 46}, 3},     // blue
    {{32, 30, 168}, 6},     // red
    {{38, 26, 108}, 2},     // dark red
    {{150, 180, 200}, 3},   // beige
    {{42, 62, 92}, 2},      // brown
    {{52, 82, 44}, 2},      // dark green
    {{30, 160, 228}, 1},    // yellow / orange
};
const Paint kTruckPaints[] = {
    {{232, 234, 232}, 32},  // white
    {{160, 162, 158}, 10},  // silver / grey
    {{72, 72, 72}, 6},      // dark grey
    {{30, 30, 32}, 6},      // black
    {{36, 36, 176}, 10},    // red
    {{150, 82, 32}, 8},     // blue
    {{22, 178, 228}, 6},    // yellow
    {{44, 112, 52}, 6},     // green
    {{22, 112, 228}, 5},    // orange
    {{160, 188, 204}, 5},   // beige
    {{172, 162, 148}, 4},   // a building's tone
};
const Paint kClothing[] = {
    {{26, 26, 28}, 15},     // black
    {{56, 56, 58}, 10},     // dark grey
    {{70, 36, 26}, 10},     // navy
    {{132, 92, 60}, 10},    // denim
    {{120, 122, 122}, 8},   // grey
    {{120, 160, 182}, 8},   // khaki / beige
    {{218, 220, 222}, 6},   // white
    {{42, 40, 168}, 5},     // red
    {{52, 92, 82}, 5},      // olive
    {{40, 60, 92}, 6},      // brown
    {{40, 220, 232}, 2},    // high-visibility yellow
    {{172, 142, 222}, 3},   // pink
    {{62, 130, 60}, 3},     // green
    {{212, 172, 122}, 4},   // light blue
};
// Cyclists: rider and bike together; more sportswear.
const Paint kCyclistPaints[] = {
    {{26, 26, 28}, 14},    // black
    {{60, 60, 62}, 8},     // dark grey
    {{70, 36, 26}, 8},     // navy
    {{132, 92, 60}, 6},    // denim
    {{218, 220, 222}, 8},  // white
    {{40, 40, 190}, 8},    // red
    {{180, 100, 30}, 7},   // blue
    {{30, 200, 235}, 5},   // yellow
    {{20, 120, 235}, 5},   // orange
    {{60, 150, 60}, 4},    // green
    {{120, 160, 182}, 5},  // khaki
    {{172, 174, 172}, 5},  // silver
};
const cv::Vec3b kSkies[] = {
    {235, 206, 160},  // clear
    {225, 210, 190},  // hazy
    {200, 198, 196},  // overcast
    {205, 190, 185},  // pale evening
};

struct PaletteView {
  const Paint* paints;
  int size;
};
PaletteView palette_of(ActorClass actor_class) {
  switch (actor_class) {
    case ActorClass::kTruck: return {kTruckPaints, static_cast<int>(std::size(kTruckPaints))};
    case ActorClass::kPedestrian: return {kClothing, static_cast<int>(std::size(kClothing))};
    case ActorClass::kCyclist: return {kCyclistPaints, static_cast<int>(std::size(kCyclistPaints))};
    case ActorClass::kCar: break;
  }
  return {kCarPaints, static_cast<int>(std::size(kCarPaints))};
}

struct ActorPaint {
  int index;
  cv::Vec3b bgr;
};
ActorPaint paint_of(const SceneAppearance& appearance, const ActorBox& actor) {
  Rng rng(appearance.seed ^ kPaintDomain, actor.id);
  const PaletteView palette = palette_of(actor.actor_class);
  int total = 0;
  for (int i = 0; i < palette.size; ++i) total += palette.paints[i].weight;
  int pick = static_cast<int>(rng.index(static_cast<std::size_t>(total)));
  int index = 0;
  while (pick >= palette.paints[index].weight) pick -= palette.paints[index++].weight;
  // Dirt, wear and make: a small brightness change and a slight tint per actor.
  const double gain = rng.uniform(0.92, 1.08);
  cv::Vec3b bgr;
  for (int c = 0; c < 3; ++c) bgr[c] = cv::saturate_cast<uchar>(palette.paints[index].bgr[c] * gain + rng.uniform(-4.0, 4.0));
  return {index, bgr};
}

}  // namespace

SceneAppearance appearance_for_scene(uint64_t seed) {
  SceneAppearance a;
  a.seed = seed * kSceneMix + 0x5eedull;
  Rng rng(a.seed ^ kLightingDomain, 0);
  a.sun_azimuth_rad = rng.uniform(0.0, 2 * kPi);
  a.sun_elevation_rad = rng.uniform(10.0, 70.0) * kPi / 180;
  a.sun_intensity = rng.uniform(0.3, 0.7);
  a.ambient = rng.uniform(0.25, 0.55);
  // Auto exposure: the gain brings a horizontal surface to the scene's target
  // level (the sun/ambient ratio still sets the contrast between faces).
  const bool dim = rng.chance(0.2);
  const double target = dim ? rng.uniform(0.45, 0.65) : rng.uniform(0.85, 1.1);
  a.exposure = std::min(2.5, target / (a.ambient + a.sun_intensity * std::sin(a.sun_elevation_rad)));
  const cv::Vec3b tint = kSkies[rng.index(std::size(kSkies))];
  const double sky_gain = std::min(1.1, target * (0.9 + 0.2 * std::sin(a.sun_elevation_rad)));
  for (int c = 0; c < 3; ++c) a.sky[c] = cv::saturate_cast<uchar>(tint[c] * sky_gain);
  a.noise_sigma = rng.uniform(1.5, 3.5) / std::sqrt(std::min(1.0, target));  // more in dim scenes
  a.blur_start_m = rng.uniform(35.0, 50.0);
  a.blur_full_m = a.blur_start_m + rng.uniform(40.0, 70.0);
  a.blur_max_weight = rng.uniform(0.6, 0.9);
  a.blur_sigma_px = rng.uniform(0.9, 1.4);
  return a;
}

Eigen::Vector3d sun_direction(const SceneAppearance& a) {
  const double c = std::cos(a.sun_elevation_rad);
  return {c * std::cos(a.sun_azimuth_rad), c * std::sin(a.sun_azimuth_rad), std::sin(a.sun_elevation_rad)};
}

double shade_factor(const SceneAppearance& a, const Eigen::Vector3d& normal) {
  return a.exposure * (a.ambient + a.sun_intensity * std::max(0.0, normal.dot(sun_direction(a))));
}

cv::Vec3b shade(const cv::Vec3b& base, double factor) {
  return {cv::saturate_cast<uchar>(base[0] * factor), cv::saturate_cast<uchar>(base[1] * factor),
          cv::saturate_cast<uchar>(base[2] * factor)};
}

cv::Vec3b actor_color(const SceneAppearance& appearance, const ActorBox& actor) { return paint_of(appearance, actor).bgr; }

int actor_palette_index(const SceneAppearance& appearance, const ActorBox& actor) {
  return paint_of(appearance, actor).index;
}

int palette_size(ActorClass actor_class) { return palette_of(actor_class).size; }

cv::Vec3b surface_color(Surface s) {
  switch (s) {
    case Surface::kGrass: return {70, 125, 85};
    case Surface::kLot: return {120, 128, 125};
    case Surface::kRoad: return {72, 72, 72};
    case Surface::kSidewalk: return {165, 168, 170};
  }
  return {0, 0, 0};
}

cv::Vec3b building_color(std::size_t index) {
  const uchar tone = static_cast<uchar>(150 + (index * 37) % 70);
  return {tone, static_cast<uchar>(tone - 10), static_cast<uchar>(tone - 25)};
}

}  // namespace actformer::sim
