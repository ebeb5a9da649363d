#include "sim/mesh_simplifier.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Dense>

#include "core/error.h"

namespace ddvnb {
namespace {

// Area-weighted sum of plane quadrics: cost(p) / area is the mean squared distance of p to the planes.
struct Quadric {
  Eigen::Matrix4d q = Eigen::Matrix4d::Zero();
  double area = 0;
  void AddPlane(const Eigen::Vector3d& normal, double d, double weight) {
    const Eigen::Vector4d plane(normal.x(), normal.y(), normal.z(), d);
    q += weight * plane * plane.transpose();
    area += weight;
  }
  double MeanSquaredDistance(const Eigen::Vector3d& p) const {
    const Eigen::Vector4d h(p.x(), p.y(), p.z(), 1.0);
    return area > 0 ? std::max(0.0, h.dot(q * h)) / area : 0.0;
  }
};

struct Candidate {
  float cost;
  int a, b;
};

class Simplifier {
 public:
  Simplifier(TriangleMesh* mesh, const SimplifyOptions& options) : mesh_(*mesh), options_(options) {
    const size_t n = mesh_.vertices.size();
    position_.resize(n);
    for (size_t i = 0; i < n; ++i) position_[i] = mesh_.vertices[i].cast<double>();
    faces_.assign(mesh_.faces.begin(), mesh_.faces.end());
    face_alive_.assign(faces_.size(), true);
    vertex_faces_.resize(n);
    quadric_.resize(n);
    vertex_alive_.assign(n, true);
    for (int f = 0; f < static_cast<int>(faces_.size()); ++f) {
      for (int k = 0; k < 3; ++k) vertex_faces_[faces_[f][k]].push_back(f);
      const Eigen::Vector3d& p0 = position_[faces_[f][0]];
      const Eigen::Vector3d cross = (position_[faces_[f][1]] - p0).cross(position_[faces_[f][2]] - p0);
      const double area = 0.5 * cross.norm();
      if (area <= 0) continue;
      const Eigen::Vector3d normal = cross.normalized();
      for (int k = 0; k < 3; ++k) quadric_[faces_[f][k]].AddPlane(normal, -normal.dot(p0), area);
    }
    alive_faces_ = static_cast<int>(faces_.size());
  }

  // Passes over all edges in order of cost: each pass collapses every edge under the bound whose endpoints no
  // earlier collapse of the same pass touched (the cost of an edge depends only on its endpoints' quadrics, so
  // the costs computed at the pass's start stay exact). Sorting a
  // flat array per pass is far kinder to the cache than a heap of millions of stale entries.
  SimplifySummary Run() {
    SimplifySummary summary;
    summary.faces_before = alive_faces_;
    const double max_cost = options_.max_error_mm * options_.max_error_mm;
    std::vector<Candidate> candidates;
    std::vector<char> locked;
    std::vector<int> neighbours;
    while (alive_faces_ > std::max(options_.target_faces, 4)) {
      candidates.clear();
      for (int v = 0; v < static_cast<int>(position_.size()); ++v) {
        if (!vertex_alive_[v]) continue;
        Neighbours(v, &neighbours);
        for (int w : neighbours) {
          if (w < v) continue;
          double cost = 0;
          Optimal(v, w, &cost);
          if (cost <= max_cost) candidates.push_back({float(cost), v, w});
        }
      }
      std::sort(candidates.begin(), candidates.end(),
                [](const Candidate& x, const Candidate& y) { return x.cost < y.cost; });
      locked.assign(position_.size(), 0);
      int collapsed = 0;
      for (const Candidate& c : candidates) {
        if (locked[c.a] || locked[c.b]) continue;
        if (alive_faces_ <= std::max(options_.target_faces, 4)) break;
        double cost = 0;
        if (!Collapse(c.a, c.b, Optimal(c.a, c.b, &cost))) {
          ++summary.rejected;
          continue;
        }
        ++collapsed;
        locked[c.a] = 1;  // only edges at the merged vertex changed cost; b is gone
      }
      summary.collapses += collapsed;
      if (collapsed == 0) break;
    }
    Compact();
    summary.faces_after = static_cast<int>(mesh_.faces.size());
    return summary;
  }

 private:
  // The sorted distinct vertices sharing a face with v.
  void Neighbours(int v, std::vector<int>* out) const {
    out->clear();
    for (int f : vertex_faces_[v])
      for (int k = 0; k < 3; ++k)
        if (faces_[f][k] != v) out->push_back(faces_[f][k]);
    std::sort(out->begin(), out->end());
    out->erase(std::unique(out->begin(), out->end()), out->end());
  }

