#include "sim/native/contacts.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/closest_point.hpp"
#include "geometry/measures.hpp"

namespace softplan::native {
namespace {

// Velocity response at a contact with unit normal n (out of the obstacle): the approaching normal
// velocity is reversed times the restitution e, the tangential velocity loses up to μ·Δv_n
// (Coulomb: it stops entirely when |v_t| ≤ μ·Δv_n, static friction).
void respond(Vec3& v, const Vec3& n, double restitution, double friction) {
  const double vn = dot(v, n);
  if (vn >= 0.0) return;
  const Vec3 vt = v - n * vn;
  const double normal_change = -(1.0 + restitution) * vn;
  const double vt_norm = norm(vt);
  const double friction_change = friction * normal_change;
  const Vec3 new_vt = vt_norm <= friction_change ? Vec3{} : vt * (1.0 - friction_change / vt_norm);
  v = new_vt - n * (restitution * vn);
}

// The same against an obstacle moving at `u`: in its frame, then back.
void respond_relative(Vec3& v, const Vec3& n, double restitution, double friction, const Vec3& u) {
  Vec3 relative = v - u;
  respond(relative, n, restitution, friction);
  v = relative + u;
}

// Below this the body edge's end weights (w_a² + w_b², one end pinned) would turn a small
// correction into a jump of the free end.
constexpr double kMinEdgeWeight = 1e-4;

// How much wider than half a skin an empty candidate list's box is tried (see rebuild).
constexpr double kEmptyGrowth = 16.0;

bool boxes_overlap(const Vec3& lo, const Vec3& hi, const Aabb& box) {
  return lo.x <= box.max.x && hi.x >= box.min.x && lo.y <= box.max.y && hi.y >= box.min.y &&
         lo.z <= box.max.z && hi.z >= box.min.z;
}

}  // namespace

ContactResolver::ContactResolver(const ObstacleField& field, const SoftBodyModel& model,
                                 const ContactSettings& settings, const MovingObstacles* moving)
    : field_(&field),
      moving_(moving != nullptr && !moving->empty() ? moving : nullptr),
      model_(&model),
      settings_(settings) {
  hits_.reserve(16);
  const double skin =
      settings_.skin > 0.0 ? settings_.skin : std::max(4.0 * settings_.margin, 1e-3);
  half_skin_ = 0.5 * skin;
  node_lists_.assign(model.masses.size());
  spring_lists_.assign(model.springs.size());
  const std::vector<Face>& faces = field.mesh_faces();
  if (faces.empty()) return;
  mesh_bounds_ = bounding_box(field.mesh_vertices());
  // Unique undirected edges and each triangle's three edge indices.
  struct Entry {
    Edge edge;
    std::int32_t face;
    std::int32_t slot;
  };
  std::vector<Entry> entries;
  entries.reserve(faces.size() * 3);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = faces[f][k];
      const std::int32_t b = faces[f][(k + 1) % 3];
      entries.push_back({{std::min(a, b), std::max(a, b)}, static_cast<std::int32_t>(f), k});
    }
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& l, const Entry& r) { return l.edge < r.edge; });
  // Only feature edges take part: an edge between two coplanar faces (the diagonal of a
  // triangulated box face, the interior of a flat floor mesh) is no edge of the solid, and a body
  // edge near it is already handled by the vertex contacts against the faces. Slot -1 = none.
  const std::vector<Vec3>& v = field.mesh_vertices();
  auto normal_of = [&](std::int32_t f) {
    const Face& t = faces[f];
    return triangle_normal(v[t[0]], v[t[1]], v[t[2]]);
  };
  face_edges_.assign(faces.size(), {-1, -1, -1});
  for (std::size_t e = 0; e < entries.size();) {
    std::size_t end = e + 1;
    while (end < entries.size() && entries[end].edge == entries[e].edge) ++end;
    const bool flat = end - e == 2 &&
                      dot(normal_of(entries[e].face), normal_of(entries[e + 1].face)) > 1.0 - 1e-9;
    if (!flat) {
      obstacle_edges_.push_back(entries[e].edge);
      for (std::size_t k = e; k < end; ++k) {
        face_edges_[entries[k].face][entries[k].slot] =
            static_cast<std::int32_t>(obstacle_edges_.size() - 1);
      }
    }
    e = end;
  }
  edge_stamp_.assign(obstacle_edges_.size(), 0);
}

