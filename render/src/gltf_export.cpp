// The run as GLB (gltf_export.hpp), built with tinygltf.

#include "softplan/render/gltf_export.hpp"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "scene_geometry.hpp"

namespace softplan::render {
namespace {

// Appends raw bytes to the one buffer as a buffer view (4-byte aligned) and an accessor over it;
// returns the accessor's index.
class GltfBuilder {
 public:
  explicit GltfBuilder(tinygltf::Model& model) : model_(model) { model_.buffers.emplace_back(); }

  int accessor(const void* data, std::size_t bytes, std::size_t count, int type, int component,
               int target, bool normalized = false) {
    std::vector<unsigned char>& buffer = model_.buffers[0].data;
    while (buffer.size() % 4 != 0) buffer.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = bytes;
    if (target != 0) view.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buffer.insert(buffer.end(), p, p + bytes);
    model_.bufferViews.push_back(view);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(model_.bufferViews.size() - 1);
    a.byteOffset = 0;
    a.componentType = component;
    a.count = count;
    a.type = type;
    a.normalized = normalized;
    model_.accessors.push_back(a);
    return static_cast<int>(model_.accessors.size() - 1);
  }

  int vec3(const std::vector<float>& xyz, int target, bool with_bounds) {
    const int index = accessor(xyz.data(), xyz.size() * sizeof(float), xyz.size() / 3,
                               TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, target);
    if (with_bounds && !xyz.empty()) {  // POSITION accessors must carry min and max
      std::vector<double> lo(3, 1e300);
      std::vector<double> hi(3, -1e300);
      for (std::size_t i = 0; i < xyz.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], double{xyz[i]});
        hi[i % 3] = std::max(hi[i % 3], double{xyz[i]});
      }
      model_.accessors[static_cast<std::size_t>(index)].minValues = lo;
      model_.accessors[static_cast<std::size_t>(index)].maxValues = hi;
    }
    return index;
  }

  // RGB as VEC4 unsigned bytes (alpha 255): glTF wants every vertex attribute element on a
  // 4-byte boundary, which packed 3-byte colours are not.
  int colours(const std::vector<std::uint8_t>& rgb) {
    std::vector<std::uint8_t> rgba;
    rgba.reserve(rgb.size() / 3 * 4);
    for (std::size_t i = 0; i + 2 < rgb.size(); i += 3)
      rgba.insert(rgba.end(), {rgb[i], rgb[i + 1], rgb[i + 2], 255});
    return accessor(rgba.data(), rgba.size(), rgba.size() / 4, TINYGLTF_TYPE_VEC4,
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TARGET_ARRAY_BUFFER, true);
  }

  int scalars(const std::vector<float>& values) {
    const int index = accessor(values.data(), values.size() * sizeof(float), values.size(),
                               TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_FLOAT, 0);
    if (!values.empty()) {
      model_.accessors[static_cast<std::size_t>(index)].minValues = {
          double{*std::min_element(values.begin(), values.end())}};
      model_.accessors[static_cast<std::size_t>(index)].maxValues = {
          double{*std::max_element(values.begin(), values.end())}};
    }
    return index;
  }

  int node(tinygltf::Node n) {
    model_.nodes.push_back(std::move(n));
    const int index = static_cast<int>(model_.nodes.size() - 1);
    model_.scenes[0].nodes.push_back(index);
    return index;
  }

  // One matte, two-sided material for the lit meshes: their colour is per vertex (COLOR_0), and
  // glTF's default metallic factor of 1 would render them black without an environment map.
  int matte() {
    if (matte_ < 0) {
      tinygltf::Material m;
      m.name = "matte";
      m.pbrMetallicRoughness.baseColorFactor = {1.0, 1.0, 1.0, 1.0};
      m.pbrMetallicRoughness.metallicFactor = 0.0;
      m.pbrMetallicRoughness.roughnessFactor = 0.75;
      m.doubleSided = true;
      model_.materials.push_back(m);
      matte_ = static_cast<int>(model_.materials.size() - 1);
    }
    return matte_;
  }

  int mesh(tinygltf::Mesh m) {
    model_.meshes.push_back(std::move(m));
    return static_cast<int>(model_.meshes.size() - 1);
  }

 private:
  tinygltf::Model& model_;
  int matte_ = -1;
};