  // The merged vertex of edge ab and its cost.
  Eigen::Vector3d Optimal(int a, int b, double* cost) const {
    Quadric sum = quadric_[a];
    sum.q += quadric_[b].q;
    sum.area += quadric_[b].area;
    // The optimal position solves the quadric's 3x3 system; near-singular systems (flat regions) fall back to
    // the best of the endpoints and the midpoint.
    Eigen::Vector3d best = 0.5 * (position_[a] + position_[b]);
    double best_cost = sum.MeanSquaredDistance(best);
    const Eigen::Matrix3d A = sum.q.topLeftCorner<3, 3>();
    Eigen::Matrix3d inverse;
    bool invertible = false;
    const double scale = A.cwiseAbs().maxCoeff();
    A.computeInverseWithCheck(inverse, invertible, 1e-9 * scale * scale * scale);
    if (invertible) {
      const Eigen::Vector3d p = -inverse * sum.q.topRightCorner<3, 1>();
      // Keep the optimum near the edge; far-away optima come from ill-conditioning.
      if ((p - best).norm() < (position_[a] - position_[b]).norm()) {
        const double cost = sum.MeanSquaredDistance(p);
        if (cost < best_cost) best = p, best_cost = cost;
      }
    }
    for (const Eigen::Vector3d& p : {position_[a], position_[b]}) {
      const double cost = sum.MeanSquaredDistance(p);
      if (cost < best_cost) best = p, best_cost = cost;
    }
    *cost = best_cost;
    return best;
  }

  bool Collapse(int a, int b, const Eigen::Vector3d& p) {
    // Link condition: the common neighbours of a and b are exactly the apexes of the two faces on edge ab.
    Neighbours(a, &around_a_);
    Neighbours(b, &around_b_);
    std::vector<int>& common = common_;
    common.clear();
    std::set_intersection(around_a_.begin(), around_a_.end(), around_b_.begin(), around_b_.end(),
                          std::back_inserter(common));
    std::vector<int> shared_faces;
    for (int f : vertex_faces_[a])
      if (faces_[f][0] == b || faces_[f][1] == b || faces_[f][2] == b) shared_faces.push_back(f);
    if (shared_faces.size() != 2 || common.size() != 2) return false;
    // No face may flip or collapse to a sliver.
    for (int v : {a, b})
      for (int f : vertex_faces_[v]) {
        if (std::find(shared_faces.begin(), shared_faces.end(), f) != shared_faces.end()) continue;
        Eigen::Vector3d corners[3], moved[3];
        for (int k = 0; k < 3; ++k) {
          corners[k] = position_[faces_[f][k]];
          moved[k] = (faces_[f][k] == a || faces_[f][k] == b) ? p : corners[k];
        }
        const Eigen::Vector3d before = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
        const Eigen::Vector3d after = (moved[1] - moved[0]).cross(moved[2] - moved[0]);
        const double after_norm = after.norm();
        const double longest = std::max({(moved[1] - moved[0]).squaredNorm(), (moved[2] - moved[1]).squaredNorm(),
                                         (moved[0] - moved[2]).squaredNorm()});
        if (after_norm < 1e-3 * longest) return false;                            // degenerate
        if (before.dot(after) < 0.5 * before.norm() * after_norm) return false;  // turns by > 60 deg
      }
    for (int f : shared_faces) {
      face_alive_[f] = false;
      --alive_faces_;
    }
    std::vector<int> merged;
    for (int v : {a, b})
      for (int f : vertex_faces_[v]) {
        if (!face_alive_[f]) continue;
        for (int k = 0; k < 3; ++k)
          if (faces_[f][k] == b) faces_[f][k] = a;
        merged.push_back(f);
      }
    std::sort(merged.begin(), merged.end());
    merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
    vertex_faces_[a] = std::move(merged);
    vertex_faces_[b].clear();
    for (int v : common)  // the apexes lost a face each
      vertex_faces_[v].erase(std::remove_if(vertex_faces_[v].begin(), vertex_faces_[v].end(),
                                            [&](int f) { return !face_alive_[f]; }),
                             vertex_faces_[v].end());
    position_[a] = p;
    quadric_[a].q += quadric_[b].q;
    quadric_[a].area += quadric_[b].area;
    vertex_alive_[b] = false;
    return true;
  }

  void Compact() {
    std::vector<int> remap(position_.size(), -1);
    TriangleMesh out;
    for (size_t f = 0; f < faces_.size(); ++f) {
      if (!face_alive_[f]) continue;
      Eigen::Vector3i g;
      for (int k = 0; k < 3; ++k) {
        int& index = remap[faces_[f][k]];
        if (index < 0) {
          index = static_cast<int>(out.vertices.size());
          out.vertices.push_back(position_[faces_[f][k]].cast<float>());
        }
        g[k] = index;
      }
      out.faces.push_back(g);
    }
    mesh_ = std::move(out);
  }

  TriangleMesh& mesh_;
  const SimplifyOptions& options_;
  std::vector<Eigen::Vector3d> position_;
  std::vector<Eigen::Vector3i> faces_;
  std::vector<bool> face_alive_, vertex_alive_;
  std::vector<std::vector<int>> vertex_faces_;
  std::vector<Quadric> quadric_;
  int alive_faces_ = 0;
  std::vector<int> around_a_, around_b_, common_;  // scratch of Collapse
};

}  // namespace

void SimplifyOptions::Check(const std::string& context) const {
  CheckOption(max_error_mm >= 0 && std::isfinite(max_error_mm), context, "max_error_mm", "must be >= 0", max_error_mm);
  CheckOption(target_faces >= 0, context, "target_faces", "must be >= 0", target_faces);
}

std::string SimplifySummary::BriefReport() const {
  return Cat("simplify: ", faces_before, " -> ", faces_after, " faces (", collapses, " collapses, ", rejected,
             " rejected) in ", seconds, " s");
}

SimplifySummary SimplifyMesh(TriangleMesh* mesh, const SimplifyOptions& options) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  SimplifySummary summary = Simplifier(mesh, options).Run();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace ddvnb
