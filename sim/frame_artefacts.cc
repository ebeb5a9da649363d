#include "sim/frame_artefacts.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/lens_rays.h"

namespace ddvnb {

ArtefactOptions ArtefactOptions::Typical() {
  ArtefactOptions o;
  o.motion_blur_exposure = 0.5;
  o.specular_saturation = 0.004;
  o.occlusion_rate = 0.03;
  o.exposure_jump_rate = 0.02;
  o.dark_frame_rate = 0.004;
  return o;
}

bool ArtefactOptions::Active() const {
  return std::any_of(Fields().begin(), Fields().end(), [this](const auto& field) { return this->*field.second > 0; });
}

const ConfigFields<ArtefactOptions>& ArtefactOptions::Fields() {
  static const ConfigFields<ArtefactOptions> fields = {
      {"motion_blur_exposure", &ArtefactOptions::motion_blur_exposure},
      {"specular_saturation", &ArtefactOptions::specular_saturation},
      {"occlusion_rate", &ArtefactOptions::occlusion_rate},
      {"exposure_jump_rate", &ArtefactOptions::exposure_jump_rate},
      {"dark_frame_rate", &ArtefactOptions::dark_frame_rate}};
  return fields;
}

void ArtefactOptions::Check(const std::string& context) const {
  for (const auto& [field, member] : Fields()) {
    const double value = this->*member;
    CheckOption(std::isfinite(value) && value >= 0 && value <= 1, context, field, "must be in [0, 1]", value);
  }
}

ArtefactOptions ReadArtefactOptions(const ConfigReader& config, const std::string& section) {
  ArtefactOptions o;
  if (!config.Has(section)) return o;
  GetFields(config.Section(section), ArtefactOptions::Fields(), &o);
  o.Check(Cat(config.source(), " (", section, ")"));
  return o;
}

namespace {

// Events of one kind, one at a time: each starts with a probability per frame such that, with durations drawn from
// [min_frames, max_frames], about `rate` of the frames are covered; `begin()` draws one, `mark(frame, k)` applies it
// to the k-th frame it covers.
template <typename Begin, typename Mark>
void PlanEvents(double rate, int frames, int min_frames, int max_frames, std::mt19937_64* rng, Begin begin, Mark mark) {
  if (rate <= 0) return;
  std::uniform_real_distribution<double> uniform(0, 1);
  std::uniform_int_distribution<int> duration(min_frames, max_frames);
  // Gaps between events are geometric (mean 1 / p frames), events last D frames on average: they cover
  // D / (D + 1 / p) of the frames, which is `rate` for p = rate / (D (1 - rate)).
  const double mean_frames = 0.5 * (min_frames + max_frames);
  const double start_probability = rate >= 1 ? 1.0 : std::min(1.0, rate / (mean_frames * (1 - rate)));
  for (int i = 0; i < frames; ++i) {
    if (uniform(*rng) >= start_probability) continue;
    const int length = duration(*rng);
    begin();
    for (int k = 0; k < length && i + k < frames; ++k) mark(i + k, k);
    i += length;  // events of one kind do not overlap
  }
}

}  // namespace

std::vector<FrameArtefacts> PlanArtefacts(const ArtefactOptions& options, int frames, uint64_t seed) {
  options.Check("artefacts");
  std::vector<FrameArtefacts> plan(size_t(std::max(frames, 0)));
  std::uniform_real_distribution<double> uniform(0, 1);

  std::mt19937_64 occlusion_rng(seed ^ 0x6F63636C75646573ull);
  std::vector<Occluder> occluders;
  std::vector<Eigen::Vector2d> drift;  // per occluder and frame, as the scope moves past it
  PlanEvents(options.occlusion_rate, frames, 4, 20, &occlusion_rng,
             [&] {
               occluders.clear();
               drift.clear();
               const int count = 1 + int(uniform(occlusion_rng) * 4);
               const bool mucus = uniform(occlusion_rng) < 0.4;  // one smear, or a few bubbles
               for (int k = 0; k < (mucus ? 1 : count); ++k) {
                 Occluder o;
                 o.bubble = !mucus;
                 o.x = 0.15 + 0.7 * uniform(occlusion_rng);
                 o.y = 0.15 + 0.7 * uniform(occlusion_rng);
                 o.radius = mucus ? 0.12 + 0.2 * uniform(occlusion_rng) : 0.03 + 0.1 * uniform(occlusion_rng);
                 o.opacity = mucus ? 0.35 + 0.35 * uniform(occlusion_rng) : 0.5 + 0.4 * uniform(occlusion_rng);
                 occluders.push_back(o);
                 drift.emplace_back(0.01 * (uniform(occlusion_rng) - 0.5), 0.01 * (uniform(occlusion_rng) - 0.5));
               }
             },
             [&](int frame, int k) {
               for (size_t j = 0; j < occluders.size(); ++j) {
                 Occluder o = occluders[j];
                 o.x += k * drift[j].x();
                 o.y += k * drift[j].y();
                 plan[frame].occluders.push_back(o);
               }
             });

  std::mt19937_64 exposure_rng(seed ^ 0x6578706F73757265ull);
  double gain = 1;
  PlanEvents(options.exposure_jump_rate, frames, 2, 8, &exposure_rng,
             [&] {
               // x1.25 to x1.8, or its inverse: a jump one sees.
               const double magnitude = std::log(1.25) + (std::log(1.8) - std::log(1.25)) * uniform(exposure_rng);
               gain = std::exp(uniform(exposure_rng) < 0.5 ? -magnitude : magnitude);
             },
             [&](int frame, int) { plan[frame].gain = gain; });

  std::mt19937_64 dark_rng(seed ^ 0x6461726B6672616Dull);
  PlanEvents(options.dark_frame_rate, frames, 1, 2, &dark_rng, [] {}, [&](int frame, int) { plan[frame].dark = true; });
  return plan;
}

cv::Mat2f ImageMotion(const cv::Mat1f& depth_mm, const Camera& camera, const Eigen::Isometry3d& cam_from_previous) {
  const Eigen::Isometry3d previous_from_cam = cam_from_previous.inverse();
  const std::shared_ptr<const cv::Mat3f> lens_rays = camera.HasDistortion() ? LensRays(camera) : nullptr;
  cv::Mat2f motion(depth_mm.size(), cv::Vec2f(0, 0));
  for (int v = 0; v < depth_mm.rows; ++v)
    for (int u = 0; u < depth_mm.cols; ++u) {
      Eigen::Vector3d ray = camera.Ray({double(u), double(v)});
      if (lens_rays) {
        const cv::Vec3f& r = (*lens_rays)(v, u);
        if (r[2] <= 0) continue;  // the lens has no ray here
        ray = Eigen::Vector3d(r[0], r[1], r[2]);
      }
      const float z = depth_mm(v, u);
      const Eigen::Vector3d before =
          z > 0 ? Eigen::Vector3d(previous_from_cam * (ray * double(z))) : Eigen::Vector3d(previous_from_cam.linear() * ray);
      if (before.z() <= 1e-6) continue;
      const Eigen::Vector2d seen = camera.Distort(before.head<2>() / before.z());
      const Eigen::Vector2d pixel(camera.fx * seen.x() + camera.cx, camera.fy * seen.y() + camera.cy);
      motion(v, u) = cv::Vec2f(float(u - pixel.x()), float(v - pixel.y()));
    }
  return motion;
}

namespace {

constexpr int kMaxBlurSamples = 16;

cv::Mat3f MotionBlur(const cv::Mat3f& frame, const cv::Mat2f& motion, double exposure) {
  double longest = 0;
  for (const cv::Vec2f& m : motion) longest = std::max(longest, double(std::hypot(m[0], m[1])));
  const int samples = std::clamp(int(std::ceil(longest * exposure)) + 1, 1, kMaxBlurSamples);
  if (samples < 2) return frame;
  // Over the exposure before the frame the pixel saw what now lies up to exposure x motion ahead of it.
  cv::Mat3f sum = cv::Mat3f::zeros(frame.size());
  cv::Mat1f map_x(frame.size()), map_y(frame.size());
  for (int k = 0; k < samples; ++k) {
    const float s = float(exposure * k / (samples - 1));
    for (int v = 0; v < frame.rows; ++v)
      for (int u = 0; u < frame.cols; ++u) {
        map_x(v, u) = u + s * motion(v, u)[0];
        map_y(v, u) = v + s * motion(v, u)[1];
      }
    cv::Mat3f sample;
    cv::remap(frame, sample, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    sum += sample;
  }
  return sum / double(samples);
}

void SaturateSpeculars(cv::Mat3f* frame, double fraction, double scale) {
  cv::Mat1f gray;
  cv::cvtColor(*frame, gray, cv::COLOR_BGR2GRAY);
  std::vector<float> lit;
  for (const float g : gray)
    if (g > 1) lit.push_back(g);
  if (lit.empty()) return;
  const size_t k = std::min(lit.size() - 1, size_t(double(lit.size()) * (1 - fraction)));
  std::nth_element(lit.begin(), lit.begin() + k, lit.end());
  const float threshold = std::max(lit[k], 120.0f);  // only what is bright already blows out
  cv::Mat1f mask = cv::Mat1f::zeros(gray.size());
  mask.setTo(1.0f, gray >= threshold);
  cv::GaussianBlur(mask, mask, cv::Size(0, 0), std::max(1.0, 1.5 * scale));
  cv::Mat1f weight = cv::min(mask * 2.0f, 1.0f);
  for (int v = 0; v < frame->rows; ++v)
    for (int u = 0; u < frame->cols; ++u) {
      const float w = weight(v, u);
      (*frame)(v, u) = (*frame)(v, u) * (1 - w) + cv::Vec3f::all(255.0f * w);
    }
}

void DrawOccluder(cv::Mat3f* frame, const Occluder& o) {
  const int w = frame->cols, h = frame->rows;
  const cv::Point2f centre(float(o.x * w), float(o.y * h));
  const float radius = float(o.radius * w);
  cv::Mat1f cover = cv::Mat1f::zeros(frame->size());
  cv::Mat3f tint;
  if (o.bubble) {
    // A thin bright rim and a small highlight; the inside nearly clear.
    cv::circle(cover, centre, int(std::round(radius)), 1.0, std::max(1, int(std::round(0.12 * radius))), cv::LINE_AA);
    cv::circle(cover, centre + cv::Point2f(-0.4f * radius, -0.4f * radius), std::max(1, int(0.15 * radius)), 1.0,
               cv::FILLED, cv::LINE_AA);
    cv::GaussianBlur(cover, cover, cv::Size(0, 0), std::max(0.5, 0.05 * radius));
    tint = cv::Mat3f(frame->size(), cv::Vec3f(235, 240, 240));
  } else {
    // A pale, translucent smear that also diffuses what is behind it.
    cv::ellipse(cover, centre, cv::Size(int(radius), int(0.6 * radius)), 30.0 * o.x, 0, 360, 1.0, cv::FILLED,
                cv::LINE_AA);
    cv::GaussianBlur(cover, cover, cv::Size(0, 0), std::max(1.0, 0.25 * radius));
    cv::GaussianBlur(*frame, tint, cv::Size(0, 0), std::max(1.0, 0.2 * radius));
    tint = tint * 0.5 + cv::Mat3f(frame->size(), cv::Vec3f(170, 200, 215)) * 0.5;
  }
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float a = float(o.opacity) * cover(v, u);
      if (a > 0) (*frame)(v, u) = (*frame)(v, u) * (1 - a) + tint(v, u) * a;
    }
}

}  // namespace

cv::Mat3b ApplyArtefacts(const cv::Mat3b& frame, const cv::Mat1f& depth_mm, const Camera& camera,
                         const Eigen::Isometry3d& cam_from_previous, const ArtefactOptions& options,
                         const FrameArtefacts& events, uint64_t noise_seed) {
  if (frame.size() != depth_mm.size() || frame.cols != camera.width || frame.rows != camera.height)
    throw Error("artefacts: the frame, its depth and the camera differ in size");
  const double scale = frame.cols / 256.0;  // sizes are tuned at 256 px
  cv::Mat3f image;
  frame.convertTo(image, CV_32FC3);
  if (options.motion_blur_exposure > 0)
    image = MotionBlur(image, ImageMotion(depth_mm, camera, cam_from_previous), options.motion_blur_exposure);
  if (options.specular_saturation > 0) SaturateSpeculars(&image, options.specular_saturation, scale);
  for (const Occluder& occluder : events.occluders) DrawOccluder(&image, occluder);
  // The gain acts on light; the frame is gamma-encoded (1 / 2.2).
  if (events.gain != 1) image *= std::pow(events.gain, 1 / 2.2);
  if (events.dark) {
    // Against the wall: almost no light comes back, a dim red glow through the tissue.
    cv::GaussianBlur(image, image, cv::Size(0, 0), 6 * scale);
    image = image * 0.05 + cv::Mat3f(image.size(), cv::Vec3f(4, 6, 22));
    std::mt19937_64 rng(noise_seed);
    std::normal_distribution<float> noise(0, 2);
    for (cv::Vec3f& pixel : image) pixel += cv::Vec3f(noise(rng), noise(rng), noise(rng));
  }
  cv::Mat3b out;
  image.convertTo(out, CV_8UC3);  // saturating
  return out;
}

}  // namespace ddvnb
