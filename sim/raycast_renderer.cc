#include "sim/raycast_renderer.h"

#include <cmath>
#include <cstring>

#include <embree3/rtcore.h>

#include "core/error.h"
#include "core/lens_rays.h"

namespace ddvnb {

RaycastRenderer::RaycastRenderer(const TriangleMesh& mesh, const RendererOptions& options)
    : vertex_count_(mesh.vertices.size()), smooth_normals_(options.smooth_normals) {
  mesh.Check("raycast renderer");  // before anything indexes its vertices
  const bool deformable = options.deformable;
  if (smooth_normals_) {
    shape_ = mesh;
    vertex_normals_ = mesh.VertexNormals();
  }
  // One internal thread: callers parallelise over frames or registrations, not inside one render.
  device_ = rtcNewDevice("threads=1");
  if (!device_) throw Error("raycast renderer: cannot create an Embree device");
  scene_ = rtcNewScene(device_);
  // Embree refits a geometry's own BVH only in a two-level scene (scene quality LOW).
  rtcSetSceneBuildQuality(scene_, deformable ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_HIGH);
  // Robust: watertight, rays through shared edges never slip by.
  rtcSetSceneFlags(scene_, deformable ? RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_DYNAMIC : RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (deformable) rtcSetGeometryBuildQuality(geometry, RTC_BUILD_QUALITY_REFIT);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.vertices.size()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.faces.size()));
  for (size_t i = 0; i < mesh.vertices.size(); ++i) std::memcpy(vertices + 3 * i, mesh.vertices[i].data(), 12);
  for (size_t i = 0; i < mesh.faces.size(); ++i)
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(mesh.faces[i][k]);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  if (deformable)
    geometry_ = geometry;  // released with the scene
  else
    rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw Error("raycast renderer: Embree failed to build the scene");
}

