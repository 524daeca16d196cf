#include "sim_harness/render/camera_effects.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "sim_harness/world/rng.h"

namespace actformer::sim {
namespace {

constexpr uint64_t kNoiseDomain = 0x6e6f697365000000ull;
constexpr std::size_t kTableSize = std::size_t{1} << 16;

// Clipped standard normal values (Box-Muller over a fixed sim::Rng), shared by
// every image: an image's noise is one random window of it per row, so a row
// costs one draw instead of one per channel.
const std::vector<float>& normal_table() {
  static const std::vector<float> table = [] {
    std::vector<float> t(kTableSize);
    Rng rng(0x4e4f495345ull);
    constexpr double kTwoPi = 6.28318530717958647692;
    for (std::size_t i = 0; i < kTableSize; i += 2) {
      const double r = std::sqrt(-2.0 * std::log(1.0 - rng.unit())), phi = kTwoPi * rng.unit();
      t[i] = static_cast<float>(std::clamp(r * std::cos(phi), -kNoiseClipSigmas, kNoiseClipSigmas));
      t[i + 1] = static_cast<float>(std::clamp(r * std::sin(phi), -kNoiseClipSigmas, kNoiseClipSigmas));
    }
    return t;
  }();
  return table;
}

uint64_t mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// The table times sigma, rounded to grey levels (rebuilt per thread when sigma changes).
const std::vector<int16_t>& scaled_table(float sigma) {
  thread_local std::vector<int16_t> scaled;
  thread_local float scaled_sigma = -1;
  if (scaled.empty() || scaled_sigma != sigma) {
    const std::vector<float>& z = normal_table();
    scaled.resize(kTableSize);
    // Round half away from zero via a positive offset (vectorizes; |sigma z| < 4096).
    for (std::size_t i = 0; i < kTableSize; ++i) scaled[i] = static_cast<int16_t>(static_cast<int>(sigma * z[i] + 4096.5f) - 4096);
    scaled_sigma = sigma;
  }
  return scaled;
}

// The noise of one row: n values from the table starting at a random offset
// (wrapping when a row is longer than the table).
const int16_t* noise_row(const std::vector<int16_t>& table, Rng& rng, std::size_t n, std::vector<int16_t>& wrapped) {
  if (n <= kTableSize) return table.data() + rng.index(kTableSize - n + 1);
  wrapped.resize(n);
  const std::size_t start = rng.index(kTableSize);
  for (std::size_t i = 0; i < n; ++i) wrapped[i] = table[(start + i) % kTableSize];
  return wrapped.data();
}

void add_noise(uchar* __restrict p, const int16_t* __restrict noise, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const int16_t v = static_cast<int16_t>(p[i] + noise[i]);  // 16-bit lanes throughout
    p[i] = static_cast<uchar>(std::clamp<int16_t>(v, 0, 255));
  }
}

// Each value three times (a weight per pixel into one per channel).
void expand3(const int16_t* __restrict in, int16_t* __restrict out, int n) {
  for (int x = 0; x < n; ++x) {
    out[3 * x] = in[x];
    out[3 * x + 1] = in[x];
    out[3 * x + 2] = in[x];
  }
}

// p + w / 128 (b - p) + noise, per channel; w in 0..128.
void blend_add_noise(uchar* __restrict p, const uchar* __restrict b, const int16_t* __restrict w,
                     const int16_t* __restrict noise, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    // |w (b - p)| <= 128 * 255 fits 16 bits, so the products run 8 to a vector.
    const int16_t change = static_cast<int16_t>(static_cast<int16_t>(w[i] * static_cast<int16_t>(b[i] - p[i]) + 64) >> 7);
    const int16_t v = static_cast<int16_t>(p[i] + change + noise[i]);
    p[i] = static_cast<uchar>(std::clamp<int16_t>(v, 0, 255));
  }
}

}  // namespace

uint64_t camera_image_stream(uint32_t vehicle_id, uint64_t frame_id, uint32_t camera_id) {
  return mix(mix(mix(vehicle_id + 0x9e3779b97f4a7c15ull) ^ frame_id) ^ (camera_id + 0x632be59bd9b4e019ull));
}

void apply_camera_effects(const SceneAppearance& a, uint64_t stream, const cv::Mat& depth, cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3 && depth.type() == CV_32F && bgr.size() == depth.size());
  const int rows = bgr.rows, cols = bgr.cols;
  const float start = static_cast<float>(a.blur_start_m);
  const float per_m = static_cast<float>(a.blur_max_weight / std::max(1e-6, a.blur_full_m - a.blur_start_m));
  const float max_weight = static_cast<float>(a.blur_max_weight);
  const bool blur = a.blur_max_weight > 0 && a.blur_sigma_px > 0;

  // The band of rows with far pixels (first to last): only it needs the blurred copy.
  auto has_far = [&](int y) {
    const float* __restrict d = depth.ptr<float>(y);
    int count = 0;
    for (int x = 0; x < cols; ++x) count += d[x] > start;
    return count > 0;
  };
  int first = 0, last = rows - 1;
  if (blur) {
    while (first < rows && !has_far(first)) ++first;
    while (last > first && !has_far(last)) --last;
  } else {
    first = rows, last = -1;
  }
  thread_local cv::Mat blurred;
  if (last >= first) {
    // The band's neighbours outside it are read by the filter (ROI, no isolated border).
    // A 5 x 5 kernel (OpenCV's fast fixed-point path for 8-bit images); enough for sigma <= ~1.5.
    cv::GaussianBlur(bgr.rowRange(first, last + 1), blurred, cv::Size(5, 5), a.blur_sigma_px, a.blur_sigma_px);
  }

  const std::vector<int16_t>& table = scaled_table(static_cast<float>(a.noise_sigma));
  const std::size_t n = static_cast<std::size_t>(cols) * 3;
  thread_local std::vector<int16_t> wrapped, weight, pixel_weight;
  weight.resize(n);
  pixel_weight.resize(static_cast<std::size_t>(cols));
  Rng rng(a.seed ^ kNoiseDomain, stream);
  for (int y = 0; y < rows; ++y) {
    uchar* p = bgr.ptr<uchar>(y);
    const int16_t* noise = noise_row(table, rng, n, wrapped);
    if (y < first || y > last) {
      add_noise(p, noise, n);
      continue;
    }
    const float* d = depth.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      pixel_weight[x] = static_cast<int16_t>(std::clamp((d[x] - start) * per_m, 0.0f, max_weight) * 128.0f + 0.5f);
    }
    expand3(pixel_weight.data(), weight.data(), cols);
    blend_add_noise(p, blurred.ptr<uchar>(y - first), weight.data(), noise, n);
  }
}

}  // namespace actformer::sim
