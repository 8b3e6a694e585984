#include "sim/bullet/mesh_contacts.hpp"

#include <algorithm>
#include <optional>
#include <span>
#include <utility>

namespace softplan::bullet {
namespace {

btVector3 to_bt(const Vec3& v) { return {v.x, v.y, v.z}; }

}  // namespace

MeshContacts::MeshContacts(const ObstacleField& field,
                           std::vector<const btCollisionObject*> objects, LocalFrame frame)
    : field_(field), objects_(std::move(objects)), frame_(frame) {
  any_mesh_ = std::any_of(objects_.begin(), objects_.end(),
                          [](const btCollisionObject* o) { return o != nullptr; });
}

bool MeshContacts::gather_near_body(const btSoftBody& body, double margin) const {
  if (!any_mesh_ || body.m_nodes.size() == 0) return false;
  // The whole step of the body first: far from every mesh, that one query is all it costs.
  btVector3 lo = body.m_nodes[0].m_x;
  btVector3 hi = lo;
  for (int i = 0; i < body.m_nodes.size(); ++i) {
    const btSoftBody::Node& n = body.m_nodes[i];
    lo.setMin(n.m_x);
    lo.setMin(n.m_q);
    hi.setMax(n.m_x);
    hi.setMax(n.m_q);
  }
  const Vec3 reach{2 * margin, 2 * margin, 2 * margin};
  field_.gather(in_world(lo) - reach, in_world(hi) + reach, candidates_);
  return !candidates_.triangles.empty();
}

bool MeshContacts::gather_near_step(const btSoftBody::Node& node, double margin) const {
  const Vec3 reach{2 * margin, 2 * margin, 2 * margin};
  const Vec3 start = in_world(node.m_q);
  const Vec3 end = in_world(node.m_x);
  field_.gather(component_min(start, end) - reach, component_max(start, end) + reach, candidates_);
  return !candidates_.triangles.empty();
}

std::optional<ObstacleField::SweepHit> MeshContacts::mesh_crossing(
    const btSoftBody::Node& node) const {
  const std::span<const std::int32_t> no_analytic;  // Bullet collides with those itself
  std::optional<ObstacleField::SweepHit> crossed = field_.sweep_among(
      in_world(node.m_q), in_world(node.m_x), no_analytic, candidates_.triangles);
  if (crossed && object_for(crossed->obstacle) == nullptr) return std::nullopt;
  return crossed;
}

int MeshContacts::undo_crossings(btSoftBody& body, double dt) const {
  const double margin = body.getCollisionShape()->getMargin();
  if (!gather_near_body(body, margin)) return 0;
  int moved = 0;
  for (int i = 0; i < body.m_nodes.size(); ++i) {
    btSoftBody::Node& node = body.m_nodes[i];
    if (node.m_im <= 0 || !gather_near_step(node, margin)) continue;
    const std::optional<ObstacleField::SweepHit> crossed = mesh_crossing(node);
    if (!crossed) continue;
    const Vec3 start = in_world(node.m_q);
    const Vec3 end = in_world(node.m_x);
    const Vec3 back = start + (end - start) * crossed->t + crossed->normal * (0.5 * margin);
    node.m_x = in_frame(back);
    node.m_v = (node.m_x - node.m_q) * ((1.0 - body.m_cfg.kDP) / dt);
    ++moved;
  }
  return moved;
}

void MeshContacts::add_contacts(btSoftBody& body) const {
  const double margin = body.getCollisionShape()->getMargin();
  if (!gather_near_body(body, margin)) return;
  const std::span<const std::int32_t> no_analytic;  // Bullet collides with those itself
  for (int i = 0; i < body.m_nodes.size(); ++i) {
    btSoftBody::Node& node = body.m_nodes[i];
    // Per node, only the triangles near its own step.
    if (node.m_im <= 0 || !gather_near_step(node, margin)) continue;
    const Vec3 start = in_world(node.m_q);
    const Vec3 end = in_world(node.m_x);
    // A step that crosses a surface: the contact plane is the one crossed, facing where the node
    // came from, however fast it moved.
    if (const std::optional<ObstacleField::SweepHit> crossed = mesh_crossing(node)) {
      add_contact(body, node, to_bt(crossed->normal), in_frame(start + (end - start) * crossed->t),
                  *object_for(crossed->obstacle));
      continue;
    }
    hits_.clear();
    field_.contacts_among(end, margin, no_analytic, candidates_.triangles, hits_);
    for (const ObstacleHit& hit : hits_) {
      const btCollisionObject* object = object_for(hit.obstacle);
      if (object == nullptr || !(hit.signed_distance < margin)) continue;
      add_contact(body, node, to_bt(hit.normal), in_frame(hit.point), *object);
    }
  }
}

// As CollideSDF_RS::DoNode (btSoftBodyInternals.h @3.24) builds a contact with a static object:
// the plane n·x + offset = 0 one margin off the surface; impulse matrix (1/(dt·w))·I, the static
// case of ImpulseMatrix; friction switch c3; hardness kKHR.
void MeshContacts::add_contact(btSoftBody& body, btSoftBody::Node& node, const btVector3& normal,
                               const btVector3& surface_point,
                               const btCollisionObject& object) const {
  const double margin = body.getCollisionShape()->getMargin();
  const double dt = body.m_sst.sdt;
  btSoftBody::RContact c;
  c.m_cti.m_colObj = &object;
  c.m_cti.m_normal = normal;
  c.m_cti.m_offset = -normal.dot(surface_point) - margin;
  c.m_node = &node;
  c.m_c0 = btMatrix3x3::getIdentity() * (1.0 / (dt * node.m_im));
  c.m_c1 = node.m_x - object.getWorldTransform().getOrigin();
  c.m_c2 = node.m_im * dt;
  const btVector3 travel = node.m_x - node.m_q;
  const double dn = travel.dot(normal);
  const btVector3 tangential = travel - normal * dn;
  const double friction = body.m_cfg.kDF * object.getFriction();
  c.m_c3 = tangential.length2() < dn * friction * dn * friction ? 0.0 : 1.0 - friction;
  c.m_c4 = body.m_cfg.kKHR;
  body.m_rcontacts.push_back(c);
}

}  // namespace softplan::bullet
