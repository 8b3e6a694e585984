// The GL 3.3 core-profile renderer. Three programs: lit triangles (Blinn-Phong, two-sided, with a
// constant offset and scale for the active-milestone sphere), sphere impostors for milestones,
// and unlit lines.

#include "softplan/render/renderer.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "gl_api.hpp"
#include "scene_geometry.hpp"
#include "softplan/render/colormap.hpp"

namespace softplan::render {

using detail::gl;
namespace {

using detail::LineVertex;
using detail::LitVertex;

// Eye-space unit directions towards the lights: key above-left of the viewer, fill from the right
// and a little below.
constexpr float kKeyLight[3] = {-0.30F, 0.55F, 0.78F};
// Opacity of obstacles with RenderOptions::translucent_obstacles.
constexpr float kTranslucentAlpha = 0.35F;
constexpr float kFillLight[3] = {0.70F, -0.10F, 0.71F};

constexpr const char* kLitVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
layout(location = 3) in vec4 a_instance;  // xyz: offset (m), w: scale (a constant attribute)
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_normal;
out vec3 v_colour;
out vec3 v_eye;
void main() {
  vec4 eye = u_view * vec4(a_position * a_instance.w + a_instance.xyz, 1.0);
  v_eye = eye.xyz;
  v_normal = mat3(u_view) * a_normal;  // the view is a rigid motion
  v_colour = a_colour;
  gl_Position = u_projection * eye;
}
)";

// Blinn-Phong with a key light above-left of the viewer and a weaker fill light from the right, so
// that faces turned either way from the camera stay readable; lit from both sides (open obstacle
// meshes, and a body seen through a gap are still shaded).
constexpr const char* kLitFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec3 v_colour;
in vec3 v_eye;
uniform vec3 u_key;   // eye space, unit, towards the light
uniform vec3 u_fill;
uniform float u_alpha;  // < 1: translucent obstacles, blended over what is behind them
out vec4 frag_colour;
void main() {
  vec3 view = normalize(-v_eye);
  float len = length(v_normal);
  vec3 n = len > 1e-20 ? v_normal / len : view;
  if (dot(n, view) < 0.0) n = -n;
  float diffuse = 0.60 * max(dot(n, u_key), 0.0) + 0.30 * max(dot(n, u_fill), 0.0);
  float specular = pow(max(dot(n, normalize(u_key + view)), 0.0), 48.0);
  frag_colour = vec4(v_colour * (0.28 + diffuse) + vec3(0.20 * specular), u_alpha);
}
)";

// Milestones as sphere impostors: one point sprite each, sized to the sphere's projection, shaded
// and depth-corrected per fragment as the sphere's front half (drawn as it would be seen head-on;
// at the few pixels a milestone covers the difference from a true perspective sphere is
// invisible). A roadmap of thousands of milestones then costs thousands of vertices, not ~10⁵
// triangles.
constexpr const char* kSpriteVertexShader = R"(#version 330 core
layout(location = 0) in vec4 a_sphere;  // xyz: centre (m), w: radius (m)
uniform mat4 u_view;
uniform mat4 u_projection;
uniform float u_half_height;  // viewport height / 2, pixels
out vec3 v_centre;
out float v_radius;
void main() {
  vec4 eye = u_view * vec4(a_sphere.xyz, 1.0);
  v_centre = eye.xyz;
  v_radius = a_sphere.w;
  gl_Position = u_projection * eye;
  float diameter = 2.0 * a_sphere.w * u_projection[1][1] * u_half_height / max(-eye.z, 1e-6);
  gl_PointSize = clamp(diameter, 2.0, 255.0);
}
)";

constexpr const char* kSpriteFragmentShader = R"(#version 330 core
in vec3 v_centre;
in float v_radius;
uniform mat4 u_projection;
uniform vec3 u_colour;
uniform vec3 u_key;
uniform vec3 u_fill;
out vec4 frag_colour;
void main() {
  vec2 p = gl_PointCoord * 2.0 - 1.0;
  p.y = -p.y;
  float r2 = dot(p, p);
  if (r2 > 1.0) discard;
  vec3 n = vec3(p, sqrt(1.0 - r2));
  vec4 clip = u_projection * vec4(v_centre + v_radius * n, 1.0);
  gl_FragDepth = 0.5 * clip.z / clip.w + 0.5;
  float diffuse = 0.60 * max(dot(n, u_key), 0.0) + 0.30 * max(dot(n, u_fill), 0.0);
  float specular = pow(max(dot(n, normalize(u_key + vec3(0.0, 0.0, 1.0))), 0.0), 48.0);
  frag_colour = vec4(u_colour * (0.28 + diffuse) + vec3(0.20 * specular), 1.0);
}
)";