std::vector<std::uint8_t> strain_colours(std::span<const double> strain, std::size_t count,
                                         double limit) {
  std::vector<std::uint8_t> rgb(count * 3);
  for (std::size_t i = 0; i < count; ++i) {
    const Rgb c = strain_colour(i < strain.size() ? strain[i] : 0.0, limit);
    rgb[3 * i] = static_cast<std::uint8_t>(std::lround(255.0F * c.r));
    rgb[3 * i + 1] = static_cast<std::uint8_t>(std::lround(255.0F * c.g));
    rgb[3 * i + 2] = static_cast<std::uint8_t>(std::lround(255.0F * c.b));
  }
  return rgb;
}

std::vector<float> flat(std::span<const Vec3> points) {
  std::vector<float> out;
  out.reserve(points.size() * 3);
  for (const Vec3& p : points)
    out.insert(out.end(),
               {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
  return out;
}

// Area-weighted vertex normals of the first frame (as the renderer shades the body).
std::vector<float> body_normals(std::span<const Vec3> x, std::span<const Face> faces) {
  std::vector<Vec3> n(x.size());
  for (const Face& f : faces) {
    if (f[0] < 0 || f[1] < 0 || f[2] < 0 || static_cast<std::size_t>(f[0]) >= x.size() ||
        static_cast<std::size_t>(f[1]) >= x.size() || static_cast<std::size_t>(f[2]) >= x.size())
      continue;
    const Vec3 w = cross(x[f[1]] - x[f[0]], x[f[2]] - x[f[0]]);
    for (const int v : f) n[static_cast<std::size_t>(v)] = n[static_cast<std::size_t>(v)] + w;
  }
  for (Vec3& v : n) {
    const double len = norm(v);
    v = len > 0.0 ? v / len : Vec3{0, 1, 0};
  }
  return flat(n);
}

// What add_animated_body needs of one body: its name, faces, node count and, per frame, its
// positions and strains.
struct AnimatedBody {
  std::string name;
  std::span<const Face> faces;
  std::size_t node_count = 0;
  std::function<const std::vector<Vec3>&(const LoggedFrame&)> positions;
  std::function<const std::vector<double>&(const LoggedFrame&)> strain;
};

// A body as a mesh and node of that name: the first frame's shape, one morph target per frame, the
// strain colours of each frame in the mesh's extras, and a STEP weights channel in the "run"
// animation (made by the first body).
void add_animated_body(GltfBuilder& b, tinygltf::Model& model, const AnimatedBody& body,
                       std::span<const LoggedFrame> frames, double limit, int& times_id) {
  const LoggedFrame& first = frames.front();
  const std::vector<Vec3>& x0 = body.positions(first);
  const std::size_t n = body.node_count;
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = b.vec3(flat(x0), TINYGLTF_TARGET_ARRAY_BUFFER, true);
  prim.attributes["NORMAL"] =
      b.vec3(body_normals(x0, body.faces), TINYGLTF_TARGET_ARRAY_BUFFER, false);
  prim.attributes["COLOR_0"] = b.colours(strain_colours(body.strain(first), n, limit));
  prim.material = b.matte();
  std::vector<std::uint32_t> indices;
  for (const Face& f : body.faces)
    for (const int v : f) indices.push_back(static_cast<std::uint32_t>(v));
  prim.indices =
      b.accessor(indices.data(), indices.size() * 4, indices.size(), TINYGLTF_TYPE_SCALAR,
                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  tinygltf::Value::Array colour_ids;
  std::vector<float> times;
  for (const LoggedFrame& frame : frames) {
    const std::vector<Vec3>& x = body.positions(frame);
    std::vector<Vec3> d(n);
    for (std::size_t i = 0; i < n; ++i) d[i] = x[i] - x0[i];
    prim.targets.push_back({{"POSITION", b.vec3(flat(d), TINYGLTF_TARGET_ARRAY_BUFFER, true)}});
    colour_ids.emplace_back(b.colours(strain_colours(body.strain(frame), n, limit)));
    times.push_back(static_cast<float>(frame.time));
  }
  tinygltf::Mesh mesh;
  mesh.name = body.name;
  mesh.primitives.push_back(prim);
  mesh.weights.assign(frames.size(), 0.0);
  mesh.weights[0] = 1.0;
  if (times_id < 0) times_id = b.scalars(times);
  tinygltf::Value::Object extras;
  extras["softplan_frame_colors"] = tinygltf::Value(colour_ids);
  extras["softplan_frame_times"] = tinygltf::Value(times_id);
  mesh.extras = tinygltf::Value(extras);
  tinygltf::Node node;
  node.name = body.name;
  node.mesh = b.mesh(mesh);
  const int index = b.node(node);
  // The weights animation: at frame k's time, weight 1 on target k and 0 elsewhere.
  std::vector<float> weights(frames.size() * frames.size(), 0.0F);
  for (std::size_t k = 0; k < frames.size(); ++k) weights[k * frames.size() + k] = 1.0F;
  tinygltf::AnimationSampler sampler;
  sampler.input = times_id;
  sampler.output = b.accessor(weights.data(), weights.size() * 4, weights.size(),
                              TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_FLOAT, 0);
  sampler.interpolation = "STEP";
  if (model.animations.empty()) {
    model.animations.emplace_back();
    model.animations.back().name = "run";
  }
  tinygltf::Animation& animation = model.animations.front();
  animation.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = static_cast<int>(animation.samplers.size() - 1);
  channel.target_node = index;
  channel.target_path = "weights";
  animation.channels.push_back(channel);
}

void add_body(GltfBuilder& b, tinygltf::Model& model, const FrameLogHeader& header,
              std::span<const LoggedFrame> frames, double limit) {
  int times_id = -1;
  AnimatedBody robot;
  robot.name = "body";
  robot.faces = header.faces;
  robot.node_count = header.node_count;
  robot.positions = [](const LoggedFrame& f) -> const std::vector<Vec3>& { return f.positions; };
  robot.strain = [](const LoggedFrame& f) -> const std::vector<double>& { return f.node_strain; };
  add_animated_body(b, model, robot, frames, limit, times_id);
  if (header.strain_measure == StrainMeasure::kPrincipal) {
    // A volumetric body: COLOR_0 is per vertex, each boundary node at the largest principal strain
    // of the elements its faces bound; the extras say so for the page and other readers.
    for (tinygltf::Mesh& mesh : model.meshes) {
      if (mesh.name != robot.name) continue;
      tinygltf::Value::Object extras = mesh.extras.Get<tinygltf::Value::Object>();
      extras["softplan_strain_measure"] =
          tinygltf::Value(std::string(strain_title(header.strain_measure)));
      mesh.extras = tinygltf::Value(extras);
    }
  }
  // Each soft obstacle its own animated mesh, on the body's colour map and limit.
  for (std::size_t k = 0; k < header.soft_obstacles.size(); ++k) {
    AnimatedBody obstacle;
    obstacle.name = soft_obstacle_node_name(header.soft_obstacles[k].name);
    obstacle.faces = header.soft_obstacles[k].faces;
    obstacle.node_count = header.soft_obstacles[k].node_count;
    obstacle.positions = [k](const LoggedFrame& f) -> const std::vector<Vec3>& {
      return f.soft_obstacles[k].positions;
    };
    obstacle.strain = [k](const LoggedFrame& f) -> const std::vector<double>& {
      return f.soft_obstacles[k].node_strain;
    };
    add_animated_body(b, model, obstacle, frames, limit, times_id);
  }
}

void add_lines(GltfBuilder& b, const std::string& name, const std::vector<Vec3>& points,
               const Rgb& colour) {
  if (points.empty()) return;
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_LINE;
  prim.attributes["POSITION"] = b.vec3(flat(points), TINYGLTF_TARGET_ARRAY_BUFFER, true);
  std::vector<std::uint8_t> rgb;
  for (std::size_t i = 0; i < points.size(); ++i)
    rgb.insert(rgb.end(), {static_cast<std::uint8_t>(255.0F * colour.r),
                           static_cast<std::uint8_t>(255.0F * colour.g),
                           static_cast<std::uint8_t>(255.0F * colour.b)});
  prim.attributes["COLOR_0"] = b.colours(rgb);
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(prim);
  tinygltf::Node node;
  node.name = name;
  node.mesh = b.mesh(mesh);
  b.node(node);
}

// A point glTF can hold: each coordinate finite as a float. A NaN or an infinity in an accessor
// makes the file invalid, and 1e300 is a finite double but an infinite float.
bool representable(double v) { return std::abs(v) <= double{std::numeric_limits<float>::max()}; }
bool representable(const Vec3& p) {
  return representable(p.x) && representable(p.y) && representable(p.z);
}

bool matches_soft_obstacles(const FrameLogHeader& header, const LoggedFrame& f) {
  if (f.soft_obstacles.size() != header.soft_obstacles.size()) return false;
  for (std::size_t k = 0; k < f.soft_obstacles.size(); ++k) {
    const std::size_t n = header.soft_obstacles[k].node_count;
    if (f.soft_obstacles[k].positions.size() != n || f.soft_obstacles[k].node_strain.size() != n)
      return false;
  }
  return true;
}

// The overlay as the GLB may draw it: links and path segments that touch a point glTF cannot
// hold are left out, counted (the overlay comes from a frame log, which a damaged run or a
// hand-edited file can fill with anything).
struct DrawableOverlay {
  RoadmapOverlay overlay;      // no link to a bad milestone; the good path points (selection)
  std::vector<Vec3> segments;  // the path as line pairs, both ends representable
  std::size_t bad_points = 0;  // milestones, path points and the active point
  std::size_t dropped_lines = 0;
};

std::vector<Edge> links_between(const std::vector<Edge>& links, const std::vector<bool>& good,
                                std::size_t& dropped) {
  std::vector<Edge> out;
  for (const Edge& e : links) {
    const bool known = e[0] >= 0 && e[1] >= 0 && static_cast<std::size_t>(e[0]) < good.size() &&
                       static_cast<std::size_t>(e[1]) < good.size();
    if (known && (!good[static_cast<std::size_t>(e[0])] || !good[static_cast<std::size_t>(e[1])])) {
      ++dropped;
      continue;
    }
    out.push_back(e);
  }
  return out;
}

DrawableOverlay drawable_overlay(const RoadmapOverlay& o) {
  DrawableOverlay d;
  d.overlay.milestones = o.milestones;  // indices stay; a bad one is never an end of a line
  std::vector<bool> good(o.milestones.size());
  for (std::size_t i = 0; i < good.size(); ++i) {
    good[i] = representable(o.milestones[i]);
    if (!good[i]) ++d.bad_points;
  }
  d.overlay.links = links_between(o.links, good, d.dropped_lines);
  d.overlay.removed_links = links_between(o.removed_links, good, d.dropped_lines);
  for (std::size_t i = 0; i < o.path.size(); ++i) {
    if (!representable(o.path[i])) {
      ++d.bad_points;
      continue;
    }
    d.overlay.path.push_back(o.path[i]);
    if (i == 0) continue;
    if (representable(o.path[i - 1])) {
      d.segments.push_back(o.path[i - 1]);
      d.segments.push_back(o.path[i]);
    }
  }
  for (std::size_t i = 1; i < o.path.size(); ++i)
    if (!representable(o.path[i - 1]) || !representable(o.path[i])) ++d.dropped_lines;
  if (o.active && !representable(*o.active)) {
    ++d.bad_points;
  } else {
    d.overlay.active = o.active;
  }
  return d;
}

std::vector<Vec3> edge_points(const RoadmapOverlay& o, const std::vector<Edge>& edges) {
  std::vector<Vec3> out;
  for (const Edge& e : edges) {
    if (e[0] < 0 || e[1] < 0 || static_cast<std::size_t>(e[0]) >= o.milestones.size() ||
        static_cast<std::size_t>(e[1]) >= o.milestones.size())
      continue;
    out.push_back(o.milestones[static_cast<std::size_t>(e[0])]);
    out.push_back(o.milestones[static_cast<std::size_t>(e[1])]);
  }
  return out;
}

// Lit, vertex-coloured triangles (as the renderer draws obstacles) as one glTF primitive.
tinygltf::Primitive lit_primitive(GltfBuilder& b, const std::vector<detail::LitVertex>& triangles) {
  std::vector<float> xyz;
  std::vector<float> normals;
  std::vector<std::uint8_t> rgb;
  for (const detail::LitVertex& v : triangles) {
    xyz.insert(xyz.end(), v.position, v.position + 3);
    normals.insert(normals.end(), v.normal, v.normal + 3);
    for (const float c : v.colour)
      rgb.push_back(static_cast<std::uint8_t>(std::lround(255.0F * std::clamp(c, 0.0F, 1.0F))));
  }
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = b.vec3(xyz, TINYGLTF_TARGET_ARRAY_BUFFER, true);
  prim.attributes["NORMAL"] = b.vec3(normals, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  prim.attributes["COLOR_0"] = b.colours(rgb);
  prim.material = b.matte();
  return prim;
}

void add_obstacles(GltfBuilder& b, const Scene& scene) {
  const detail::StaticScene geometry = detail::build_static_scene(scene);
  std::vector<detail::LitVertex> triangles = geometry.plane_triangles;
  triangles.insert(triangles.end(), geometry.solid_triangles.begin(),
                   geometry.solid_triangles.end());
  if (!triangles.empty()) {
    tinygltf::Mesh mesh;
    mesh.name = "obstacles";
    mesh.primitives.push_back(lit_primitive(b, triangles));
    tinygltf::Node node;
    node.name = "obstacles";
    node.mesh = b.mesh(mesh);
    b.node(node);
  }
  std::vector<Vec3> bounds;
  for (const detail::LineVertex& v : geometry.bounds_lines)
    bounds.push_back({v.position[0], v.position[1], v.position[2]});
  add_lines(b, "bounds", bounds, Rgb{0.55F, 0.55F, 0.58F});
}

// Each moving obstacle: a node "obstacles" with its triangles where it is at the first frame and a
// translation per frame (relative to that) — a STEP translation channel of the "run" animation
// for glTF viewers, and the same values as an accessor in the node's extras
// (softplan_frame_translations) for the replay page, which steps frames itself.
void add_moving_obstacles(GltfBuilder& b, tinygltf::Model& model, const Scene& scene,
                          std::span<const LoggedFrame> frames) {
  std::vector<float> times;
  std::vector<double> world;
  for (const LoggedFrame& f : frames) {
    times.push_back(static_cast<float>(f.time));
    const bool has_world = f.status && f.status->world_time >= 0.0 &&
                           representable(f.status->world_time);  // a damaged log: the run clock
    world.push_back(has_world ? f.status->world_time : f.time);
  }
  int times_id = -1;
  for (const Obstacle& o : scene.obstacles) {
    if (!o.motion.moving()) continue;
    std::vector<detail::LitVertex> tris;
    detail::build_moving_triangles(std::span<const Obstacle>(&o, 1), world.front(), tris);
    if (tris.empty()) continue;
    tinygltf::Mesh mesh;
    mesh.name = "moving obstacle " + o.name;
    mesh.primitives.push_back(lit_primitive(b, tris));
    std::vector<Vec3> moves;
    moves.reserve(world.size());
    const Vec3 first = motion_offset(o.motion, world.front());
    for (const double w : world) moves.push_back(motion_offset(o.motion, w) - first);
    const int moves_id = b.vec3(flat(moves), 0, false);
    tinygltf::Node node;
    node.name = "obstacles";
    node.mesh = b.mesh(mesh);
    tinygltf::Value::Object extras;
    extras["softplan_frame_translations"] = tinygltf::Value(moves_id);
    node.extras = tinygltf::Value(extras);
    const int index = b.node(node);
    if (times_id < 0) times_id = b.scalars(times);
    tinygltf::AnimationSampler sampler;
    sampler.input = times_id;
    sampler.output = moves_id;
    sampler.interpolation = "STEP";
    tinygltf::Animation& animation = model.animations.front();
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size() - 1);
    channel.target_node = index;
    channel.target_path = "translation";
    animation.channels.push_back(channel);
  }
}

// The camera node: glTF cameras look along their local −z with +y up.
void add_camera(GltfBuilder& b, tinygltf::Model& model, const Camera& camera, double aspect) {
  tinygltf::Camera c;
  c.type = "perspective";
  c.perspective.yfov = camera.fov_deg * 3.14159265358979323846 / 180.0;
  c.perspective.aspectRatio = aspect;
  c.perspective.znear = std::max(1e-4, camera.near_plane);
  c.perspective.zfar = camera.far_plane;
  model.cameras.push_back(c);
  const Vec3 forward = (camera.target - camera.position) / norm(camera.target - camera.position);
  Vec3 right = cross(forward, camera.up);
  if (norm(right) < 1e-9) right = cross(forward, Vec3{1, 0, 0});
  right = right / norm(right);
  const Vec3 up = cross(right, forward);
  const Vec3 back = -1.0 * forward;
  // Rotation matrix columns (right, up, back) -> quaternion (Shepperd's method).
  const double m00 = right.x, m11 = up.y, m22 = back.z;
  const double trace = m00 + m11 + m22;
  double qw = 1, qx = 0, qy = 0, qz = 0;
  if (trace > 0.0) {
    const double s = 0.5 / std::sqrt(trace + 1.0);
    qw = 0.25 / s;
    qx = (up.z - back.y) * s;
    qy = (back.x - right.z) * s;
    qz = (right.y - up.x) * s;
  } else if (m00 > m11 && m00 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m00 - m11 - m22);
    qw = (up.z - back.y) / s;
    qx = 0.25 * s;
    qy = (up.x + right.y) / s;
    qz = (back.x + right.z) / s;
  } else if (m11 > m22) {
    const double s = 2.0 * std::sqrt(1.0 + m11 - m00 - m22);
    qw = (back.x - right.z) / s;
    qx = (up.x + right.y) / s;
    qy = 0.25 * s;
    qz = (back.y + up.z) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + m22 - m00 - m11);
    qw = (right.y - up.x) / s;
    qx = (back.x + right.z) / s;
    qy = (back.y + up.z) / s;
    qz = 0.25 * s;
  }
  tinygltf::Node node;
  node.name = "camera";
  node.camera = static_cast<int>(model.cameras.size() - 1);
  node.translation = {camera.position.x, camera.position.y, camera.position.z};
  node.rotation = {qx, qy, qz, qw};
  tinygltf::Value::Object extras;
  extras["target"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(camera.target.x),
                                                            tinygltf::Value(camera.target.y),
                                                            tinygltf::Value(camera.target.z)});
  node.extras = tinygltf::Value(extras);
  b.node(node);
}

}  // namespace