RaycastRenderer::~RaycastRenderer() {
  if (geometry_) rtcReleaseGeometry(geometry_);
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

void RaycastRenderer::MoveVertices(const std::vector<Eigen::Vector3f>& vertices) {
  if (!geometry_) throw Error("raycast renderer: MoveVertices on a renderer not built deformable");
  if (vertices.size() != vertex_count_)
    throw Error(Cat("raycast renderer: ", vertices.size(), " vertices for a mesh of ", vertex_count_));
  for (size_t i = 0; i < vertices.size(); ++i)
    if (!vertices[i].allFinite()) throw Error(Cat("raycast renderer: vertex ", i, " is not finite"));
  auto* buffer = static_cast<float*>(rtcGetGeometryBufferData(geometry_, RTC_BUFFER_TYPE_VERTEX, 0));
  for (size_t i = 0; i < vertices.size(); ++i) std::memcpy(buffer + 3 * i, vertices[i].data(), 12);
  rtcUpdateGeometryBuffer(geometry_, RTC_BUFFER_TYPE_VERTEX, 0);
  rtcCommitGeometry(geometry_);
  rtcCommitScene(scene_);
  if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw Error("raycast renderer: Embree failed to refit the scene");
  if (smooth_normals_) {
    shape_.vertices = vertices;
    vertex_normals_ = shape_.VertexNormals();
  }
}

template <bool kWithNormals>
void RaycastRenderer::Render(const Camera& camera, const Eigen::Isometry3d& world_from_cam, cv::Mat1f* depth,
                             cv::Mat3f* normals, ParallelTeam* team) const {
  camera.Check("render camera");
  if (!world_from_cam.matrix().allFinite()) throw Error("render: pose is not finite");
  depth->create(camera.height, camera.width);  // memory kept when the size is the same
  *depth = 0.0f;
  if (kWithNormals) *normals = cv::Mat3f::zeros(camera.height, camera.width);
  const Eigen::Matrix3f rotation = world_from_cam.linear().cast<float>();
  const Eigen::Vector3f origin = world_from_cam.translation().cast<float>();
  const float inv_fx = float(1 / camera.fx), inv_fy = float(1 / camera.fy);
  // Through a lens, each pixel's own ray; a pinhole's, from K.
  const std::shared_ptr<const cv::Mat3f> lens_rays = camera.HasDistortion() ? LensRays(camera) : nullptr;
  const cv::Mat3f* lens = lens_rays.get();
  const float cx = float(camera.cx), cy = float(camera.cy);
  const auto ray_in_cam = [lens, cx, cy, inv_fx, inv_fy](int u, int v) {
    if (!lens) return Eigen::Vector3f((u - cx) * inv_fx, (v - cy) * inv_fy, 1.0f);
    const cv::Vec3f& ray = (*lens)(v, u);
    return Eigen::Vector3f(ray[0], ray[1], ray[2]);
  };
  // 4x4 pixel tiles: neighbouring rays traverse the same nodes. A row of tiles is a team's item.
  const auto render_tile_row = [&](int tile_row) {
    // The packet's float stores could alias what a reference reaches: the loop's constants are this call's own.
    const Eigen::Matrix3f world_from_cam_rotation = rotation;
    const Eigen::Vector3f centre = origin;
    const float near_mm = float(camera.near_mm), far_mm = float(camera.far_mm);
    const int width = camera.width, height = camera.height;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const int v0 = 4 * tile_row;
    for (int u0 = 0; u0 < width; u0 += 4) {
      alignas(64) RTCRayHit16 packet;
      alignas(64) int valid[16];
      for (int i = 0; i < 16; ++i) {
        const int u = u0 + (i & 3), v = v0 + (i >> 2);
        const bool inside = u < width && v < height;
        // The direction has camera z = 1, so the hit distance t is the camera-space depth (z = 0: the lens has no
        // ray there).
        const Eigen::Vector3f ray = inside ? ray_in_cam(u, v) : Eigen::Vector3f(0, 0, 1);
        valid[i] = inside && ray.z() > 0 ? -1 : 0;
        const Eigen::Vector3f direction = world_from_cam_rotation * (ray.z() > 0 ? ray : Eigen::Vector3f(0, 0, 1));
        packet.ray.org_x[i] = centre.x();
        packet.ray.org_y[i] = centre.y();
        packet.ray.org_z[i] = centre.z();
        packet.ray.dir_x[i] = direction.x();
        packet.ray.dir_y[i] = direction.y();
        packet.ray.dir_z[i] = direction.z();
        packet.ray.tnear[i] = near_mm;
        packet.ray.tfar[i] = far_mm;
        packet.ray.time[i] = 0;
        packet.ray.mask[i] = ~0u;
        packet.ray.id[i] = i;
        packet.ray.flags[i] = 0;
        packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, scene_, &context, &packet);
      for (int i = 0; i < 16; ++i) {
        if (!valid[i] || packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
        const int u = u0 + (i & 3), v = v0 + (i >> 2);
        (*depth)(v, u) = packet.ray.tfar[i];
        if (kWithNormals) {
          Eigen::Vector3f normal = rotation.transpose() *
                                   Eigen::Vector3f(packet.hit.Ng_x[i], packet.hit.Ng_y[i], packet.hit.Ng_z[i]);
          normal.normalize();
          if (normal.dot(ray_in_cam(u, v)) > 0) normal = -normal;  // face the camera whatever the winding
          if (smooth_normals_) {
            // The vertex normals at the hit's barycentric coordinates, on the face's side the camera sees; the
            // face's own where they cancel.
            const Eigen::Vector3i& face = shape_.faces[packet.hit.primID[i]];
            const float b1 = packet.hit.u[i], b2 = packet.hit.v[i];
            const Eigen::Vector3f smooth = rotation.transpose() * ((1 - b1 - b2) * vertex_normals_[face[0]] +
                                                                   b1 * vertex_normals_[face[1]] +
                                                                   b2 * vertex_normals_[face[2]]);
            if (smooth.squaredNorm() > 1e-6f)
              normal = smooth.dot(normal) < 0 ? -smooth.normalized() : smooth.normalized();
          }
          (*normals)(v, u) = cv::Vec3f(normal.x(), normal.y(), normal.z());
        }
      }
    }
  };
  const int tile_rows = (camera.height + 3) / 4;
  if (team) {
    team->For(tile_rows, render_tile_row);
  } else {
    for (int tile_row = 0; tile_row < tile_rows; ++tile_row) render_tile_row(tile_row);
  }
}

cv::Mat1f RaycastRenderer::RenderDepth(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const {
  cv::Mat1f depth;
  Render<false>(camera, world_from_cam, &depth, nullptr, nullptr);
  return depth;
}

void RaycastRenderer::RenderDepthInto(const Camera& camera, const Eigen::Isometry3d& world_from_cam, cv::Mat1f* depth,
                                      ParallelTeam* team) const {
  Render<false>(camera, world_from_cam, depth, nullptr, team);
}

SurfaceView RaycastRenderer::RenderSurface(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const {
  SurfaceView view;
  Render<true>(camera, world_from_cam, &view.depth_mm, &view.normal_cam, nullptr);
  return view;
}

}  // namespace ddvnb