constexpr const char* kLineVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_colour;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec4 v_colour;
void main() {
  v_colour = a_colour;
  gl_Position = u_projection * u_view * vec4(a_position, 1.0);
}
)";

constexpr const char* kLineFragmentShader = R"(#version 330 core
in vec4 v_colour;
out vec4 frag_colour;
void main() { frag_colour = v_colour; }
)";

Diagnostic gl_error(std::string message) {
  return make_error(SourceLocation{"<gl>", 0, 0}, "", std::move(message));
}

const void* byte_offset(std::size_t bytes) {
  // GL takes buffer offsets as pointers (glVertexAttribPointer): the cast is the API.
  return reinterpret_cast<const void*>(  // NOLINT(performance-no-int-to-ptr)
      static_cast<std::uintptr_t>(bytes));
}

GLsizei count_of(std::size_t n) { return static_cast<GLsizei>(n); }

bool compile(GLenum type, const char* source, GLuint& shader, std::string& log) {
  shader = gl().glCreateShader(type);
  gl().glShaderSource(shader, 1, &source, nullptr);
  gl().glCompileShader(shader);
  GLint ok = 0;
  gl().glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == 0) {
    char text[2048] = {0};
    gl().glGetShaderInfoLog(shader, sizeof text, nullptr, text);
    log = text;
  }
  return ok != 0;
}

Result<GLuint> link_program(const char* vertex, const char* fragment, const char* name) {
  std::string log;
  GLuint vs = 0;
  GLuint fs = 0;
  if (!compile(GL_VERTEX_SHADER, vertex, vs, log) ||
      !compile(GL_FRAGMENT_SHADER, fragment, fs, log)) {
    gl().glDeleteShader(vs);
    gl().glDeleteShader(fs);
    return gl_error(std::string(name) + " shader does not compile: " + log);
  }
  const GLuint program = gl().glCreateProgram();
  gl().glAttachShader(program, vs);
  gl().glAttachShader(program, fs);
  gl().glLinkProgram(program);
  gl().glDeleteShader(vs);
  gl().glDeleteShader(fs);
  GLint ok = 0;
  gl().glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok == 0) {
    char text[2048] = {0};
    gl().glGetProgramInfoLog(program, sizeof text, nullptr, text);
    gl().glDeleteProgram(program);
    return gl_error(std::string(name) + " program does not link: " + text);
  }
  return program;
}

// A vertex array with one vertex buffer and optionally an index buffer.
struct Mesh {
  GLuint vao = 0;
  GLuint vbo = 0;
  GLuint ebo = 0;
  GLsizei vertex_count = 0;
  GLsizei index_count = 0;
};

void setup_lit_layout() {
  const auto stride = static_cast<GLsizei>(sizeof(LitVertex));
  gl().glEnableVertexAttribArray(0);
  gl().glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                             byte_offset(offsetof(LitVertex, position)));
  gl().glEnableVertexAttribArray(1);
  gl().glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                             byte_offset(offsetof(LitVertex, normal)));
  gl().glEnableVertexAttribArray(2);
  gl().glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride,
                             byte_offset(offsetof(LitVertex, colour)));
}

void setup_line_layout() {
  const auto stride = static_cast<GLsizei>(sizeof(LineVertex));
  gl().glEnableVertexAttribArray(0);
  gl().glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                             byte_offset(offsetof(LineVertex, position)));
  gl().glEnableVertexAttribArray(1);
  gl().glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, stride,
                             byte_offset(offsetof(LineVertex, colour)));
}

template <class Vertex>
void upload(GLuint vbo, const std::vector<Vertex>& vertices, GLenum usage) {
  gl().glBindBuffer(GL_ARRAY_BUFFER, vbo);
  gl().glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
                    vertices.empty() ? nullptr : vertices.data(), usage);
}