std::string soft_obstacle_node_name(const std::string& name) { return "soft obstacle " + name; }

std::vector<std::size_t> sample_frames(std::size_t total, std::size_t count) {
  std::vector<std::size_t> out;
  if (total == 0 || count == 0) return out;
  if (total <= count) {
    for (std::size_t i = 0; i < total; ++i) out.push_back(i);
    return out;
  }
  for (std::size_t k = 0; k < count; ++k)
    out.push_back(count == 1 ? 0 : (k * (total - 1) + (count - 1) / 2) / (count - 1));
  return out;
}

Result<std::vector<std::uint8_t>> export_run_glb(const Scene& scene, const FrameLogHeader& header,
                                                 std::span<const LoggedFrame> frames,
                                                 const RoadmapOverlay* overlay,
                                                 const Camera& camera, double aspect) {
  const SourceLocation where{header.scene_path, 0, 0};
  if (frames.empty()) return make_error(where, "", "the run has no frames to export");
  for (const LoggedFrame& f : frames) {
    if (f.positions.size() != header.node_count || f.node_strain.size() != header.node_count)
      return make_error(where, "", "a frame does not match the body's node count");
    if (!matches_soft_obstacles(header, f))
      return make_error(where, "", "a frame does not match the soft obstacles' node counts");
    const auto finite_points = [](const std::vector<Vec3>& x) {
      return std::all_of(x.begin(), x.end(), [](const Vec3& p) { return representable(p); });
    };
    const bool finite =
        finite_points(f.positions) &&
        std::all_of(f.soft_obstacles.begin(), f.soft_obstacles.end(),
                    [&](const LoggedBodyState& s) { return finite_points(s.positions); });
    if (!finite || !representable(f.time))
      return make_error(where, "",
                        "the frame at t = " + std::to_string(f.time) +
                            " s has positions that are not finite or beyond float range (a run "
                            "that went unstable); glTF cannot hold them");
  }
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "softplan";
  model.scenes.emplace_back();
  model.defaultScene = 0;
  GltfBuilder b(model);
  add_body(b, model, header, frames, header.strain_limit > 0.0 ? header.strain_limit : 0.5);
  add_obstacles(b, scene);
  add_moving_obstacles(b, model, scene, frames);
  std::vector<Diagnostic> notices;
  if (overlay != nullptr) {
    const DrawableOverlay drawable = drawable_overlay(*overlay);
    if (drawable.bad_points > 0)
      notices.push_back(
          make_notice(where, "overlay",
                      "the roadmap overlay holds " + std::to_string(drawable.bad_points) +
                          " points that are NaN, infinite or beyond float range; they and the " +
                          std::to_string(drawable.dropped_lines) +
                          " lines that touch them are left out of the GLB"));
    // The roadmap near the path, as the frames draw it (RenderOptions::overlay_radius).
    const double radius = 0.06 * norm(scene.world.bounds.max - scene.world.bounds.min);
    const RoadmapOverlay& o = drawable.overlay;
    const detail::OverlaySelection shown = detail::select_overlay(o, radius);
    add_lines(b, "roadmap", edge_points(o, shown.links), Palette::kLink);
    add_lines(b, "removed", edge_points(o, o.removed_links), Palette::kRemovedLink);
    add_lines(b, "path", drawable.segments, Palette::kPath);
  }
  add_camera(b, model, camera, aspect);
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    return make_error(where, "", "tinygltf could not write the GLB");
  const std::string bytes = out.str();
  return Result<std::vector<std::uint8_t>>(std::vector<std::uint8_t>(bytes.begin(), bytes.end()),
                                           std::move(notices));
}

}  // namespace softplan::render