double ContactResolver::combined_friction(std::int32_t obstacle) const {
  const std::vector<Obstacle>& obstacles = field_->obstacles();
  const double obstacle_friction =
      obstacle >= 0 && static_cast<std::size_t>(obstacle) < obstacles.size()
          ? obstacles[obstacle].friction
          : 1.0;
  return model_->friction * obstacle_friction;
}

const ContactResolver::Candidates& ContactResolver::rebuild(ListSet& set, std::size_t k,
                                                            const Vec3& lo, const Vec3& hi,
                                                            bool triangles_only,
                                                            FieldCandidates& gathered) {
  const Vec3 grow{half_skin_, half_skin_, half_skin_};
  Aabb& box = set.boxes[k];
  box = {lo - grow, hi + grow};
  field_->gather(box.min, box.max, gathered);
  Candidates& c = set.candidates[k];
  const std::size_t analytic = triangles_only ? 0 : gathered.analytic.size();
  const std::size_t total = analytic + gathered.triangles.size();
  c.overflow = total > static_cast<std::size_t>(kCapacity);
  if (c.overflow || total == 0) {
    c.analytic = 0;
    c.total = 0;
    // Nothing within reach: most of a body far from every obstacle. An empty list stays valid
    // over any box the field has nothing in, so try one kEmptyGrowth times wider: a node that
    // swings by more than half a skin (a breathing ball's top) then keeps its list far longer.
    // Only where the wider box misses every triangle's bounds (the hierarchy's root rejects it
    // at once): near a mesh the wider gather would cost more than the rebuilds it saves.
    const Vec3 wide = grow * kEmptyGrowth;
    if (!c.overflow && !boxes_overlap(lo - wide, hi + wide, mesh_bounds_)) {
      field_->gather(lo - wide, hi + wide, gathered);
      if ((triangles_only || gathered.analytic.empty()) && gathered.triangles.empty()) {
        box = {lo - wide, hi + wide};
      }
    }
    return c;
  }
  std::copy_n(gathered.analytic.begin(), analytic, c.items);
  std::copy(gathered.triangles.begin(), gathered.triangles.end(), c.items + analytic);
  c.analytic = static_cast<std::int8_t>(analytic);
  c.total = static_cast<std::int8_t>(total);
  return c;
}

void ContactResolver::resolve_node(const Candidates& c, const Vec3& x0, Vec3& x, Vec3& v,
                                   Scratch& scratch) const {
  ContactCounts& counts = scratch.counts;
  std::vector<ObstacleHit>& hits = scratch.hits;
  const double margin = settings_.margin;
  const double restitution = model_->restitution;
  if (settings_.continuous) {
    const auto hit = c.overflow ? field_->sweep(x0, x)
                                : field_->sweep_among(x0, x, c.analytic_span(), c.triangle_span());
    if (hit) {
      // The field reports entries only, its normal facing the side the node came from.
      const Vec3& normal = hit->normal;
      const Vec3 motion = x - x0;
      if (dot(normal, motion) < 0.0) {
        x = x0 + motion * hit->t + normal * margin;
        respond(v, normal, restitution, combined_friction(hit->obstacle));
        ++counts.vertex_contacts;
      }
    }
  }
  hits.clear();
  if (c.overflow) {
    field_->contacts(x, margin, hits);
  } else {
    field_->contacts_among(x, margin, c.analytic_span(), c.triangle_span(), hits);
  }
  bool touched = false;
  for (const ObstacleHit& hit : hits) {
    if (!(hit.signed_distance < margin)) continue;
    x += hit.normal * (margin - hit.signed_distance);
    respond(v, hit.normal, restitution, combined_friction(hit.obstacle));
    touched = true;
  }
  if (!touched) return;
  ++counts.vertex_contacts;
  // Residual depth behind each contact's tangent plane after all projections (several
  // obstacles may push against each other).
  for (const ObstacleHit& hit : hits) {
    const double depth = -dot(x - hit.point, hit.normal);
    counts.max_penetration = std::max(counts.max_penetration, depth);
  }
}