Mesh make_lit_mesh(const std::vector<LitVertex>& vertices, GLenum usage) {
  Mesh m;
  gl().glGenVertexArrays(1, &m.vao);
  gl().glGenBuffers(1, &m.vbo);
  gl().glBindVertexArray(m.vao);
  upload(m.vbo, vertices, usage);
  setup_lit_layout();
  m.vertex_count = count_of(vertices.size());
  return m;
}

Mesh make_line_mesh(const std::vector<LineVertex>& vertices, GLenum usage) {
  Mesh m;
  gl().glGenVertexArrays(1, &m.vao);
  gl().glGenBuffers(1, &m.vbo);
  gl().glBindVertexArray(m.vao);
  upload(m.vbo, vertices, usage);
  setup_line_layout();
  m.vertex_count = count_of(vertices.size());
  return m;
}

void destroy(Mesh& m) {
  if (m.vao != 0) gl().glDeleteVertexArrays(1, &m.vao);
  const GLuint buffers[] = {m.vbo, m.ebo};
  for (const GLuint b : buffers) {
    if (b != 0) gl().glDeleteBuffers(1, &b);
  }
  m = Mesh{};
}

detail::LineVertex line_vertex(const Vec3& p, const Rgb& c, float alpha = 1.0F) {
  LineVertex v{};
  detail::set3(v.position, p);
  v.colour[0] = c.r;
  v.colour[1] = c.g;
  v.colour[2] = c.b;
  v.colour[3] = alpha;
  return v;
}

// Links of the roadmap are context: faded, so that the path, the active segment and the removed
// links read first.
constexpr float kLinkAlpha = 0.45F;

}  // namespace

struct Renderer::Impl {
  GlContext* context = nullptr;
  RenderOptions options;
  Camera camera;
  // render.camera: follow — the camera of the first frame, moved by the body's displacement.
  bool follow = false;
  std::optional<Vec3> follow_origin;  // the body's centroid at the first frame
  Camera follow_base;
  Aabb scene_box;  // what the clip planes must contain
  double strain_limit = 0.5;
  double milestone_radius = 0.01;
  GLuint lit_program = 0;
  GLuint line_program = 0;
  GLuint sprite_program = 0;
  GLint sprite_view = -1;
  GLint sprite_projection = -1;
  GLint sprite_half_height = -1;
  GLint sprite_colour = -1;
  GLint sprite_key = -1;
  GLint sprite_fill = -1;
  GLint lit_view = -1;
  GLint lit_projection = -1;
  GLint lit_key = -1;
  GLint lit_fill = -1;
  GLint lit_alpha = -1;
  GLint line_view = -1;
  GLint line_projection = -1;
  Mesh planes;
  Mesh solids;
  Mesh movers;                   // the moving obstacles at `world_time`
  std::vector<Obstacle> moving;  // the scene's obstacles with a motion
  std::vector<LitVertex> mover_vertices;
  Mesh grid;
  Mesh bounds;
  Mesh body;
  Mesh milestones;  // point sprites: one vec4 (centre, radius) per milestone
  Mesh sphere;      // unit sphere mesh, for the active milestone
  Mesh overlay_lines;
  GLsizei link_vertices = 0;
  GLsizei removed_vertices = 0;
  GLsizei path_vertices = 0;
  GLsizei active_vertices = 0;
  double overlay_radius = -1.0;  // m; < 0: draw the whole roadmap
  float max_line_width = 1.0F;
  std::vector<Face> body_faces;               // the faces in the index buffer
  std::vector<Mesh> soft_meshes;              // one per soft obstacle (set_soft_obstacles)
  std::vector<std::vector<Face>> soft_faces;  // the faces in each one's index buffer
  std::vector<LitVertex> body_vertices;
  std::vector<LineVertex> line_scratch;
  std::vector<float> instance_scratch;

  ~Impl() {
    for (Mesh* m :
         {&planes, &solids, &movers, &grid, &bounds, &body, &milestones, &sphere, &overlay_lines})
      destroy(*m);
    for (Mesh& m : soft_meshes) destroy(m);
    if (lit_program != 0) gl().glDeleteProgram(lit_program);
    if (line_program != 0) gl().glDeleteProgram(line_program);
    if (sprite_program != 0) gl().glDeleteProgram(sprite_program);
  }

