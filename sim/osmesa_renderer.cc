#include "sim/osmesa_renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/lens_rays.h"

namespace ddvnb {
namespace {

constexpr const char* kVertexShader = R"(#version 120
uniform mat4 cam_from_world;
uniform mat4 clip_from_cam;
attribute vec3 position_world;
attribute vec3 normal_world;
varying vec3 position_cam;
varying vec3 smooth_normal_cam;
void main() {
  vec4 p = cam_from_world * vec4(position_world, 1.0);
  position_cam = p.xyz;
  smooth_normal_cam = mat3(cam_from_world) * normal_world;
  gl_Position = clip_from_cam * p;
}
)";

// Writes (z, normal) per fragment: the face's own normal from screen-space derivatives, turned towards the camera
// (face winding never matters); with smooth normals the vertex normals interpolated, on the side of the face the
// camera sees, where they do not cancel.
constexpr const char* kFragmentShader = R"(#version 120
varying vec3 position_cam;
varying vec3 smooth_normal_cam;
uniform bool smooth_normals;
void main() {
  vec3 n = normalize(cross(dFdx(position_cam), dFdy(position_cam)));
  if (dot(n, position_cam) > 0.0) n = -n;
  if (smooth_normals && dot(smooth_normal_cam, smooth_normal_cam) > 1e-6) {
    vec3 s = normalize(smooth_normal_cam);
    n = dot(s, n) < 0.0 ? -s : s;
  }
  gl_FragColor = vec4(position_cam.z, n);
}
)";

GLuint Compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    throw Error(Cat("osmesa renderer: shader does not compile: ", log));
  }
  return shader;
}

}  // namespace

struct OsmesaRenderer::Context {
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> window;  // the 1x1 default framebuffer; rendering goes to the FBO
  GLuint program = 0, vertex_buffer = 0, normal_buffer = 0, index_buffer = 0;
  GLint position_attribute = -1, normal_attribute = -1, cam_from_world_uniform = -1, clip_from_cam_uniform = -1,
        smooth_normals_uniform = -1;
  bool smooth_normals = false;
  GLsizei index_count = 0;
  GLuint framebuffer = 0, color_texture = 0, depth_buffer = 0;
  int fbo_width = 0, fbo_height = 0;

  void MakeCurrent() {
    if (!OSMesaMakeCurrent(gl, window.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw Error("osmesa renderer: cannot make the context current");
  }

  void EnsureFramebuffer(int width, int height) {
    if (width == fbo_width && height == fbo_height) return;
    if (framebuffer) {
      glDeleteFramebuffers(1, &framebuffer);
      glDeleteTextures(1, &color_texture);
      glDeleteRenderbuffers(1, &depth_buffer);
    }
    glGenTextures(1, &color_texture);
    glBindTexture(GL_TEXTURE_2D, color_texture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
    glGenRenderbuffers(1, &depth_buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_buffer);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_texture, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_buffer);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw Error("osmesa renderer: float framebuffer is not supported by this Mesa");
    fbo_width = width;
    fbo_height = height;
  }
};

Eigen::Matrix4f OsmesaRenderer::Projection(const Camera& camera) {
  const double w = camera.width, h = camera.height, n = camera.near_mm, f = camera.far_mm;
  Eigen::Matrix4d m;
  m << 2 * camera.fx / w, 0, (2 * camera.cx + 1) / w - 1, 0,  //
      0, 2 * camera.fy / h, (2 * camera.cy + 1) / h - 1, 0,   //
      0, 0, (f + n) / (f - n), -2 * f * n / (f - n),          //
      0, 0, 1, 0;
  return m.cast<float>();
}

OsmesaRenderer::OsmesaRenderer(const TriangleMesh& mesh, const RendererOptions& options)
    : context_(std::make_unique<Context>()) {
  mesh.Check("osmesa renderer");
  if (options.deformable)
    throw Error("osmesa renderer: a deforming airway renders with the raycast backend only (it refits the BVH)");
  context_->smooth_normals = options.smooth_normals;
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_COMPAT_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 2, OSMESA_CONTEXT_MINOR_VERSION, 1, 0};
  context_->gl = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context_->gl) throw Error("osmesa renderer: cannot create an OSMesa context");
  context_->window.assign(4, 0);
  std::lock_guard<std::mutex> lock(mutex_);
  context_->MakeCurrent();

