#pragma once
// Two-way contact between soft bodies (the robot and the soft obstacles, each against every other;
// no self-contact), the native world's `soft_contacts` stage (docs/simulator.md, "Soft worlds").
// After every body has taken its step, each node of one body is tested against the triangles of
// every other body, found through that body's TriangleBvh refitted to its triangles' swept bounds
// over the step (grown by a skin, so that a refit is needed only every few steps):
//   - the test: the node's signed distance to the triangle's plane at the step's start (the
//     start triangle) and at its end (the end triangle). The node keeps the side it started on
//     (a closed body's outside); it is in contact when it ends closer than the contact margin on
//     that side or behind the plane, and its projection on the triangle lies inside it — at the
//     end for a node that stayed in front, at the moment of crossing (the distances interpolated
//     linearly, the triangle's corners too) for one that went behind. So no node passes through a
//     soft surface within a step, however fast it moves.
//   - the response conserves momentum: the node and the triangle's point under it (barycentric
//     weights b_k) are moved apart along the triangle's normal to the margin, by position
//     corrections split by inverse mass (a pinned or driven node takes none); the approaching
//     relative normal velocity takes the impulse J = −(1 + e) v_n / W, W = w_p + Σ b_k² w_k, on the
//     node and −b_k·J on each corner, and Coulomb friction (μ the product of the two bodies'
//     frictions, e the product of their restitutions) an opposite tangential pair of at most μ·J.
//   - the pairs found are resolved again in a few Gauss–Seidel passes until no correction is left
//     (a pair the corrections themselves create is found the next step).
// Allocation-free once warm, deterministic (bodies, nodes and tree in a fixed order).

#include <cstdint>
#include <span>
#include <vector>

#include "geometry/triangle_bvh.hpp"
#include "sim/soft_body_model.hpp"

namespace softplan::native {

// One body as the stage sees it: its model and its state over the step just taken.
struct SoftBodyView {
  const SoftBodyModel* model = nullptr;
  std::span<const Vec3> start;    // #V positions at the step's start, m
  std::span<Vec3> positions;      // #V positions at its end, corrected in place, m
  std::span<Vec3> velocities;     // #V velocities at its end, corrected in place, m/s
  std::int32_t driven_node = -1;  // kinematic (moves like a pinned node), -1: none
};

class SoftContactStage {
 public:
  // The bodies' models in the order resolve() takes their views; `margin` (m) the contact margin.
  SoftContactStage(std::span<const SoftBodyModel* const> models, double margin);

  // Resolves the contacts of every pair of bodies in place. Returns the number of contacts.
  std::int32_t resolve(std::span<const SoftBodyView> bodies);

  // After resolve(): how many of body b's nodes were in contact with another body's triangles.
  [[nodiscard]] std::int32_t node_contacts(std::size_t body) const {
    return bodies_[body].contacts;
  }

 private:
  static constexpr int kMaxPasses = 4;

  struct Body {
    TriangleBvh bvh;
    std::vector<Aabb> node_boxes;  // #V swept node bounds grown by the margin
    // #V: the node boxes the tree was last fitted to (node_boxes grown by the skin); `fitted`
    // once it has been.
    std::vector<Aabb> fitted_boxes;
    bool fitted = false;
    std::vector<Aabb> boxes;            // #F triangle boxes of the fit
    Aabb bounds;                        // of all of them
    bool closed = false;                // every edge has two faces: "outside" is the normals' side
    std::vector<std::uint8_t> touched;  // #V, this resolve()
    std::int32_t contacts = 0;
  };

  // One node of `a` against triangle `t` of `b`; true when it was corrected.
  bool resolve_node(const SoftBodyView& a, std::size_t node, const SoftBodyView& b, Body& body_b,
                    std::int32_t t, double& largest);
  // A pair in contact: node `node` of body `a` against triangle `triangle` of body `b`.
  struct Pair {
    std::uint32_t a;
    std::uint32_t b;
    std::uint32_t node;
    std::int32_t triangle;
  };
  // The nodes' swept boxes and the body's bounds.
  void sweep_bounds(const SoftBodyView& view, Body& body) const;
  // The tree refitted to the nodes' swept boxes grown by a skin, unless every node is still
  // inside the box of the last fit (Verlet-list style: a refit every few steps, not every step).
  void refit(const SoftBodyView& view, Body& body) const;
  // Every node of body a against the triangles of body b: resolves and lists the pairs in contact.
  void detect(std::span<const SoftBodyView> bodies, std::size_t a, std::size_t b, double& largest);

  double margin_ = 0.0;
  double skin_ = 0.0;  // m, how far a node may move before the tree is refitted
  std::vector<Body> bodies_;
  std::vector<Pair> pairs_;  // this resolve()'s, in the order found
};

// Whether every edge of `faces` is shared by exactly two of them (a closed surface).
[[nodiscard]] bool is_closed_surface(const std::vector<Face>& faces);

}  // namespace softplan::native
