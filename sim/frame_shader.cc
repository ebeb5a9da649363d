#include "sim/frame_shader.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/lens_rays.h"

namespace ddvnb {
namespace {

uint64_t Mix64(uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double LatticeValue(int64_t x, int64_t y, int64_t z, uint64_t seed) {
  // One finaliser over large odd multipliers of the lattice coordinates: cheap and well mixed.
  const uint64_t h = Mix64(seed ^ (uint64_t(x) * 0x9E3779B185EBCA87ull) ^ (uint64_t(y) * 0xC2B2AE3D27D4EB4Full) ^
                           (uint64_t(z) * 0x165667B19E3779F9ull));
  return double(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

double Fbm(const Eigen::Vector3d& p, uint64_t seed, int octaves) {
  double sum = 0, amplitude = 0.5, frequency = 1, norm = 0;
  for (int i = 0; i < octaves; ++i) {
    sum += amplitude * ValueNoise(p * frequency, seed + i);
    norm += amplitude;
    amplitude *= 0.5;
    frequency *= 2.03;
  }
  return sum / norm;
}

double SmoothStep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Ring strength in [0, 1] at a world point: 1 on a cartilage ring, 0 between rings, on the posterior wall,
// and away from ringed segments.
double RingStrength(const Eigen::Vector3d& p, const std::vector<RingedSegment>& rings, double pitch_mm) {
  for (const RingedSegment& s : rings) {
    const Eigen::Vector3d axis = s.end_mm - s.start_mm;
    const double length = axis.norm();
    const Eigen::Vector3d dir = axis / length;
    const double t = (p - s.start_mm).dot(dir);
    if (t < 2 || t > length - 2) continue;
    const Eigen::Vector3d radial = (p - s.start_mm) - t * dir;
    const double r = radial.norm();
    if (r > 1.5 * s.radius_mm || r < 0.5 * s.radius_mm) continue;
    const Eigen::Vector3d back = (s.posterior - s.posterior.dot(dir) * dir).normalized();
    const double posterior_cos = radial.dot(back) / r;
    const double membranous = SmoothStep(0.35, 0.6, posterior_cos);  // the flat back wall
    const double phase = std::cos(2 * M_PI * t / pitch_mm);
    return SmoothStep(0.2, 0.8, phase) * (1 - membranous);
  }
  return 0;
}

}  // namespace

double ValueNoise(const Eigen::Vector3d& point, uint64_t seed) {
  const Eigen::Vector3d floor = point.array().floor();
  const Eigen::Vector3d f = point - floor;
  const Eigen::Vector3d w = f.array() * f.array() * (3.0 - 2.0 * f.array());
  const int64_t x = int64_t(floor.x()), y = int64_t(floor.y()), z = int64_t(floor.z());
  double c[2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) c[i][j][k] = LatticeValue(x + i, y + j, z + k, seed);
  const auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  return lerp(lerp(lerp(c[0][0][0], c[1][0][0], w.x()), lerp(c[0][1][0], c[1][1][0], w.x()), w.y()),
              lerp(lerp(c[0][0][1], c[1][0][1], w.x()), lerp(c[0][1][1], c[1][1][1], w.x()), w.y()), w.z());
}

Material DrawMaterial(const std::string& style, uint64_t case_seed) {
  std::mt19937_64 rng(Mix64(case_seed ^ 0x5eed));
  const auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const auto jitter = [&](cv::Vec3f rgb, double amount) {
    for (int k = 0; k < 3; ++k) rgb[k] = float(std::clamp(rgb[k] * (1 + uniform(-amount, amount)), 0.0, 1.0));
    return rgb;
  };
  Material m;
  m.texture_seed = Mix64(case_seed);
  if (style == "phantom") {
    m.mucosa_rgb = jitter({0.86f, 0.62f, 0.56f}, 0.06);
    m.vessel_rgb = m.mucosa_rgb;
    m.ring_rgb = jitter({0.93f, 0.80f, 0.75f}, 0.04);
    m.mottling = uniform(0.04, 0.1);
    m.vessel_density = 0;
    m.ring_contrast = uniform(0.15, 0.3);
    m.specular = uniform(0.5, 0.8);
    m.shininess = uniform(30, 60);
    m.noise_sigma = uniform(0.004, 0.01);
    m.blur_sigma_px = uniform(0.0, 0.6);
  } else if (style == "patient") {
    m.mucosa_rgb = jitter({0.74f, 0.26f, 0.20f}, 0.12);
    m.vessel_rgb = jitter({0.50f, 0.08f, 0.10f}, 0.15);
    m.ring_rgb = jitter({0.90f, 0.70f, 0.62f}, 0.06);
    m.mottling = uniform(0.12, 0.25);
    m.mottling_scale_mm = uniform(2, 5);
    m.vessel_density = uniform(0.6, 1.0);
    m.vessel_scale_mm = uniform(4, 9);
    m.vessel_width = uniform(0.04, 0.08);
    m.ring_contrast = uniform(0.15, 0.3);
    m.ring_pitch_mm = uniform(3.5, 4.5);
    m.specular = uniform(0.25, 0.5);
    m.shininess = uniform(15, 35);
    m.noise_sigma = uniform(0.008, 0.02);
    m.blur_sigma_px = uniform(0.3, 1.2);
  } else {
    throw Error(Cat("style: unknown style '", style, "' (phantom or patient)"));
  }
  m.vignetting = uniform(0.25, 0.45);
  return m;
}

std::vector<RingedSegment> RingedSegments(const AirwayTree& tree) {
  const Eigen::Vector3d posterior = PosteriorAxis(tree);
  std::vector<RingedSegment> rings;
  for (const Branch& b : tree.branches)
    if (b.generation <= 1) rings.push_back({b.start_mm, b.end_mm, b.radius_mm, posterior});
  return rings;
}

cv::Mat3b ShadeFrame(const SurfaceView& surface, const Camera& camera, const Eigen::Isometry3d& world_from_cam,
                     const Material& m, const std::vector<RingedSegment>& rings, uint64_t frame_seed) {
  const int h = surface.depth_mm.rows, w = surface.depth_mm.cols;
  if (h != camera.height || w != camera.width) throw Error("shade: surface and camera sizes differ");
  cv::Mat3f linear(h, w, cv::Vec3f(0, 0, 0));
  // Distances are relative to 10 mm, a typical wall distance, so the gain below starts near 1.
  constexpr double kReferenceMm = 10.0;
  std::vector<float> luminance;
  luminance.reserve(size_t(h) * w);
  const std::shared_ptr<const cv::Mat3f> lens_rays = camera.HasDistortion() ? LensRays(camera) : nullptr;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float z = surface.depth_mm(v, u);
      if (z <= 0) continue;
      // The ray the pixel sees: through the lens, or the pinhole's.
      const Eigen::Vector3d ray = lens_rays ? Eigen::Vector3d((*lens_rays)(v, u)[0], (*lens_rays)(v, u)[1], 1.0)
                                            : camera.Ray({double(u), double(v)});
      const double distance = z * ray.norm();
      const cv::Vec3f& n = surface.normal_cam(v, u);
      const double cos_theta = std::max(0.0, -(n[0] * ray.x() + n[1] * ray.y() + n[2] * ray.z()) / ray.norm());
      const Eigen::Vector3d p = world_from_cam * (ray * double(z));

      // Albedo: mottled mucosa, vessels, pale rings.
      double mottle = 1 + m.mottling * Fbm(p / m.mottling_scale_mm, m.texture_seed, 3);
      cv::Vec3f albedo = m.mucosa_rgb * float(mottle);
      if (m.vessel_density > 0) {
        const double ridge = 1 - std::abs(Fbm(p / m.vessel_scale_mm, m.texture_seed + 17, 2));
        const double fine = 1 - std::abs(ValueNoise(p / (0.4 * m.vessel_scale_mm), m.texture_seed + 29));
        const double vessel = m.vessel_density * std::max(SmoothStep(1 - m.vessel_width, 1, ridge),
                                                          0.6 * SmoothStep(1 - 0.5 * m.vessel_width, 1, fine));
        albedo = albedo * float(1 - vessel) + m.vessel_rgb * float(vessel);
      }
      if (m.ring_contrast > 0 && !rings.empty()) {
        const double ring = m.ring_contrast * RingStrength(p, rings, m.ring_pitch_mm);
        albedo = albedo * float(1 - ring) + m.ring_rgb * float(ring);
      }
      // Light at the camera: diffuse + Blinn-Phong with the half vector along the view ray, all 1/d^2. The
      // ambient (inter-reflected) light comes from the same source, so it falls off too: a constant floor would
      // make every far wall equally bright and take away the frame's only cue to the depth of the far lumen.
      const double falloff = (kReferenceMm * kReferenceMm) / (distance * distance);
      const double diffuse = (m.ambient + cos_theta) * falloff;
      const double specular = m.specular * std::pow(cos_theta, m.shininess) * falloff;
      cv::Vec3f color = albedo * float(diffuse) + cv::Vec3f::all(float(specular));
      linear(v, u) = color;
      luminance.push_back(0.3f * color[0] + 0.59f * color[1] + 0.11f * color[2]);
    }
  }
  // Auto-gain: the 97th percentile of the lit pixels maps to 0.6 of full scale.
  double gain = 1;
  if (!luminance.empty()) {
    const size_t k = luminance.size() * 97 / 100;
    std::nth_element(luminance.begin(), luminance.begin() + k, luminance.end());
    gain = 0.6 / std::max(1e-4f, luminance[k]);
  }
  std::mt19937_64 noise_rng(Mix64(frame_seed ^ m.texture_seed));
  std::normal_distribution<float> gaussian(0.0f, 1.0f);
  const double half_diagonal2 = 0.25 * (double(w) * w + double(h) * h);
  // sRGB-like gamma through a table: pow() per channel would dominate the frame's cost.
  static const std::vector<float> kGamma = [] {
    std::vector<float> table(4097);
    for (size_t i = 0; i < table.size(); ++i) table[i] = std::pow(float(i) / 4096.0f, 1 / 2.2f);
    return table;
  }();
  cv::Mat3f encoded(h, w);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double r2 = ((u - camera.cx) * (u - camera.cx) + (v - camera.cy) * (v - camera.cy)) / half_diagonal2;
      const float scale = float(gain * (1 - m.vignetting * r2));
      cv::Vec3f c = linear(v, u) * scale;
      for (int k = 0; k < 3; ++k) {
        // Shot noise grows with the signal, read noise does not.
        const float sigma = float(m.noise_sigma) * (0.5f + std::sqrt(std::max(0.0f, c[k])));
        c[k] = kGamma[static_cast<size_t>(std::clamp(c[k] + sigma * gaussian(noise_rng), 0.0f, 1.0f) * 4096.0f + 0.5f)];
      }
      encoded(v, u) = cv::Vec3f(c[2], c[1], c[0]);  // BGR
    }
  if (m.blur_sigma_px > 0) {
    const double sigma = m.blur_sigma_px * w / 256.0;
    if (sigma > 0.2) cv::GaussianBlur(encoded, encoded, cv::Size(0, 0), sigma);
  }
  cv::Mat3b frame;
  encoded.convertTo(frame, CV_8UC3, 255.0);
  return frame;
}

}  // namespace ddvnb