  void set_matrices(GLint view_location, GLint projection_location) const {
    const double aspect = static_cast<double>(context->width()) / context->height();
    const Mat4 view = view_matrix(camera);
    const Mat4 projection = projection_matrix(camera, aspect);
    gl().glUniformMatrix4fv(view_location, 1, GL_FALSE, view.data());
    gl().glUniformMatrix4fv(projection_location, 1, GL_FALSE, projection.data());
  }

  // A body's vertices (streamed each frame) and, when its faces changed, its index buffer.
  void upload_lit_body(const BodyView& view, Mesh& mesh, std::vector<Face>& cached_faces) {
    detail::build_body_vertices(view.positions, view.faces, view.node_strain, strain_limit,
                                body_vertices);
    gl().glBindVertexArray(mesh.vao);
    upload(mesh.vbo, body_vertices, GL_STREAM_DRAW);
    mesh.vertex_count = count_of(body_vertices.size());
    const bool same_faces =
        cached_faces.size() == view.faces.size() &&
        std::equal(cached_faces.begin(), cached_faces.end(), view.faces.begin());
    if (!same_faces) {
      cached_faces.clear();
      const std::size_t n = view.positions.size();
      // Faces with an out-of-range index are dropped rather than read out of bounds.
      std::vector<std::uint32_t> indices;
      indices.reserve(view.faces.size() * 3);
      for (const Face& f : view.faces) {
        if (std::any_of(f.begin(), f.end(), [n](std::int32_t i) {
              return i < 0 || static_cast<std::size_t>(i) >= n;
            })) {
          continue;
        }
        for (const std::int32_t i : f) indices.push_back(static_cast<std::uint32_t>(i));
      }
      cached_faces.assign(view.faces.begin(), view.faces.end());
      gl().glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.ebo);
      gl().glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                        static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
                        indices.empty() ? nullptr : indices.data(), GL_STATIC_DRAW);
      mesh.index_count = count_of(indices.size());
    }
    if (mesh.vertex_count == 0) mesh.index_count = 0;
  }

  void upload_body(const BodyView& view) { upload_lit_body(view, body, body_faces); }

  // A body mesh with its own index buffer (recorded in its vertex array).
  static Mesh make_body_mesh() {
    Mesh m = make_lit_mesh({}, GL_STREAM_DRAW);
    gl().glGenBuffers(1, &m.ebo);
    gl().glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
    return m;
  }

  void upload_soft_obstacles(std::span<const BodyView> views) {
    while (soft_meshes.size() < views.size()) {
      soft_meshes.push_back(make_body_mesh());
      soft_faces.emplace_back();
    }
    for (std::size_t k = 0; k < soft_meshes.size(); ++k) {
      if (k < views.size()) {
        upload_lit_body(views[k], soft_meshes[k], soft_faces[k]);
      } else {
        soft_meshes[k].index_count = 0;  // fewer bodies than before: the rest are not drawn
      }
    }
  }

  static void draw_indexed(const Mesh& mesh) {
    if (mesh.index_count == 0) return;
    gl().glBindVertexArray(mesh.vao);
    gl().glVertexAttrib4f(3, 0.0F, 0.0F, 0.0F, 1.0F);
    gl().glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
  }

  void upload_overlay(const RoadmapOverlay& overlay) {
    line_scratch.clear();
    const detail::OverlaySelection shown = detail::select_overlay(overlay, overlay_radius);
    const std::size_t m = overlay.milestones.size();
    auto add_links = [&](const std::vector<Edge>& links, const Rgb& colour, float alpha) {
      const std::size_t before = line_scratch.size();
      for (const Edge& e : links) {
        if (e[0] < 0 || e[1] < 0 || static_cast<std::size_t>(e[0]) >= m ||
            static_cast<std::size_t>(e[1]) >= m) {
          continue;
        }
        line_scratch.push_back(line_vertex(overlay.milestones[e[0]], colour, alpha));
        line_scratch.push_back(line_vertex(overlay.milestones[e[1]], colour, alpha));
      }
      return count_of(line_scratch.size() - before);
    };
    link_vertices = add_links(shown.links, Palette::kLink, kLinkAlpha);
    removed_vertices = add_links(overlay.removed_links, Palette::kRemovedLink, 1.0F);
    std::size_t before = line_scratch.size();
    for (std::size_t i = 1; i < overlay.path.size(); ++i) {
      line_scratch.push_back(line_vertex(overlay.path[i - 1], Palette::kPath));
      line_scratch.push_back(line_vertex(overlay.path[i], Palette::kPath));
    }
    path_vertices = count_of(line_scratch.size() - before);
    before = line_scratch.size();
    if (shown.active_segment > 0) {
      const auto i = static_cast<std::size_t>(shown.active_segment);
      line_scratch.push_back(line_vertex(overlay.path[i - 1], Palette::kActive));
      line_scratch.push_back(line_vertex(overlay.path[i], Palette::kActive));
    }
    active_vertices = count_of(line_scratch.size() - before);
    gl().glBindVertexArray(overlay_lines.vao);
    upload(overlay_lines.vbo, line_scratch, GL_STREAM_DRAW);

    instance_scratch.clear();
    const auto r = static_cast<float>(milestone_radius);
    for (std::size_t i = 0; i < m; ++i) {
      if (!shown.milestone_shown[i]) continue;
      const Vec3& p = overlay.milestones[i];
      instance_scratch.insert(
          instance_scratch.end(),
          {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), r});
    }
    gl().glBindVertexArray(milestones.vao);
    gl().glBindBuffer(GL_ARRAY_BUFFER, milestones.vbo);
    gl().glBufferData(GL_ARRAY_BUFFER,
                      static_cast<GLsizeiptr>(instance_scratch.size() * sizeof(float)),
                      instance_scratch.empty() ? nullptr : instance_scratch.data(), GL_STREAM_DRAW);
    milestones.vertex_count = count_of(instance_scratch.size() / 4);
  }

  void draw_lit(const Mesh& mesh) const {
    if (mesh.vertex_count == 0) return;
    gl().glBindVertexArray(mesh.vao);
    gl().glVertexAttrib4f(3, 0.0F, 0.0F, 0.0F, 1.0F);  // offset 0, scale 1
    gl().glDrawArrays(GL_TRIANGLES, 0, mesh.vertex_count);
  }

  void draw_lines(const Mesh& mesh, GLint first, GLsizei count, float width) const {
    if (count == 0) return;
    gl().glBindVertexArray(mesh.vao);
    gl().glLineWidth(std::min(width, max_line_width));
    gl().glDrawArrays(GL_LINES, first, count);
  }

  // The mean of the body's nodes: a centroid for framing (the masses do not matter for a view).
  static std::optional<Vec3> mean_position(std::span<const Vec3> positions) {
    if (positions.empty()) return std::nullopt;
    Vec3 sum;
    for (const Vec3& p : positions) sum = sum + p;
    const Vec3 mean = sum / static_cast<double>(positions.size());
    if (!std::isfinite(mean.x) || !std::isfinite(mean.y) || !std::isfinite(mean.z))
      return std::nullopt;
    return mean;
  }

  void follow_body(const BodyView& view) {
    const std::optional<Vec3> centre = mean_position(view.positions);
    if (!follow || !centre) return;
    if (!follow_origin) {
      follow_origin = centre;
      follow_base = camera;
    }
    const Vec3 shift = *centre - *follow_origin;
    camera.position = follow_base.position + shift;
    camera.target = follow_base.target + shift;
    Aabb box = scene_box;
    box.min = {std::min(box.min.x, camera.position.x), std::min(box.min.y, camera.position.y),
               std::min(box.min.z, camera.position.z)};
    box.max = {std::max(box.max.x, camera.position.x), std::max(box.max.y, camera.position.y),
               std::max(box.max.z, camera.position.z)};
    fit_clip_planes(camera, box);
  }

  // The options' camera (checked) or the scene's: one that cannot show anything is an error
  // here, never a blank picture. Empty when it is set.
  std::vector<Diagnostic> place_camera(const Scene& scene, double aspect) {
    if (options.camera) {
      if (std::optional<std::string> problem = camera_problem(*options.camera)) {
        return {make_error(SourceLocation{scene.source_path, 0, 0}, "render.camera", *problem)};
      }
      camera = *options.camera;
      return {};
    }
    Result<Camera> scene_camera = checked_scene_camera(scene, aspect);
    if (!scene_camera.ok()) return scene_camera.diagnostics();
    camera = scene_camera.value();
    follow = scene.render.camera.follow;
    return {};
  }

  // The lit and line programs and their uniforms; empty when both link.
  std::vector<Diagnostic> link_lit_and_line() {
    Result<GLuint> lit = link_program(kLitVertexShader, kLitFragmentShader, "lit");
    if (!lit.ok()) return lit.diagnostics();
    lit_program = lit.value();
    Result<GLuint> line = link_program(kLineVertexShader, kLineFragmentShader, "line");
    if (!line.ok()) return line.diagnostics();
    line_program = line.value();
    lit_view = gl().glGetUniformLocation(lit_program, "u_view");
    lit_projection = gl().glGetUniformLocation(lit_program, "u_projection");
    lit_key = gl().glGetUniformLocation(lit_program, "u_key");
    lit_fill = gl().glGetUniformLocation(lit_program, "u_fill");
    lit_alpha = gl().glGetUniformLocation(lit_program, "u_alpha");
    line_view = gl().glGetUniformLocation(line_program, "u_view");
    line_projection = gl().glGetUniformLocation(line_program, "u_projection");
    return {};
  }

  // The scene's static and moving geometry, and the (empty) body and overlay buffers.
  void upload_scene(const Scene& scene) {
    const detail::StaticScene geometry = detail::build_static_scene(scene);
    planes = make_lit_mesh(geometry.plane_triangles, GL_STATIC_DRAW);
    solids = make_lit_mesh(geometry.solid_triangles, GL_STATIC_DRAW);
    for (const Obstacle& o : scene.obstacles)
      if (o.motion.moving()) moving.push_back(o);
    detail::build_moving_triangles(moving, 0.0, mover_vertices);
    movers = make_lit_mesh(mover_vertices, GL_STREAM_DRAW);
    grid = make_line_mesh(geometry.grid_lines, GL_STATIC_DRAW);
    bounds = make_line_mesh(geometry.bounds_lines, GL_STATIC_DRAW);
    body = make_body_mesh();
    overlay_lines = make_line_mesh({}, GL_STREAM_DRAW);
  }

  // The milestones' sprite program and their point buffer; empty when it links.
  std::vector<Diagnostic> link_sprites() {
    Result<GLuint> sprite = link_program(kSpriteVertexShader, kSpriteFragmentShader, "sprite");
    if (!sprite.ok()) return sprite.diagnostics();
    sprite_program = sprite.value();
    sprite_view = gl().glGetUniformLocation(sprite_program, "u_view");
    sprite_projection = gl().glGetUniformLocation(sprite_program, "u_projection");
    sprite_half_height = gl().glGetUniformLocation(sprite_program, "u_half_height");
    sprite_colour = gl().glGetUniformLocation(sprite_program, "u_colour");
    sprite_key = gl().glGetUniformLocation(sprite_program, "u_key");
    sprite_fill = gl().glGetUniformLocation(sprite_program, "u_fill");
    Mesh& points = milestones;
    gl().glGenVertexArrays(1, &points.vao);
    gl().glGenBuffers(1, &points.vbo);
    gl().glBindVertexArray(points.vao);
    gl().glBindBuffer(GL_ARRAY_BUFFER, points.vbo);
    gl().glEnableVertexAttribArray(0);
    gl().glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
    return {};
  }

  // The active milestone's sphere: position = normal on the unit sphere; offset and scale come in
  // through the constant attribute 3.
  void make_active_sphere() {
    const detail::UnitSphere unit = detail::make_unit_sphere(8, 12);
    Mesh& ms = sphere;
    gl().glGenVertexArrays(1, &ms.vao);
    gl().glGenBuffers(1, &ms.vbo);
    gl().glGenBuffers(1, &ms.ebo);
    gl().glBindVertexArray(ms.vao);
    gl().glBindBuffer(GL_ARRAY_BUFFER, ms.vbo);
    gl().glBufferData(GL_ARRAY_BUFFER,
                      static_cast<GLsizeiptr>(unit.positions.size() * sizeof(float)),
                      unit.positions.data(), GL_STATIC_DRAW);
    gl().glEnableVertexAttribArray(0);
    gl().glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    gl().glEnableVertexAttribArray(1);
    gl().glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    gl().glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ms.ebo);
    gl().glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                      static_cast<GLsizeiptr>(unit.indices.size() * sizeof(std::uint32_t)),
                      unit.indices.data(), GL_STATIC_DRAW);
    ms.index_count = count_of(unit.indices.size());
    gl().glBindVertexArray(0);
  }

  void clear_frame() const {
    const Rgb& bg = options.background;
    gl().glViewport(0, 0, context->width(), context->height());
    gl().glClearColor(bg.r, bg.g, bg.b, 1.0F);
    gl().glClearDepth(1.0);
    gl().glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl().glEnable(GL_DEPTH_TEST);
    gl().glDepthFunc(GL_LEQUAL);
  }

  // Planes, the opaque obstacles, the body and the overlay's active milestone (when `overlay`).
  void draw_surfaces(const RoadmapOverlay* overlay) const {
    gl().glUseProgram(lit_program);
    set_matrices(lit_view, lit_projection);
    gl().glUniform3fv(lit_key, 1, kKeyLight);
    gl().glUniform3fv(lit_fill, 1, kFillLight);
    gl().glUniform1f(lit_alpha, 1.0F);
    // Planes are pushed back a little so the grid lines on them win the depth test.
    gl().glEnable(GL_POLYGON_OFFSET_FILL);
    gl().glPolygonOffset(1.0F, 1.0F);
    draw_lit(planes);
    gl().glDisable(GL_POLYGON_OFFSET_FILL);
    if (!options.translucent_obstacles) {
      draw_lit(solids);
      draw_lit(movers);
    }
    draw_indexed(body);
    // Soft obstacles are bodies too (strain-coloured, lit from both sides: a sheet reads the same
    // from either face), never translucent: they are what the robot pushes through.
    for (const Mesh& m : soft_meshes) draw_indexed(m);
    if (overlay != nullptr && overlay->active) {
      // The active milestone: a real sphere, twice a milestone's size, yellow.
      gl().glBindVertexArray(sphere.vao);
      const Vec3& a = *overlay->active;
      gl().glVertexAttrib4f(3, static_cast<float>(a.x), static_cast<float>(a.y),
                            static_cast<float>(a.z), static_cast<float>(2.0 * milestone_radius));
      gl().glVertexAttrib3f(2, Palette::kActive.r, Palette::kActive.g, Palette::kActive.b);
      gl().glDrawElements(GL_TRIANGLES, sphere.index_count, GL_UNSIGNED_INT, nullptr);
    }
  }

  void draw_milestone_sprites() const {
    gl().glUseProgram(sprite_program);
    set_matrices(sprite_view, sprite_projection);
    gl().glUniform1f(sprite_half_height, 0.5F * static_cast<float>(context->height()));
    gl().glUniform3f(sprite_colour, Palette::kMilestone.r, Palette::kMilestone.g,
                     Palette::kMilestone.b);
    gl().glUniform3fv(sprite_key, 1, kKeyLight);
    gl().glUniform3fv(sprite_fill, 1, kFillLight);
    gl().glEnable(GL_PROGRAM_POINT_SIZE);
    gl().glBindVertexArray(milestones.vao);
    gl().glDrawArrays(GL_POINTS, 0, milestones.vertex_count);
    gl().glDisable(GL_PROGRAM_POINT_SIZE);
  }

  // Grid, bounds and (with the overlay) the roadmap's links, the path and the active segment.
  void draw_line_layers(bool with_overlay) const {
    gl().glUseProgram(line_program);
    set_matrices(line_view, line_projection);
    gl().glEnable(GL_BLEND);
    // Blend colour only: the picture stays opaque (alpha 255) wherever faint lines cross it.
    gl().glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    if (options.draw_grid) draw_lines(grid, 0, grid.vertex_count, 1.0F);
    if (options.draw_bounds) draw_lines(bounds, 0, bounds.vertex_count, 1.0F);
    if (with_overlay) {
      draw_lines(overlay_lines, 0, link_vertices, 1.0F);
      draw_lines(overlay_lines, link_vertices, removed_vertices, 2.0F);
      // The path stays visible through the body and obstacles it passes behind.
      gl().glDisable(GL_DEPTH_TEST);
      draw_lines(overlay_lines, link_vertices + removed_vertices, path_vertices, 3.0F);
      draw_lines(overlay_lines, link_vertices + removed_vertices + path_vertices, active_vertices,
                 5.0F);
      gl().glEnable(GL_DEPTH_TEST);
    }
    gl().glDisable(GL_BLEND);
  }

  // Last, blended and without writing depth: the body, milestones and lines behind a wall show
  // through it, and the wall still reads as a wall.
  void draw_translucent_obstacles() const {
    gl().glUseProgram(lit_program);
    set_matrices(lit_view, lit_projection);
    gl().glEnable(GL_BLEND);
    gl().glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    gl().glDepthMask(GL_FALSE);
    gl().glUniform1f(lit_alpha, kTranslucentAlpha);
    draw_lit(solids);
    draw_lit(movers);
    gl().glUniform1f(lit_alpha, 1.0F);
    gl().glDepthMask(GL_TRUE);
    gl().glDisable(GL_BLEND);
  }

  void draw(const BodyView& view, const RoadmapOverlay* overlay) {
    follow_body(view);
    clear_frame();
    upload_body(view);
    const bool with_overlay = overlay != nullptr && options.draw_overlay;
    if (with_overlay) upload_overlay(*overlay);
    draw_surfaces(with_overlay ? overlay : nullptr);
    if (with_overlay && milestones.vertex_count > 0) draw_milestone_sprites();
    draw_line_layers(with_overlay);
    if (options.translucent_obstacles) draw_translucent_obstacles();
    gl().glBindVertexArray(0);
  }
};