  const GLuint program = glCreateProgram();
  glAttachShader(program, Compile(GL_VERTEX_SHADER, kVertexShader));
  glAttachShader(program, Compile(GL_FRAGMENT_SHADER, kFragmentShader));
  glLinkProgram(program);
  GLint linked = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (!linked) throw Error("osmesa renderer: shader program does not link");
  context_->program = program;
  context_->position_attribute = glGetAttribLocation(program, "position_world");
  context_->normal_attribute = glGetAttribLocation(program, "normal_world");
  context_->cam_from_world_uniform = glGetUniformLocation(program, "cam_from_world");
  context_->clip_from_cam_uniform = glGetUniformLocation(program, "clip_from_cam");
  context_->smooth_normals_uniform = glGetUniformLocation(program, "smooth_normals");

  glGenBuffers(1, &context_->vertex_buffer);
  glBindBuffer(GL_ARRAY_BUFFER, context_->vertex_buffer);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.vertices.size() * sizeof(Eigen::Vector3f)), mesh.vertices.data(),
               GL_STATIC_DRAW);
  const std::vector<Eigen::Vector3f> normals = mesh.VertexNormals();
  glGenBuffers(1, &context_->normal_buffer);
  glBindBuffer(GL_ARRAY_BUFFER, context_->normal_buffer);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(normals.size() * sizeof(Eigen::Vector3f)), normals.data(), GL_STATIC_DRAW);
  std::vector<GLuint> indices;
  indices.reserve(mesh.faces.size() * 3);
  for (const Eigen::Vector3i& f : mesh.faces)
    for (int k = 0; k < 3; ++k) indices.push_back(GLuint(f[k]));
  glGenBuffers(1, &context_->index_buffer);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, context_->index_buffer);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(GLuint)), indices.data(), GL_STATIC_DRAW);
  context_->index_count = GLsizei(indices.size());
  if (glGetError() != GL_NO_ERROR) throw Error("osmesa renderer: cannot upload the mesh");
}

OsmesaRenderer::~OsmesaRenderer() {
  if (context_->gl) OSMesaDestroyContext(context_->gl);
}

namespace {

// How far off its axis a pinhole render of a lens reaches: the image grows with the tangent (3.7 focal lengths
// each side at 75 deg).
constexpr double kMaxOffAxisDeg = 75;

}  // namespace

