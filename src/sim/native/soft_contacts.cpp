#include "sim/native/soft_contacts.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "geometry/closest_point.hpp"

namespace softplan::native {
namespace {

// A projection this far outside a triangle, in barycentric weight, still counts as on it: a node
// over the edge between two triangles belongs to both.
constexpr double kOnTriangle = 1e-9;
// Passes stop once the largest correction of a pass is below this fraction of the margin.
constexpr double kSettled = 1e-3;

Aabb empty_box() { return {{1, 1, 1}, {-1, -1, -1}}; }

Aabb swept_box(const Vec3& a, const Vec3& b, double grow) {
  const Vec3 g{grow, grow, grow};
  return {component_min(a, b) - g, component_max(a, b) + g};
}

void grow_box(Aabb& box, const Aabb& other) {
  if (box.min.x > box.max.x) {
    box = other;
    return;
  }
  box.min = component_min(box.min, other.min);
  box.max = component_max(box.max, other.max);
}

bool contains(const Aabb& outer, const Aabb& inner) {
  return inner.min.x >= outer.min.x && inner.min.y >= outer.min.y && inner.min.z >= outer.min.z &&
         inner.max.x <= outer.max.x && inner.max.y <= outer.max.y && inner.max.z <= outer.max.z;
}

bool overlap(const Aabb& a, const Aabb& b) {
  return a.min.x <= b.max.x && a.max.x >= b.min.x && a.min.y <= b.max.y && a.max.y >= b.min.y &&
         a.min.z <= b.max.z && a.max.z >= b.min.z;
}

// Whether the weights lie on the triangle; clamps them onto it, summing to 1.
bool on_triangle(std::array<double, 3>& w) {
  for (const double x : w) {
    if (!(x >= -kOnTriangle)) return false;
  }
  double sum = 0.0;
  for (double& x : w) {
    x = std::max(x, 0.0);
    sum += x;
  }
  for (double& x : w) x /= sum;
  return true;
}

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c, bool& ok) {
  const Vec3 n = cross(b - a, c - a);
  const double length = norm(n);
  ok = length > 0.0;
  return ok ? n * (1.0 / length) : Vec3{};
}

double inverse_mass(const SoftBodyView& body, std::size_t node) {
  if (static_cast<std::int32_t>(node) == body.driven_node) return 0.0;
  return body.model->inverse_masses[node];
}

// Where on its triangle, and on which side, a node meets the triangle over the step.
struct Meeting {
  std::array<double, 3> weights{};
  Vec3 normal;  // the end triangle's unit normal, towards the side the node keeps
};

}  // namespace

bool is_closed_surface(const std::vector<Face>& faces) {
  std::vector<std::pair<std::int32_t, std::int32_t>> edges;
  edges.reserve(faces.size() * 3);
  for (const Face& f : faces) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = f[k];
      const std::int32_t b = f[(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t e = 0; e < edges.size();) {
    std::size_t end = e + 1;
    while (end < edges.size() && edges[end] == edges[e]) ++end;
    if (end - e != 2) return false;
    e = end;
  }
  return !faces.empty();
}

SoftContactStage::SoftContactStage(std::span<const SoftBodyModel* const> models, double margin)
    : margin_(margin), skin_(margin) {
  bodies_.resize(models.size());
  for (std::size_t b = 0; b < models.size(); ++b) {
    const SoftBodyModel& model = *models[b];
    Body& body = bodies_[b];
    body.bvh = TriangleBvh(model.rest_positions, model.faces);
    body.boxes.resize(model.faces.size());
    body.node_boxes.resize(model.node_count());
    body.fitted_boxes.resize(model.node_count());
    body.closed = is_closed_surface(model.faces);
    body.touched.assign(model.node_count(), 0);
  }
}

void SoftContactStage::sweep_bounds(const SoftBodyView& view, Body& body) const {
  body.bounds = empty_box();
  for (std::size_t i = 0; i < view.positions.size(); ++i) {
    body.node_boxes[i] = swept_box(view.start[i], view.positions[i], margin_);
    grow_box(body.bounds, body.node_boxes[i]);
  }
}

void SoftContactStage::refit(const SoftBodyView& view, Body& body) const {
  // The tree still holds while every node's swept box lies inside the box it was fitted to.
  if (body.fitted) {
    bool inside = true;
    for (std::size_t i = 0; i < body.node_boxes.size() && inside; ++i) {
      inside = contains(body.fitted_boxes[i], body.node_boxes[i]);
    }
    if (inside) return;
  }
  const Vec3 skin{skin_, skin_, skin_};
  for (std::size_t i = 0; i < body.node_boxes.size(); ++i) {
    body.fitted_boxes[i] = {body.node_boxes[i].min - skin, body.node_boxes[i].max + skin};
  }
  body.fitted = true;
  const std::vector<Face>& faces = view.model->faces;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Aabb& a = body.fitted_boxes[static_cast<std::size_t>(faces[f][0])];
    const Aabb& b = body.fitted_boxes[static_cast<std::size_t>(faces[f][1])];
    const Aabb& c = body.fitted_boxes[static_cast<std::size_t>(faces[f][2])];
    body.boxes[f] = {component_min(a.min, component_min(b.min, c.min)),
                     component_max(a.max, component_max(b.max, c.max))};
  }
  body.bvh.refit(body.boxes);
}

