#include "infer/posterior_wall.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace ddvnb {
namespace {

constexpr int kSectors = 72;  // 5 deg each
// At 128 px (scaled with the width): the smoothing that finds the lumen, the band that keeps the rings' edges
// (the difference of two blurs, relative to the local brightness, so the light's fall-off weighs nothing; 3-7 px
// found the back within 10 deg on 86 % of the selection starts, 2-5 px on 87 %, but saw the rings of prepared,
// blurred first frames better), the erosion that keeps the image's rim out, and the radius within which the lumen's
// noise is left out.
constexpr double kLumenSigmaPx = 8, kFineSigmaPx = 3, kCoarseSigmaPx = 7, kRimPx = 7, kInnerRadius = 0.15;
// Only the lit wall counts: darker than this share of the median, the lumen's own fall-off is radial everywhere.
constexpr double kLitShareOfMedian = 0.7;

double WrappedAngle(double radians) { return std::remainder(radians, 2 * M_PI); }

}  // namespace

void PosteriorWallOptions::Check(const std::string& context) const {
  CheckOption(std::isfinite(arc_deg) && arc_deg >= 30 && arc_deg <= 270, context, "arc_deg", "must be in [30, 270]",
              arc_deg);
  CheckOption(std::isfinite(min_ring_share) && min_ring_share >= -1 && min_ring_share <= 1, context,
              "min_ring_share", "must be in [-1, 1]", min_ring_share);
  CheckOption(std::isfinite(min_contrast) && min_contrast >= 0, context, "min_contrast", "must be >= 0",
              min_contrast);
}

std::string PosteriorWall::BriefReport() const {
  const auto hundredths = [](double value) { return std::round(100 * value) / 100; };
  const long angle_deg = std::lround(std::atan2(back_in_image.y(), back_in_image.x()) * 180 / M_PI);
  const std::string figures = Cat("ring share ", hundredths(ring_share), ", arc contrast ", hundredths(contrast));
  return found ? Cat("the back at ", angle_deg, " deg in the image (0 right, 90 down; ", figures, ")")
               : Cat("no rings to tell the back by (", figures, ")");
}

