#include "sim/bullet/impact_contacts.hpp"

#include <BulletDynamics/Dynamics/btRigidBody.h>

#include <algorithm>
#include <cmath>

namespace softplan::bullet {
namespace {

// Signed distance of p from the contact's plane (one margin off the obstacle's surface), as
// PSolve_RContacts measures it: negative inside.
double plane_distance(const btSoftBody::RContact& c, const btVector3& p) {
  return c.m_cti.m_normal.dot(p) + c.m_cti.m_offset;
}

// Where the node's start of step lies relative to the obstacle's motion over the step: Bullet
// solves the node's travel relative to the rigid body's (va = v_rigid(r)·dt).
btVector3 start_relative_to_obstacle(const btSoftBody::RContact& c, double dt) {
  const btRigidBody* rigid = btRigidBody::upcast(c.m_cti.m_colObj);
  const btVector3 carried =
      rigid != nullptr ? rigid->getVelocityInLocalPoint(c.m_c1) * dt : btVector3(0, 0, 0);
  return c.m_node->m_q + carried;
}

}  // namespace

double impact_speed(double gravity, double radius, double gas_amount, double mass) {
  const double settling = std::sqrt(2.0 * std::fabs(gravity) * std::max(radius, 0.0));
  const double gas = mass > 0.0 ? std::sqrt(2.0 * std::max(gas_amount, 0.0) / mass) : 0.0;
  return std::max(settling, gas);
}

void soften_impacts(btSoftBody& body, double threshold, std::vector<int>& impacts) {
  impacts.clear();
  const double dt = body.m_sst.sdt;
  if (!(dt > 0.0)) return;
  for (int i = 0; i < body.m_rcontacts.size(); ++i) {
    btSoftBody::RContact& c = body.m_rcontacts[i];
    const double depth = -plane_distance(c, c.m_node->m_x);
    const double start = plane_distance(c, start_relative_to_obstacle(c, dt));
    // -dn/dt in PSolve_RContacts' terms: the normal speed towards the plane.
    const double approach = (start + depth) / dt;
    if (!(depth > 0.0) || !(approach > threshold)) continue;
    c.m_c4 *= std::clamp(-start / depth, 0.0, 1.0);
    impacts.push_back(i);
  }
}

void land_impacts(btSoftBody& body, std::span<const int> impacts) {
  const double dt = body.m_sst.sdt;
  for (const int i : impacts) {
    const btSoftBody::RContact& c = body.m_rcontacts[i];
    const double start = plane_distance(c, start_relative_to_obstacle(c, dt));
    const double now = plane_distance(c, c.m_node->m_x);
    if (start > 0.0 && now > 0.0) c.m_node->m_x -= c.m_cti.m_normal * std::min(start, now);
  }
}

}  // namespace softplan::bullet