std::int32_t SoftContactStage::resolve(std::span<const SoftBodyView> bodies) {
  for (Body& body : bodies_) {
    std::fill(body.touched.begin(), body.touched.end(), 0);
    body.contacts = 0;
  }
  pairs_.clear();
  for (std::size_t b = 0; b < bodies.size(); ++b) sweep_bounds(bodies[b], bodies_[b]);
  // Only bodies near another one need their tree.
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    bool near = false;
    for (std::size_t a = 0; a < bodies.size() && !near; ++a) {
      near = a != b && overlap(bodies_[a].bounds, bodies_[b].bounds);
    }
    if (near) refit(bodies[b], bodies_[b]);
  }
  double largest = 0.0;
  for (std::size_t a = 0; a < bodies.size(); ++a) {
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      if (a != b && overlap(bodies_[a].bounds, bodies_[b].bounds)) detect(bodies, a, b, largest);
    }
  }
  // Corrections move other nodes and triangles: the pairs found are resolved again (Gauss–Seidel)
  // until they agree.
  for (int pass = 1; pass < kMaxPasses && largest > kSettled * margin_; ++pass) {
    largest = 0.0;
    for (const Pair& p : pairs_) {
      resolve_node(bodies[p.a], p.node, bodies[p.b], bodies_[p.b], p.triangle, largest);
    }
  }
  return static_cast<std::int32_t>(pairs_.size());
}

void SoftContactStage::detect(std::span<const SoftBodyView> bodies, std::size_t a, std::size_t b,
                              double& largest) {
  const SoftBodyView& va = bodies[a];
  Body& body_a = bodies_[a];
  Body& body_b = bodies_[b];
  for (std::size_t i = 0; i < va.positions.size(); ++i) {
    // The node's box from before any correction of this step: a corrected node has moved back
    // along its own path or by less than the margin.
    const Aabb& box = body_a.node_boxes[i];
    if (!overlap(box, body_b.bounds)) continue;
    const std::vector<Face>& faces = bodies[b].model->faces;
    body_b.bvh.for_each_candidate(box.min, box.max, [&](std::int32_t t) {
      // The tree's boxes carry a skin: the triangle's own swept box first, before any geometry.
      const Face& f = faces[static_cast<std::size_t>(t)];
      const Aabb& c0 = body_b.node_boxes[static_cast<std::size_t>(f[0])];
      const Aabb& c1 = body_b.node_boxes[static_cast<std::size_t>(f[1])];
      const Aabb& c2 = body_b.node_boxes[static_cast<std::size_t>(f[2])];
      const Aabb triangle{component_min(c0.min, component_min(c1.min, c2.min)),
                          component_max(c0.max, component_max(c1.max, c2.max))};
      if (!overlap(box, triangle)) return;
      if (!resolve_node(va, i, bodies[b], body_b, t, largest)) return;
      pairs_.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b),
                        static_cast<std::uint32_t>(i), t});
      if (body_a.touched[i] == 0) {
        body_a.touched[i] = 1;
        ++body_a.contacts;
      }
    });
  }
}