SurfaceView OsmesaRenderer::RenderSurface(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const {
  camera.Check("render camera");
  if (!world_from_cam.matrix().allFinite()) throw Error("render: pose is not finite");
  if (!camera.HasDistortion()) return RenderPinhole(camera, world_from_cam);
  const std::shared_ptr<const cv::Mat3f> rays = LensRays(camera);
  double reach_x = 0, reach_y = 0;  // the widest ray, in normalised image units
  for (const cv::Vec3f& ray : *rays) {
    if (!(ray[2] > 0)) continue;
    reach_x = std::max(reach_x, double(std::abs(ray[0])));
    reach_y = std::max(reach_y, double(std::abs(ray[1])));
  }
  const double reach_deg = std::atan(std::max(reach_x, reach_y)) * 180 / M_PI;
  if (reach_deg > kMaxOffAxisDeg)
    throw Error(Cat("osmesa renderer: the lens's pixels see up to ", reach_deg, " deg off its axis and a pinhole "
                    "render reaches ", kMaxOffAxisDeg, ": use the raycast backend (the default)"));
  Camera wide = camera.Undistorted();
  wide.fx = camera.fx;  // the raw frame's resolution at the centre, whatever the frames are undistorted to
  wide.fy = camera.fy;
  wide.width = 2 * static_cast<int>(std::ceil(reach_x * camera.fx)) + 3;
  wide.height = 2 * static_cast<int>(std::ceil(reach_y * camera.fy)) + 3;
  wide.cx = (wide.width - 1) / 2.0;
  wide.cy = (wide.height - 1) / 2.0;
  const SurfaceView pinhole = RenderPinhole(wide, world_from_cam);
  SurfaceView view;
  view.depth_mm = cv::Mat1f::zeros(camera.height, camera.width);
  view.normal_cam = cv::Mat3f::zeros(camera.height, camera.width);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const cv::Vec3f& ray = (*rays)(v, u);
      if (!(ray[2] > 0)) continue;
      const int x = static_cast<int>(std::lround(wide.fx * ray[0] + wide.cx));
      const int y = static_cast<int>(std::lround(wide.fy * ray[1] + wide.cy));
      view.depth_mm(v, u) = pinhole.depth_mm(y, x);  // z is the same on the ray, whichever image it is seen in
      view.normal_cam(v, u) = pinhole.normal_cam(y, x);
    }
  return view;
}

SurfaceView OsmesaRenderer::RenderPinhole(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const {
  std::lock_guard<std::mutex> lock(mutex_);
  Context& c = *context_;
  c.MakeCurrent();
  c.EnsureFramebuffer(camera.width, camera.height);
  glBindFramebuffer(GL_FRAMEBUFFER, c.framebuffer);
  glViewport(0, 0, camera.width, camera.height);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClearColor(0, 0, 0, 0);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(c.program);
  const Eigen::Matrix4f cam_from_world = world_from_cam.inverse(Eigen::Isometry).matrix().cast<float>();
  const Eigen::Matrix4f clip_from_cam = Projection(camera);
  glUniformMatrix4fv(c.cam_from_world_uniform, 1, GL_FALSE, cam_from_world.data());  // column-major, as Eigen
  glUniformMatrix4fv(c.clip_from_cam_uniform, 1, GL_FALSE, clip_from_cam.data());
  glUniform1i(c.smooth_normals_uniform, c.smooth_normals ? 1 : 0);
  glBindBuffer(GL_ARRAY_BUFFER, c.vertex_buffer);
  glEnableVertexAttribArray(GLuint(c.position_attribute));
  glVertexAttribPointer(GLuint(c.position_attribute), 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, c.normal_buffer);
  glEnableVertexAttribArray(GLuint(c.normal_attribute));
  glVertexAttribPointer(GLuint(c.normal_attribute), 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, c.index_buffer);
  glDrawElements(GL_TRIANGLES, c.index_count, GL_UNSIGNED_INT, nullptr);
  cv::Mat4f pixels(camera.height, camera.width);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, camera.width, camera.height, GL_RGBA, GL_FLOAT, pixels.data);
  if (glGetError() != GL_NO_ERROR) throw Error("osmesa renderer: rendering failed");

  SurfaceView view;
  view.depth_mm.create(camera.height, camera.width);
  view.normal_cam.create(camera.height, camera.width);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const cv::Vec4f& p = pixels(v, u);  // GL row v is image row v (see Projection)
      const bool hit = p[0] > 0;
      view.depth_mm(v, u) = hit ? p[0] : 0.0f;
      view.normal_cam(v, u) = hit ? cv::Vec3f(p[1], p[2], p[3]) : cv::Vec3f(0, 0, 0);
    }
  return view;
}

cv::Mat1f OsmesaRenderer::RenderDepth(const Camera& camera, const Eigen::Isometry3d& world_from_cam) const {
  return RenderSurface(camera, world_from_cam).depth_mm;
}

}  // namespace ddvnb
