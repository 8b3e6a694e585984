#pragma once
// Contacts between the Bullet body's nodes and mesh obstacles, found in softplan's ObstacleField
// instead of by Bullet. Bullet 3.24 collides a soft body with a concave shape triangle by
// triangle (btSoftBodyConcaveCollisionAlgorithm::processTriangle): each triangle becomes a convex
// hull extruded ±0.06 m along its normal (BT_SOFTBODY_TRIANGLE_EXTRUSION) that keeps the hull's
// default 0.04 m margin, so the contact surface lies ~0.10 m off the triangle on both sides; the
// mesh's broadphase bounds (margin 0) find it only once nodes are ~3 cm inside that slab, and
// PSolve_RContacts then removes the whole depth in one step: v = (x − q)/dt flings the front of
// the body back at 10–20 m/s and the body is crushed (docs/backends.md, "Mesh obstacles").
// The contacts made here are the ones Bullet's SDF path makes for a convex shape (CollideSDF_RS),
// on the exact surface: a plane one margin off the triangle a node's step crossed (swept, so no
// speed tunnels), or off the nearest triangle within the margin.
//
// Copying btSoftBody::RContact trips -Wmaybe-uninitialized on members Bullet leaves unset; the
// suppression wraps the includes (GCC judges it at the header line).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <BulletSoftBody/btSoftBody.h>
#pragma GCC diagnostic pop

#include <cstdint>
#include <optional>
#include <vector>

#include "scene/obstacle_field.hpp"
#include "sim/bullet/local_frame.hpp"

namespace softplan::bullet {

class MeshContacts {
 public:
  // `objects`: per obstacle index of the field, the static btCollisionObject standing for that
  // mesh obstacle in contacts (its friction and user index are read), or nullptr for obstacles
  // Bullet collides with itself (planes, boxes, spheres). Both outlive this object. The field is
  // in world coordinates, the body's nodes in `frame`'s.
  MeshContacts(const ObstacleField& field, std::vector<const btCollisionObject*> objects,
               LocalFrame frame = {});

  [[nodiscard]] bool empty() const { return !any_mesh_; }

  // Appends to body.m_rcontacts the contacts of this step, between Bullet's collision detection
  // and its constraint solve: m_q holds each node's position at the start of the step, m_x the
  // predicted one. Nodes with zero inverse mass (driven) are skipped, as Bullet does.
  void add_contacts(btSoftBody& body) const;

  // After Bullet's solve of a (sub-)step of `dt` seconds: a node whose step q → x still crosses a
  // mesh surface — the link passes that follow the contacts in each Gauss–Seidel sweep can pull a
  // node at a hole's rim back across a sheet by a millimetre — is put back on its own side, half a
  // margin off the surface, with Bullet's velocity rule v = (x − q)/dt·(1 − kDP). Returns how
  // many.
  int undo_crossings(btSoftBody& body, double dt) const;

 private:
  // A body position in world coordinates (the field's), and back (local_frame.hpp).
  [[nodiscard]] Vec3 in_world(const btVector3& local) const {
    return frame_.to_world({local.x(), local.y(), local.z()});
  }
  [[nodiscard]] btVector3 in_frame(const Vec3& world) const {
    const Vec3 p = frame_.to_local(world);
    return {p.x, p.y, p.z};
  }
  [[nodiscard]] const btCollisionObject* object_for(std::int32_t obstacle) const {
    const auto k = static_cast<std::size_t>(obstacle);
    return obstacle >= 0 && k < objects_.size() ? objects_[k] : nullptr;
  }
  // Gathers into candidates_ the mesh triangles near the whole step of the body; false if none.
  bool gather_near_body(const btSoftBody& body, double margin) const;
  // The same near one node's step q → x (a box holding its reach, ±2 margins).
  bool gather_near_step(const btSoftBody::Node& node, double margin) const;
  // The mesh surface that node's step q → x crosses, among candidates_, if any.
  [[nodiscard]] std::optional<ObstacleField::SweepHit> mesh_crossing(
      const btSoftBody::Node& node) const;

  void add_contact(btSoftBody& body, btSoftBody::Node& node, const btVector3& normal,
                   const btVector3& surface_point, const btCollisionObject& object) const;

  const ObstacleField& field_;
  std::vector<const btCollisionObject*> objects_;
  LocalFrame frame_;
  bool any_mesh_ = false;
  mutable FieldCandidates candidates_;
  mutable std::vector<ObstacleHit> hits_;
};

}  // namespace softplan::bullet