bool SoftContactStage::resolve_node(const SoftBodyView& a, std::size_t node, const SoftBodyView& b,
                                    Body& body_b, std::int32_t t, double& largest) {
  const Face& face = b.model->faces[static_cast<std::size_t>(t)];
  const std::array<std::size_t, 3> c{static_cast<std::size_t>(face[0]),
                                     static_cast<std::size_t>(face[1]),
                                     static_cast<std::size_t>(face[2])};
  const Vec3& p0 = a.start[node];
  Vec3& p1 = a.positions[node];
  bool ok0 = false;
  bool ok1 = false;
  const Vec3 n0 = unit_normal(b.start[c[0]], b.start[c[1]], b.start[c[2]], ok0);
  const Vec3 n1 = unit_normal(b.positions[c[0]], b.positions[c[1]], b.positions[c[2]], ok1);
  if (!ok0 || !ok1) return false;
  const double d0 = dot(p0 - b.start[c[0]], n0);
  const double d1 = dot(p1 - b.positions[c[0]], n1);
  // A closed body's outside is its normals' side; a sheet's, the side the node started on.
  const double side = body_b.closed || d0 >= 0.0 ? 1.0 : -1.0;
  const double s0 = side * d0;
  const double s1 = side * d1;
  // Deeper than the margin behind a closed body's triangle at the start: the node is beyond that
  // part of the surface (the far side of the body), not at it.
  if (s0 < -margin_ || !(s1 < margin_)) return false;
  Meeting m;
  m.normal = n1 * side;
  if (s1 >= 0.0 || s0 < 0.0) {
    // In front at the end (or already just behind at the start): the end projection.
    if (!plane_barycentric(p1, b.positions[c[0]], b.positions[c[1]], b.positions[c[2]], m.weights))
      return false;
  } else {
    // Crossed the plane: where, with the corners interpolated to the same moment.
    const double tau = s0 / (s0 - s1);
    const Vec3 p = p0 + (p1 - p0) * tau;
    std::array<Vec3, 3> corner;
    for (std::size_t k = 0; k < 3; ++k) {
      corner[k] = b.start[c[k]] + (b.positions[c[k]] - b.start[c[k]]) * tau;
    }
    if (!plane_barycentric(p, corner[0], corner[1], corner[2], m.weights)) return false;
  }
  if (!on_triangle(m.weights)) return false;
  const std::array<double, 3>& w = m.weights;
  const Vec3& n = m.normal;
  const double wp = inverse_mass(a, node);
  const std::array<double, 3> wk{inverse_mass(b, c[0]), inverse_mass(b, c[1]),
                                 inverse_mass(b, c[2])};
  const double big_w = wp + w[0] * w[0] * wk[0] + w[1] * w[1] * wk[1] + w[2] * w[2] * wk[2];
  if (!(big_w > 0.0)) return false;
  // Positions: the gap along n between the node and its point on the triangle, to the margin.
  const Vec3 q = b.positions[c[0]] * w[0] + b.positions[c[1]] * w[1] + b.positions[c[2]] * w[2];
  const double gap = dot(p1 - q, n);
  const double lambda = (margin_ - gap) / big_w;
  if (!(lambda > 0.0)) return false;
  p1 += n * (wp * lambda);
  for (std::size_t k = 0; k < 3; ++k) b.positions[c[k]] -= n * (w[k] * wk[k] * lambda);
  largest = std::max(largest, margin_ - gap);
  // Velocities: equal and opposite impulses on the node and the triangle's point.
  Vec3& vp = a.velocities[node];
  const Vec3 vq = b.velocities[c[0]] * w[0] + b.velocities[c[1]] * w[1] + b.velocities[c[2]] * w[2];
  const Vec3 relative = vp - vq;
  const double vn = dot(relative, n);
  if (vn < 0.0) {
    const double restitution = a.model->restitution * b.model->restitution;
    const double friction = a.model->friction * b.model->friction;
    const double normal_impulse = -(1.0 + restitution) * vn / big_w;
    const Vec3 tangential = relative - n * vn;
    const double vt = norm(tangential);
    Vec3 impulse = n * normal_impulse;
    if (vt > 0.0) {
      const double stop = vt / big_w;  // the impulse that ends the sliding
      impulse -= tangential * (std::min(stop, friction * normal_impulse) / vt);
    }
    vp += impulse * wp;
    for (std::size_t k = 0; k < 3; ++k) b.velocities[c[k]] -= impulse * (w[k] * wk[k]);
  }
  return true;
}

}  // namespace softplan::native