Result<Renderer> Renderer::create(GlContext& context, const Scene& scene, RenderOptions options) {
  auto impl = std::make_unique<Impl>();
  impl->context = &context;
  impl->options = options;
  const double aspect = static_cast<double>(context.width()) / context.height();
  if (std::vector<Diagnostic> problems = impl->place_camera(scene, aspect); !problems.empty())
    return Result<Renderer>::failure(std::move(problems));
  impl->strain_limit = strain_limit_of(scene);
  impl->scene_box = scene.world.bounds;
  const double diagonal = norm(scene.world.bounds.max - scene.world.bounds.min);
  impl->milestone_radius =
      options.milestone_radius > 0.0 ? options.milestone_radius : 0.008 * diagonal;
  impl->overlay_radius = options.overlay_radius == 0.0 ? 0.06 * diagonal : options.overlay_radius;
  if (std::vector<Diagnostic> problems = impl->link_lit_and_line(); !problems.empty())
    return Result<Renderer>::failure(std::move(problems));

  GLfloat widths[2] = {1.0F, 1.0F};
  gl().glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, widths);
  impl->max_line_width = std::max(widths[1], 1.0F);
  impl->upload_scene(scene);
  if (std::vector<Diagnostic> problems = impl->link_sprites(); !problems.empty())
    return Result<Renderer>::failure(std::move(problems));
  impl->make_active_sphere();

  const GLenum error = gl().glGetError();
  if (error != GL_NO_ERROR) {
    return gl_error("GL error 0x" + [error] {
      char hex[16];
      std::snprintf(hex, sizeof hex, "%04X", error);
      return std::string(hex);
    }() + " while uploading the scene");
  }
  return Renderer(std::move(impl));
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