void ContactResolver::resolve_moving(std::span<const Vec3> start_positions,
                                     std::span<Vec3> positions, std::span<Vec3> velocities,
                                     std::int32_t driven_node, double t0, double t1,
                                     ContactCounts& counts) {
  if (positions.empty()) return;
  const double margin = settings_.margin;
  const Vec3 reach{3.0 * margin, 3.0 * margin, 3.0 * margin};
  Vec3 lo = positions[0];
  Vec3 hi = positions[0];
  for (std::size_t i = 0; i < positions.size(); ++i) {
    lo = component_min(lo, component_min(positions[i], start_positions[i]));
    hi = component_max(hi, component_max(positions[i], start_positions[i]));
  }
  if (!moving_->may_reach(lo - reach, hi + reach, t0, t1)) return;
  const double restitution = model_->restitution;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (static_cast<std::int32_t>(i) == driven_node || is_pinned(i)) continue;
    Vec3& x = positions[i];
    Vec3& v = velocities[i];
    const Vec3& x0 = start_positions[i];
    if (!moving_->may_reach(component_min(x0, x) - reach, component_max(x0, x) + reach, t0, t1))
      continue;
    bool touched = false;
    if (settings_.continuous) {
      if (const std::optional<MovingSweepHit> hit = moving_->sweep(x0, t0, x, t1)) {
        x = hit->point + hit->normal * margin;
        respond_relative(v, hit->normal, restitution, combined_friction(hit->obstacle),
                         hit->velocity);
        touched = true;
      }
    }
    moving_hits_.clear();
    moving_->contacts(x, margin, t1, moving_hits_, t0);
    for (const MovingHit& m : moving_hits_) {
      if (!(m.hit.signed_distance < margin)) continue;
      x += m.hit.normal * (margin - m.hit.signed_distance);
      respond_relative(v, m.hit.normal, restitution, combined_friction(m.hit.obstacle), m.velocity);
      touched = true;
    }
    if (!touched) continue;
    ++counts.vertex_contacts;
    for (const MovingHit& m : moving_hits_)
      counts.max_penetration =
          std::max(counts.max_penetration, -dot(x - m.hit.point, m.hit.normal));
  }
}

ContactCounts ContactResolver::resolve(std::span<const Vec3> start_positions,
                                       std::span<Vec3> positions, std::span<Vec3> velocities,
                                       std::int32_t driven_node, double t0, double t1,
                                       WorkerPool* pool) {
  ContactCounts counts;
  if (moving_ != nullptr)
    resolve_moving(start_positions, positions, velocities, driven_node, t0, t1, counts);
  if (!has_obstacles()) return counts;
  const std::size_t blocks = block_count(positions.size(), kNodeBlock);
  if (block_scratch_.size() < blocks) block_scratch_.resize(blocks);
  parallel_blocks(pool, positions.size(), kNodeBlock, [&](std::size_t begin, std::size_t end) {
    Scratch& scratch = block_scratch_[begin / kNodeBlock];
    scratch.counts = ContactCounts{};
    resolve_nodes(begin, end, start_positions, positions, velocities, driven_node, scratch);
  });
  for (std::size_t b = 0; b < blocks; ++b) {  // in block order
    const ContactCounts& partial = block_scratch_[b].counts;
    counts.vertex_contacts += partial.vertex_contacts;
    counts.max_penetration = std::max(counts.max_penetration, partial.max_penetration);
  }
  if (settings_.edge_contacts && !obstacle_edges_.empty()) {
    resolve_edges(start_positions, positions, velocities, driven_node, counts);
  }
  return counts;
}

