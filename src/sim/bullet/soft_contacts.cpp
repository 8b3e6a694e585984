#include "sim/bullet/soft_contacts.hpp"

#include <cstddef>
#include <tuple>

namespace softplan::bullet {
namespace {

// Index of the body whose faces hold `face`, or bodies.size() (cannot happen: every contact's
// face belongs to one of the world's bodies).
std::ptrdiff_t body_of_face(std::span<btSoftBody* const> bodies, const btSoftBody::Face* face) {
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const btSoftBody::tFaceArray& faces = bodies[k]->m_faces;
    if (faces.size() == 0) continue;
    const btSoftBody::Face* first = &faces[0];
    if (face >= first && face < first + faces.size()) return static_cast<std::ptrdiff_t>(k);
  }
  return static_cast<std::ptrdiff_t>(bodies.size());
}

std::ptrdiff_t face_index(std::span<btSoftBody* const> bodies, std::ptrdiff_t body,
                          const btSoftBody::Face* face) {
  if (body >= static_cast<std::ptrdiff_t>(bodies.size())) return 0;
  return face - &bodies[static_cast<std::size_t>(body)]->m_faces[0];
}

}  // namespace

void enable_soft_contacts(btSoftBody& body) {
  body.m_cfg.collisions |= btSoftBody::fCollision::VF_SS;
  body.initializeFaceTree();
}

void sort_soft_contacts(std::span<btSoftBody* const> bodies) {
  for (btSoftBody* body : bodies) {
    if (body->m_scontacts.size() < 2) continue;
    const btSoftBody::Node* base = &body->m_nodes[0];
    // The key is total (a node touches a face once per detection), so the unstable sort is.
    body->m_scontacts.quickSort(
        [base, bodies](const btSoftBody::SContact& a, const btSoftBody::SContact& b) {
          const auto key = [base, bodies](const btSoftBody::SContact& c) {
            const std::ptrdiff_t owner = body_of_face(bodies, c.m_face);
            return std::make_tuple(c.m_node - base, owner, face_index(bodies, owner, c.m_face));
          };
          return key(a) < key(b);
        });
  }
}

void refresh_velocities(std::span<btSoftBody* const> bodies) {
  for (btSoftBody* body : bodies) {
    const btScalar vc = body->m_sst.isdt * (1 - body->m_cfg.kDP);
    for (int i = 0; i < body->m_nodes.size(); ++i) {
      btSoftBody::Node& n = body->m_nodes[i];
      n.m_v = (n.m_x - n.m_q) * vc;
    }
  }
}

TreeVolumes save_tree_volumes(const btSoftBody& body) {
  TreeVolumes saved;
  for (int i = 0; i < body.m_nodes.size(); ++i) {
    const btDbvtVolume& v = body.m_nodes[i].m_leaf->volume;
    saved.node_min.push_back(v.Mins());
    saved.node_max.push_back(v.Maxs());
  }
  for (int i = 0; i < body.m_faces.size(); ++i) {
    const btDbvtNode* leaf = body.m_faces[i].m_leaf;
    if (leaf == nullptr) continue;
    saved.face_min.push_back(leaf->volume.Mins());
    saved.face_max.push_back(leaf->volume.Maxs());
  }
  return saved;
}

bool tree_volumes_fit(const btSoftBody& body, const TreeVolumes& volumes) {
  const auto nodes = static_cast<std::size_t>(body.m_nodes.size());
  const auto faces = static_cast<std::size_t>(body.m_faces.size());
  return volumes.node_min.size() == nodes && volumes.node_max.size() == nodes &&
         volumes.face_min.size() == faces && volumes.face_max.size() == faces;
}

void restore_tree_volumes(btSoftBody& body, const TreeVolumes& volumes) {
  for (int i = 0; i < body.m_nodes.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    btDbvtVolume v = btDbvtVolume::FromMM(volumes.node_min[k], volumes.node_max[k]);
    body.m_ndbvt.update(body.m_nodes[i].m_leaf, v);
  }
  for (int i = 0; i < body.m_faces.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    btDbvtVolume v = btDbvtVolume::FromMM(volumes.face_min[k], volumes.face_max[k]);
    body.m_fdbvt.update(body.m_faces[i].m_leaf, v);
  }
}

int soft_contact_count(std::span<btSoftBody* const> bodies) {
  int count = 0;
  for (const btSoftBody* body : bodies) count += body->m_scontacts.size();
  return count;
}

}  // namespace softplan::bullet