void Renderer::render_into(const BodyView& body, const RoadmapOverlay* overlay, Image& out) {
  impl_->draw(body, overlay);
  const std::span<const std::uint8_t> pixels = impl_->context->finish();
  out.width = impl_->context->width();
  out.height = impl_->context->height();
  out.rgba.assign(pixels.begin(), pixels.end());
}

Image Renderer::render(const BodyView& body, const RoadmapOverlay* overlay) {
  Image image;
  render_into(body, overlay, image);
  return image;
}

void Renderer::set_soft_obstacles(std::span<const BodyView> bodies) {
  impl_->upload_soft_obstacles(bodies);
}

void Renderer::set_time(double time) {
  if (impl_->moving.empty()) return;
  detail::build_moving_triangles(impl_->moving, time, impl_->mover_vertices);
  upload(impl_->movers.vbo, impl_->mover_vertices, GL_STREAM_DRAW);
  impl_->movers.vertex_count = count_of(impl_->mover_vertices.size());
}

const Camera& Renderer::camera() const { return impl_->camera; }
void Renderer::set_camera(const Camera& camera) { impl_->camera = camera; }
int Renderer::width() const { return impl_->context->width(); }
int Renderer::height() const { return impl_->context->height(); }
double Renderer::strain_limit() const { return impl_->strain_limit; }

}  // namespace softplan::render