void ContactResolver::resolve_nodes(std::size_t begin, std::size_t end,
                                    std::span<const Vec3> start_positions,
                                    std::span<Vec3> positions, std::span<Vec3> velocities,
                                    std::int32_t driven_node, Scratch& scratch) {
  // Everything a node's queries can reach: the swept segment, a sweep correction of up to one
  // margin off it, and the contact search radius of two margins around that.
  const double r = 3.0 * settings_.margin;
  const Vec3 reach{r, r, r};
  for (std::size_t i = begin; i < end; ++i) {
    if (static_cast<std::int32_t>(i) == driven_node || is_pinned(i)) continue;
    const Vec3& x0 = start_positions[i];
    Vec3& x = positions[i];
    const Candidates& c = covering(node_lists_, i, component_min(x0, x) - reach,
                                   component_max(x0, x) + reach, false, scratch.gathered);
    if (!c.overflow && c.total == 0) continue;  // nothing within reach: the common case
    resolve_node(c, x0, x, velocities[i], scratch);
  }
}

void ContactResolver::resolve_edges(std::span<const Vec3> start_positions,
                                    std::span<Vec3> positions, std::span<Vec3> velocities,
                                    std::int32_t driven_node, ContactCounts& counts) {
  const double margin = settings_.margin;
  const Vec3 margin_vec{margin, margin, margin};
  // Most steps no obstacle edge is anywhere near the body (a ball on a floor is far from the
  // floor's rim): one query with the body's swept bounds then replaces the per-spring loop.
  if (positions.empty()) return;
  Vec3 body_lo = positions[0];
  Vec3 body_hi = positions[0];
  for (std::size_t i = 0; i < positions.size(); ++i) {
    body_lo = component_min(body_lo, component_min(positions[i], start_positions[i]));
    body_hi = component_max(body_hi, component_max(positions[i], start_positions[i]));
  }
  if (!feature_edge_near(body_lo - margin_vec, body_hi + margin_vec)) return;
  for (std::size_t s = 0; s < model_->springs.size(); ++s) {
    const Spring& spring = model_->springs[s];
    if (spring.i == driven_node || spring.j == driven_node) continue;
    if (is_pinned(static_cast<std::size_t>(spring.i)) &&
        is_pinned(static_cast<std::size_t>(spring.j)))
      continue;
    const Vec3& a = positions[static_cast<std::size_t>(spring.i)];
    const Vec3& b = positions[static_cast<std::size_t>(spring.j)];
    const Vec3& a0 = start_positions[static_cast<std::size_t>(spring.i)];
    const Vec3& b0 = start_positions[static_cast<std::size_t>(spring.j)];
    const Vec3 lo = component_min(component_min(a, b), component_min(a0, b0)) - margin_vec;
    const Vec3 hi = component_max(component_max(a, b), component_max(a0, b0)) + margin_vec;
    if (!boxes_overlap(lo, hi, mesh_bounds_)) continue;
    const Candidates& c = covering(spring_lists_, s, lo, hi, true, gathered_);
    if (!c.overflow && c.total == 0) continue;
    if (++stamp_ == 0) {  // wrapped: clear the stamps once every 2^32 edges
      std::fill(edge_stamp_.begin(), edge_stamp_.end(), 0U);
      stamp_ = 1;
    }
    bool registered = false;
    auto visit = [&](std::int32_t triangle) {
      registered =
          resolve_edge_pair(spring, triangle, start_positions, positions, velocities, lo, hi) ||
          registered;
    };
    if (c.overflow) {
      field_->bvh().for_each_candidate(lo, hi, visit);
    } else {
      for (const std::int32_t t : c.triangle_span()) visit(t);
    }
    if (registered) ++counts.edge_contacts;
  }
}

bool ContactResolver::feature_edge_near(const Vec3& lo, const Vec3& hi) {
  const Aabb& box = edge_free_box_;
  if (lo.x >= box.min.x && lo.y >= box.min.y && lo.z >= box.min.z && hi.x <= box.max.x &&
      hi.y <= box.max.y && hi.z <= box.max.z) {
    return false;  // inside a box known to hold no feature edge
  }
  // Try a box a skin wider (one query over a few more triangles): while the body stays inside
  // it, later steps skip the query. Not where the last try found an edge (the body is near one).
  if (!edge_near_last_) {
    const Vec3 grow{2.0 * half_skin_, 2.0 * half_skin_, 2.0 * half_skin_};
    if (!feature_edge_within(lo - grow, hi + grow)) {
      edge_free_box_ = {lo - grow, hi + grow};
      return false;
    }
  }
  edge_near_last_ = feature_edge_within(lo, hi);
  return edge_near_last_;
}

