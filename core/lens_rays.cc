#include "core/lens_rays.h"

#include <map>
#include <mutex>
#include <sstream>
#include <string>

#include "core/error.h"

namespace ddvnb {
namespace {

// A pixel whose ray does not land back on it within this (normalised image units, ~0.001 px) has none.
constexpr double kRoundTripTolerance = 1e-6;

// Every number exactly (hexfloat): two cameras that differ in the last digit are two cameras.
std::string OpticsKey(const Camera& c) {
  std::ostringstream key;
  key << std::hexfloat << c.width << ' ' << c.height << ' ' << c.fx << ' ' << c.fy << ' ' << c.cx << ' ' << c.cy
      << ' ' << int(c.lens);
  for (const double k : c.distortion) key << ' ' << k;
  return key.str();
}

cv::Mat3f ComputeLensRays(const Camera& camera) {
  cv::Mat3f rays(camera.height, camera.width);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector2d seen((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy);
      if (!camera.HasDistortion()) {
        rays(v, u) = cv::Vec3f(float(seen.x()), float(seen.y()), 1.0f);
        continue;
      }
      const Eigen::Vector2d ideal = camera.Undistort(seen);
      const bool maps_back = (camera.Distort(ideal) - seen).norm() < kRoundTripTolerance * std::max(1.0, seen.norm());
      rays(v, u) = maps_back ? cv::Vec3f(float(ideal.x()), float(ideal.y()), 1.0f) : cv::Vec3f(0, 0, 0);
    }
  return rays;
}

}  // namespace

std::shared_ptr<const cv::Mat3f> LensRays(const Camera& camera) {
  // A few cameras at a time (a sequence's, the nets' square): the cache is cleared rather than grown past them.
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const cv::Mat3f>> cache;
  const std::string key = OpticsKey(camera);
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto found = cache.find(key);
    if (found != cache.end()) return found->second;
  }
  auto rays = std::make_shared<const cv::Mat3f>(ComputeLensRays(camera));
  std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= 8) cache.clear();
  cache.emplace(key, rays);
  return rays;
}

}  // namespace ddvnb
