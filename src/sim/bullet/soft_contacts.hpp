#pragma once
// Soft–soft contact between the Bullet backend's bodies (the robot and the soft obstacles).
// Bullet 3.24 offers two: CL_SS (clusters: convex hulls of node groups, collided by GJK/EPA and
// answered by impulses on whole clusters) and VF_SS (each node of one body against the faces of
// the other, btSoftColliders::CollideVF_SS, solved as a position correction inside every
// Gauss–Seidel pass, PSolve_SContacts). The backend uses VF_SS: it needs no clusters (they
// change how the body itself deforms and cost a hull each), works on open sheets, and splits each
// correction by inverse mass between the node and the face's corners, so a pinned corner takes
// none (docs/backends.md, "Soft obstacles").
//
// Copying btSoftBody::SContact in the sort trips -Wmaybe-uninitialized on members Bullet leaves
// unset; the suppression wraps the includes (GCC judges it at the header line).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <BulletSoftBody/btSoftBody.h>
#pragma GCC diagnostic pop

#include <span>
#include <vector>

namespace softplan::bullet {

// Switches on VF_SS beside the rigid-body contacts (SDF_RS) and builds the face tree it collides
// against: Bullet builds it only when it re-derives the body's constants itself, which the
// backend does not let it do (the rest lengths are the model's).
void enable_soft_contacts(btSoftBody& body);

// Sorts each body's node–face contacts by node, then by the face's body (its index in `bodies`)
// and face: Bullet finds them by walking node and face trees whose shape depends on the history
// of the bodies, and the Gauss–Seidel order must depend on the state alone (a restored snapshot
// continues bit-exactly).
void sort_soft_contacts(std::span<btSoftBody* const> bodies);

// After every body's solve: each node's velocity again from its step, v = (x − q)/dt·(1 − kDP),
// as Bullet sets it at the end of the body's own solve. A body solved early has its face nodes
// moved by the contacts of the bodies solved after it; without this those moves would change
// positions but not velocities, and the exchanged momentum would be lost.
void refresh_velocities(std::span<btSoftBody* const> bodies);

// The bounding boxes of a body's node and face leaves in Bullet's trees. Which node–face pairs
// Bullet tests depends on them, and they depend on history (a leaf keeps its box while the node
// stays inside it, fattened by the node's velocity), so a snapshot keeps them to continue
// bit-exactly.
struct TreeVolumes {
  std::vector<btVector3> node_min, node_max;  // #V
  std::vector<btVector3> face_min, face_max;  // #F
};
TreeVolumes save_tree_volumes(const btSoftBody& body);
// Puts every leaf back to its saved box (sizes must match the body's nodes and faces).
void restore_tree_volumes(btSoftBody& body, const TreeVolumes& volumes);
[[nodiscard]] bool tree_volumes_fit(const btSoftBody& body, const TreeVolumes& volumes);

// How many node–face contacts the bodies hold (the last step's).
int soft_contact_count(std::span<btSoftBody* const> bodies);

}  // namespace softplan::bullet