bool ContactResolver::feature_edge_within(const Vec3& lo, const Vec3& hi) const {
  if (!boxes_overlap(lo, hi, mesh_bounds_)) return false;
  const std::vector<Vec3>& ov = field_->mesh_vertices();
  bool found = false;
  field_->bvh().for_each_candidate(lo, hi, [&](std::int32_t triangle) {
    if (found) return;
    for (const std::int32_t e : face_edges_[static_cast<std::size_t>(triangle)]) {
      if (e < 0) continue;
      const Vec3& q0 =
          ov[static_cast<std::size_t>(obstacle_edges_[static_cast<std::size_t>(e)][0])];
      const Vec3& q1 =
          ov[static_cast<std::size_t>(obstacle_edges_[static_cast<std::size_t>(e)][1])];
      if (boxes_overlap(lo, hi, {component_min(q0, q1), component_max(q0, q1)})) found = true;
    }
  });
  return found;
}

// The body edge `spring` against the feature edges of `triangle` not yet seen for this spring;
// true when one was within the margin and resolved.
bool ContactResolver::resolve_edge_pair(const Spring& spring, std::int32_t triangle,
                                        std::span<const Vec3> start_positions,
                                        std::span<Vec3> positions, std::span<Vec3> velocities,
                                        const Vec3& lo, const Vec3& hi) {
  const double margin = settings_.margin;
  const std::vector<Vec3>& ov = field_->mesh_vertices();
  // Interior parameters only: a closest point at a body vertex is the vertex pass's business.
  constexpr double kInterior = 1e-9;
  bool registered = false;
  for (const std::int32_t e : face_edges_[static_cast<std::size_t>(triangle)]) {
    if (e < 0 || edge_stamp_[static_cast<std::size_t>(e)] == stamp_) continue;
    edge_stamp_[static_cast<std::size_t>(e)] = stamp_;
    const Vec3& q0 = ov[static_cast<std::size_t>(obstacle_edges_[static_cast<std::size_t>(e)][0])];
    const Vec3& q1 = ov[static_cast<std::size_t>(obstacle_edges_[static_cast<std::size_t>(e)][1])];
    if (!boxes_overlap(lo, hi, {component_min(q0, q1), component_max(q0, q1)})) continue;
    Vec3& a = positions[static_cast<std::size_t>(spring.i)];
    Vec3& b = positions[static_cast<std::size_t>(spring.j)];
    const SegmentPair now = closest_points_between_segments(a, b, q0, q1);
    if (now.s <= kInterior || now.s >= 1.0 - kInterior || now.t <= kInterior ||
        now.t >= 1.0 - kInterior) {
      continue;
    }
    // The side the body edge was on at the start of the step decides the normal, so an edge
    // that crossed the obstacle edge during the step is pushed back, not through.
    const SegmentPair before = closest_points_between_segments(
        start_positions[static_cast<std::size_t>(spring.i)],
        start_positions[static_cast<std::size_t>(spring.j)], q0, q1);
    Vec3 normal = normalized(before.on_first - before.on_second);
    if (squared_norm(normal) == 0.0) normal = normalized(now.on_first - now.on_second);
    if (squared_norm(normal) == 0.0) continue;
    const double separation = dot(now.on_first - now.on_second, normal);
    if (!(separation < margin)) continue;
    // Move the closest point by (margin − separation) along the normal with the least
    // weighted motion of the end points: Δx_a = w_a·δ/(w_a² + w_b²), w = (1 − s, s).
    // A pinned end does not move: the other end takes the whole correction.
    const double wa = is_pinned(static_cast<std::size_t>(spring.i)) ? 0.0 : 1.0 - now.s;
    const double wb = is_pinned(static_cast<std::size_t>(spring.j)) ? 0.0 : now.s;
    if (!(wa * wa + wb * wb > kMinEdgeWeight)) continue;
    const double scale = (margin - separation) / (wa * wa + wb * wb);
    a += normal * (wa * scale);
    b += normal * (wb * scale);
    Vec3& va = velocities[static_cast<std::size_t>(spring.i)];
    Vec3& vb = velocities[static_cast<std::size_t>(spring.j)];
    const Vec3 v_point = va * wa + vb * wb;
    const double vn = dot(v_point, normal);
    if (vn < 0.0) {
      // Remove the approaching normal velocity of the contact point, and scale its tangential
      // part by Coulomb friction, distributed like the position correction.
      const Vec3 vt = v_point - normal * vn;
      const double vt_norm = norm(vt);
      const double mu =
          combined_friction(field_->mesh_face_obstacle()[static_cast<std::size_t>(triangle)]);
      const double friction_change = mu * (-vn);
      const Vec3 dvt = vt_norm <= friction_change ? -vt : vt * (-friction_change / vt_norm);
      const Vec3 dv = (normal * (-vn) + dvt) * (1.0 / (wa * wa + wb * wb));
      va += dv * wa;
      vb += dv * wb;
    }
    registered = true;
  }
  return registered;
}

