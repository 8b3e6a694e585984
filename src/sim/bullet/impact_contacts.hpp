#pragma once
// Impacts on Bullet's contacts: Bullet 3.24's contact solve (btSoftBody::PSolve_RContacts) first
// takes a node back to the level it had at the start of the step (it removes the step's normal
// travel dn) and then pushes it out by kKHR times its depth at the *end* of the step. A node that
// came from outside and went d deep in one step therefore ends d in front of where it started and
// leaves at d/dt: a bounce whose restitution is anywhere between 0 and 1 from node to node. At rest
// that is the micro-hop that holds nodes at the margin; on a fast impact the front of the body
// flies back into its own rear (a ball thrown at 50 m/s at a 2 cm slab turned inside out in 6
// steps, docs/backends.md, "Impacts"). The native backend's contacts are inelastic.
//
// Copying btSoftBody::RContact trips -Wmaybe-uninitialized on members Bullet leaves unset; the
// suppression wraps the includes (GCC judges it at the header line).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <BulletSoftBody/btSoftBody.h>
#pragma GCC diagnostic pop

#include <span>
#include <vector>

namespace softplan::bullet {

// Approach speed (m/s) from which a contact is an impact: the larger of the speed the body
// reaches falling through its own radius, sqrt(2·|g|·R), and the speed at which its kinetic
// energy equals the gas's nRT, sqrt(2·nRT/M) (a head-on impact then compresses the gas by a
// factor e or more, and bounced front nodes meet a rear the gas can no longer stop). Slower
// approaches — a body settling, rolling or breathing under its weight, or pushed through a gap —
// keep Bullet's own rule. Measured with every contact treated as an impact: the low-pressure drop
// scene kept a breathing oscillation of ~0.04 J that a drag of 3/s did not settle, and the
// narrow-gap plan on Bullet took 12.5 s and 3 replans instead of 4.4 s and none.
double impact_speed(double gravity, double radius, double gas_amount, double mass);

// Before Bullet's solve of a (sub-)step: for each contact whose node approaches its plane faster
// than `threshold` (m/s, relative to the obstacle), the hardness is scaled to the share of its
// depth the node already had at the start of the step, so that Bullet stops the node (and still
// pushes out a depth it started with) instead of bouncing it. `impacts` receives the indices
// into body.m_rcontacts of those contacts.
void soften_impacts(btSoftBody& body, double threshold, std::vector<int>& impacts);

// After the solve: a node stopped that way rests where its step began, up to one step's travel
// short of its contact plane; it is moved onto the plane (never further than it had to go, never
// past it) without changing its velocity — the inelastic arrival the native backend's swept
// contacts give.
void land_impacts(btSoftBody& body, std::span<const int> impacts);

}  // namespace softplan::bullet