PosteriorWall FindPosteriorWall(const cv::Mat3b& frame, const cv::Mat1b& mask, const PosteriorWallOptions& options) {
  options.Check();
  if (frame.empty()) throw Error("posterior wall: empty frame");
  if (!mask.empty() && mask.size() != frame.size())
    throw Error(Cat("posterior wall: mask is ", mask.cols, "x", mask.rows, ", frame ", frame.cols, "x", frame.rows));
  const double scale = frame.cols / 128.0;
  std::vector<cv::Mat1b> channels;
  cv::split(frame, channels);
  cv::Mat1b lit = cv::max(cv::max(channels[0], channels[1]), channels[2]) > 8;
  if (!mask.empty()) lit &= mask;
  // The image's area: the lit pixels and the dark ones they enclose (a lumen black to the sensor is inside it, the
  // black corners beyond a scope's round image are not), where the lumen is looked for.
  cv::Mat1b area = lit.clone();
  for (int v = 0; v < area.rows; ++v)
    for (int u = 0; u < area.cols; ++u)
      if ((v == 0 || u == 0 || v + 1 == area.rows || u + 1 == area.cols) && area(v, u) == 0)
        cv::floodFill(area, cv::Point(u, v), 128);
  const int rim = 2 * int(std::lround(kRimPx * scale / 2)) + 1;
  cv::erode(lit, lit, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(rim, rim)));
  cv::Mat1f green, lumen_blur, fine, coarse;
  channels[1].convertTo(green, CV_32F);
  cv::GaussianBlur(green, lumen_blur, cv::Size(), kLumenSigmaPx * scale);
  cv::GaussianBlur(green, fine, cv::Size(), kFineSigmaPx * scale);
  cv::GaussianBlur(green, coarse, cv::Size(), kCoarseSigmaPx * scale);
  const cv::Mat1f band = (fine - coarse) / (coarse + 10);
  cv::Mat1f gx, gy;
  cv::Sobel(band, gx, CV_32F, 1, 0);
  cv::Sobel(band, gy, CV_32F, 0, 1);

  PosteriorWall wall;
  double darkest = std::numeric_limits<double>::infinity();
  for (int v = 0; v < frame.rows; ++v)
    for (int u = 0; u < frame.cols; ++u)
      if (area(v, u) != 128 && lumen_blur(v, u) < darkest) {
        darkest = lumen_blur(v, u);
        wall.lumen_px = {u, v};
      }
  if (!std::isfinite(darkest)) return wall;

  std::vector<float> brightness;
  for (int v = 0; v < frame.rows; ++v)
    for (int u = 0; u < frame.cols; ++u)
      if (lit(v, u)) brightness.push_back(coarse(v, u));
  std::nth_element(brightness.begin(), brightness.begin() + brightness.size() / 2, brightness.end());
  const float wall_brightness = kLitShareOfMedian * brightness[brightness.size() / 2];

  std::vector<double> radial(kSectors, 0), energy(kSectors, 0);
  const double inner_px = kInnerRadius * frame.cols;
  for (int v = 0; v < frame.rows; ++v)
    for (int u = 0; u < frame.cols; ++u) {
      const double dx = u - wall.lumen_px.x(), dy = v - wall.lumen_px.y(), r = std::hypot(dx, dy);
      if (!lit(v, u) || r <= inner_px || coarse(v, u) <= wall_brightness) continue;
      const double along = (gx(v, u) * dx + gy(v, u) * dy) / r, across = (gy(v, u) * dx - gx(v, u) * dy) / r;
      const int sector = int((std::atan2(dy, dx) + M_PI) / (2 * M_PI) * kSectors) % kSectors;
      radial[sector] += along * along - across * across;
      energy[sector] += along * along + across * across;
    }
  const double all_energy = std::accumulate(energy.begin(), energy.end(), 0.0);
  if (all_energy <= 0) return wall;
  wall.ring_share = std::accumulate(radial.begin(), radial.end(), 0.0) / all_energy;
  const auto sector_angle = [](double sector) { return (sector + 0.5) / kSectors * 2 * M_PI - M_PI; };
  // The arc centred on sector k: the rings' radial share beside it minus within it (sectors with no pixels left out).
  const double half_arc = options.arc_deg * M_PI / 360;
  const auto contrast_at = [&](int k) {
    double inside = 0, outside = 0;
    int inside_count = 0, outside_count = 0;
    for (int s = 0; s < kSectors; ++s) {
      if (energy[s] <= 0) continue;
      const double share = radial[s] / energy[s];
      if (std::abs(WrappedAngle(sector_angle(s) - sector_angle(k))) < half_arc) {
        inside += share;
        ++inside_count;
      } else {
        outside += share;
        ++outside_count;
      }
    }
    return inside_count && outside_count ? outside / outside_count - inside / inside_count
                                         : -std::numeric_limits<double>::infinity();
  };
  std::vector<double> contrast(kSectors);
  int best = 0;
  for (int k = 0; k < kSectors; ++k) {
    contrast[k] = contrast_at(k);
    if (contrast[k] > contrast[best]) best = k;
  }
  if (!std::isfinite(contrast[best])) return wall;
  // The peak between sectors: a parabola through the best and its neighbours.
  const double before = contrast[(best + kSectors - 1) % kSectors], after = contrast[(best + 1) % kSectors];
  const double curvature = before - 2 * contrast[best] + after;
  const double offset =
      std::isfinite(before) && std::isfinite(after) && curvature < 0 ? 0.5 * (before - after) / curvature : 0;
  const double angle = sector_angle(best + offset);
  wall.back_in_image = {std::cos(angle), std::sin(angle)};
  wall.contrast = contrast[best];
  wall.found = wall.ring_share >= options.min_ring_share && wall.contrast >= options.min_contrast;
  return wall;
}

Eigen::Isometry3d TurnedToBack(const Eigen::Isometry3d& world_from_cam, const Eigen::Vector3d& posterior,
                               const Eigen::Vector2d& back_in_image) {
  const Eigen::Vector3d seen = world_from_cam.linear().transpose() * posterior;
  if (seen.head<2>().norm() < 1e-6 * seen.norm() || back_in_image.norm() == 0) return world_from_cam;
  // A camera turned by `turn` about its z sees a direction at its old image angle minus `turn`.
  const double turn = std::atan2(seen.y(), seen.x()) - std::atan2(back_in_image.y(), back_in_image.x());
  Eigen::Isometry3d turned = world_from_cam;
  turned.linear() = world_from_cam.linear() * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return turned;
}

}  // namespace ddvnb