ContactCounts ContactResolver::add_repulsion(std::span<const Vec3> positions,
                                             std::span<Vec3> forces, std::int32_t driven_node,
                                             std::vector<RepulsionTerm>* terms, double* energy) {
  ContactCounts counts;
  if (terms != nullptr) terms->clear();
  if (!has_obstacles()) return counts;
  const double margin = settings_.margin;
  const auto n = static_cast<std::int32_t>(positions.size());
  for (std::int32_t i = 0; i < n; ++i) {
    if (i == driven_node || is_pinned(static_cast<std::size_t>(i))) continue;
    hits_.clear();
    field_->contacts(positions[i], margin, hits_);
    if (moving_ != nullptr) {
      moving_hits_.clear();
      moving_->contacts(positions[i], margin, time_, moving_hits_);
      for (const MovingHit& m : moving_hits_) hits_.push_back(m.hit);
    }
    bool touched = false;
    for (const ObstacleHit& hit : hits_) {
      if (!(hit.signed_distance < margin)) continue;
      const double depth = margin - hit.signed_distance;
      forces[i] += hit.normal * (settings_.repulsion_stiffness * depth);
      if (terms != nullptr) terms->push_back({i, hit.normal});
      if (energy != nullptr) *energy += 0.5 * settings_.repulsion_stiffness * depth * depth;
      counts.max_penetration = std::max(counts.max_penetration, -hit.signed_distance);
      touched = true;
    }
    if (touched) ++counts.vertex_contacts;
  }
  return counts;
}

void ContactResolver::contact_planes(std::span<const Vec3> x0, std::span<const Vec3> v0, double dt,
                                     const Vec3& gravity, std::int32_t driven_node,
                                     std::vector<ContactPlane>& out) {
  out.clear();
  if (!has_obstacles()) return;
  const double margin = settings_.margin;
  const double fall = dt * dt * norm(gravity);
  const auto n = static_cast<std::int32_t>(x0.size());
  for (std::int32_t i = 0; i < n; ++i) {
    if (i == driven_node || is_pinned(static_cast<std::size_t>(i))) continue;
    const double reach = 2.0 * margin + dt * norm(v0[i]) + fall;
    hits_.clear();
    field_->contacts(x0[i], reach, hits_);
    for (const ObstacleHit& hit : hits_) {
      if (!(hit.signed_distance < reach)) continue;
      out.push_back({i, hit.normal, dot(hit.normal, hit.point) + margin});
    }
    if (moving_ == nullptr) continue;
    moving_hits_.clear();
    moving_->contacts(x0[i], reach, time_, moving_hits_);
    for (const MovingHit& m : moving_hits_) {
      if (!(m.hit.signed_distance < reach)) continue;
      // The tangent plane where the obstacle will be at the step's end (its velocity · dt on).
      const Vec3 point = m.hit.point + m.velocity * dt;
      out.push_back({i, m.hit.normal, dot(m.hit.normal, point) + margin});
    }
  }
}

}  // namespace softplan::native
