#pragma once
// TriangleBvh: a bounding-volume hierarchy (binary AABB tree) over individual triangles, built once
// for static obstacles. Unlike a uniform grid, every triangle is stored exactly once whatever the
// mix of sizes, so memory is O(#F): about 33-35 bytes per triangle, nothing copied per cell.
//
// Layout (flat arrays, no pointers, so the tree copies and moves like a value):
//   nodes_:  #nodes Node records of 32 bytes; the root is node 0, the two children of an inner
//            node are adjacent. #nodes <= max(1, #F - 1): every leaf holds 2..4 triangles (1 only
//            when the whole tree has one).
//   order_:  #F triangle indices (into the faces given to the constructor), permuted so that each
//            leaf owns a contiguous range.
//   boxes_:  #F per-triangle boxes, parallel to order_, quantised to 16 bits in their leaf's box
//            (12 bytes instead of 24 as floats): a leaf's triangles are tested one by one, so a
//            query reports a triangle only when its own box is hit, not every triangle of a leaf.
// Queries are const, allocation-free and safe to run concurrently from several threads.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

class TriangleBvh {
 public:
  // Traversal uses a fixed stack of this many entries; the build guarantees depth() <= it.
  static constexpr int kMaxDepth = 64;
  static constexpr std::size_t kMaxLeafSize = 4;

  TriangleBvh() = default;
  // vertices: #V points (m); faces: #F index triples into vertices. Precondition: #F < 2^31 and
  // every index in [0, #V) (the caller enforces both with an error). The spans are not retained.
  // Vertices are expected finite and within the float range (about ±3.4e38 m, beyond it they are
  // clamped); a triangle with a NaN or infinite coordinate gets a box spanning that range on that
  // axis, so it is a candidate everywhere there rather than silently lost (its leaf-mates, at
  // most 3, inherit that coarseness on that axis).
  TriangleBvh(std::span<const Vec3> vertices, std::span<const Face> faces);

  // Calls visit(std::int32_t triangle) exactly once for every triangle whose bounding box
  // overlaps the closed box [lo, hi] (m). No false negatives. False positives come only from the
  // conservative stored bounds: node boxes are floats rounded outward (about 1e-7 relative to the
  // coordinates) and triangle boxes are quantised outward to at most 2/65535 of their leaf's
  // extent per side. A box inverted on some axis (lo > hi) is empty and visits nothing, as does
  // one with a NaN coordinate.
  template <class Visit>
  void for_each_candidate(const Vec3& lo, const Vec3& hi, Visit&& visit) const;

  // Calls visit(std::int32_t triangle) exactly once for every triangle whose bounding box the
  // closed segment p0 -> p1 (m) touches, with the same conservative bounds as above, so every
  // triangle the segment intersects is visited. Axis-parallel and zero-length segments are
  // handled explicitly (no 0/0 or inf*0, hence no NaN decisions).
  template <class Visit>
  void for_each_on_segment(const Vec3& p0, const Vec3& p1, Visit&& visit) const;

  // Moves the tree to new triangle bounds without rebuilding it: the same topology, every node's
  // box and every quantised triangle box recomputed bottom-up from `triangle_boxes` (#F boxes,
  // indexed like the faces given to the constructor; m). For a deforming mesh, refitted each step
  // with its triangles' swept bounds: linear time, and queries stay exact (no false negatives)
  // though a tree refitted far from its built shape prunes less. A box with a NaN coordinate
  // spans the float range on that axis, as in the constructor.
  void refit(std::span<const Aabb> triangle_boxes);

  [[nodiscard]] bool empty() const { return order_.empty(); }
  [[nodiscard]] std::size_t triangle_count() const { return order_.size(); }
  [[nodiscard]] std::size_t node_count() const { return nodes_.size(); }
  // Heap bytes held (capacities), for the bench's memory figures.
  [[nodiscard]] std::size_t memory_bytes() const;
  // Nodes on the longest root-to-leaf path: 0 when empty, 1 for a lone leaf.
  [[nodiscard]] int depth() const { return depth_; }

 private:
  // Inner node: count == 0, children are first and first + 1. Leaf: count in [1, kMaxLeafSize]
  // triangles at order_[first, first + count). Bounds are floats rounded outward so that they
  // contain the double triangles they enclose.
  struct Node {
    std::array<float, 3> lo;
    std::array<float, 3> hi;
    std::int32_t first;
    std::int32_t count;
  };
  static_assert(sizeof(Node) == 32);

  // lo x, y, z then hi x, y, z, in the leaf frame below: 0 is the leaf's lo, 65535 its hi.
  using QuantBox = std::array<std::uint16_t, 6>;
  static constexpr double kQuantMax = 65535.0;

  // Maps world coordinates (m) into a leaf's quantisation frame. The build quantises with the same
  // function the queries use, and IEEE rounding is monotone, so a comparison that holds in world
  // coordinates also holds between the rounded frame values: no false negatives.
  struct LeafFrame {
    std::array<double, 3> origin;
    std::array<double, 3> scale;
    [[nodiscard]] double local(int axis, double x) const {
      return (x - origin[static_cast<std::size_t>(axis)]) * scale[static_cast<std::size_t>(axis)];
    }
  };
  [[nodiscard]] static LeafFrame leaf_frame(const Node& node) {
    LeafFrame f{};
    for (std::size_t a = 0; a < 3; ++a) {
      f.origin[a] = static_cast<double>(node.lo[a]);
      // hi > lo always (outward rounding), so the extent is positive and finite.
      f.scale[a] = kQuantMax / (static_cast<double>(node.hi[a]) - f.origin[a]);
    }
    return f;
  }

  // A segment origin + t * direction, t in [0, 1], prepared for slab tests. An axis whose
  // direction is zero, or so small that its reciprocal overflows, is tested as parallel (origin
  // inside the slab): the stored bounds' outward margin dwarfs such a displacement.
  struct Segment {
    std::array<double, 3> origin;
    std::array<double, 3> inv_dir;
    std::array<bool, 3> parallel;
    static Segment make(const std::array<double, 3>& a, const std::array<double, 3>& b) {
      Segment s{};
      for (std::size_t i = 0; i < 3; ++i) {
        const double d = b[i] - a[i];
        const double inv = 1.0 / d;  // d == 0 gives inf: flagged parallel and never used
        s.origin[i] = a[i];
        s.parallel[i] = d == 0.0 || !std::isfinite(inv);
        s.inv_dir[i] = s.parallel[i] ? 0.0 : inv;
      }
      return s;
    }
    template <class T>
    [[nodiscard]] bool touches(const std::array<T, 3>& lo, const std::array<T, 3>& hi) const {
      double tmin = 0.0;
      double tmax = 1.0;
      for (std::size_t i = 0; i < 3; ++i) {
        const auto l = static_cast<double>(lo[i]);
        const auto h = static_cast<double>(hi[i]);
        if (parallel[i]) {
          if (!(origin[i] >= l && origin[i] <= h)) return false;  // NaN origin: no hit
          continue;
        }
        double t0 = (l - origin[i]) * inv_dir[i];
        double t1 = (h - origin[i]) * inv_dir[i];
        if (inv_dir[i] < 0.0) std::swap(t0, t1);
        tmin = t0 > tmin ? t0 : tmin;
        tmax = t1 < tmax ? t1 : tmax;
        if (tmin > tmax) return false;
      }
      return true;
    }
  };

  [[nodiscard]] static bool overlaps(const Node& n, const Vec3& lo, const Vec3& hi) {
    return static_cast<double>(n.lo[0]) <= hi.x && static_cast<double>(n.hi[0]) >= lo.x &&
           static_cast<double>(n.lo[1]) <= hi.y && static_cast<double>(n.hi[1]) >= lo.y &&
           static_cast<double>(n.lo[2]) <= hi.z && static_cast<double>(n.hi[2]) >= lo.z;
  }

  // Depth-first walk of the nodes accepted by `accept`, calling leaf(node) for accepted leaves.
  template <class Accept, class Leaf>
  void walk(Accept&& accept, Leaf&& leaf) const;

  std::vector<Node> nodes_;
  std::vector<std::int32_t> order_;
  std::vector<QuantBox> boxes_;
  int depth_ = 0;
};

template <class Accept, class Leaf>
void TriangleBvh::walk(Accept&& accept, Leaf&& leaf) const {
  if (nodes_.empty()) return;
  // The path to a node at depth d leaves at most d - 1 pending siblings, and depth <= kMaxDepth.
  std::array<std::int32_t, kMaxDepth> stack;
  std::size_t top = 0;
  std::int32_t current = 0;
  for (;;) {
    const Node& node = nodes_[static_cast<std::size_t>(current)];
    if (accept(node)) {
      if (node.count == 0) {
        stack[top++] = node.first + 1;
        current = node.first;
        continue;
      }
      leaf(node);
    }
    if (top == 0) return;
    current = stack[--top];
  }
}

template <class Visit>
void TriangleBvh::for_each_candidate(const Vec3& lo, const Vec3& hi, Visit&& visit) const {
  // Without this, an inverted box would still hit triangles spanning its inverted interval.
  if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z)) return;
  walk([&](const Node& n) { return overlaps(n, lo, hi); },
       [&](const Node& n) {
         const LeafFrame f = leaf_frame(n);
         const std::array<double, 3> qlo{f.local(0, lo.x), f.local(1, lo.y), f.local(2, lo.z)};
         const std::array<double, 3> qhi{f.local(0, hi.x), f.local(1, hi.y), f.local(2, hi.z)};
         const auto begin = static_cast<std::size_t>(n.first);
         const std::size_t end = begin + static_cast<std::size_t>(n.count);
         for (std::size_t k = begin; k < end; ++k) {
           const QuantBox& q = boxes_[k];
           if (q[0] <= qhi[0] && q[3] >= qlo[0] && q[1] <= qhi[1] && q[4] >= qlo[1] &&
               q[2] <= qhi[2] && q[5] >= qlo[2]) {
             visit(order_[k]);
           }
         }
       });
}

template <class Visit>
void TriangleBvh::for_each_on_segment(const Vec3& p0, const Vec3& p1, Visit&& visit) const {
  const std::array<double, 3> a{p0.x, p0.y, p0.z};
  const std::array<double, 3> b{p1.x, p1.y, p1.z};
  const Segment world = Segment::make(a, b);
  walk([&](const Node& n) { return world.touches(n.lo, n.hi); },
       [&](const Node& n) {
         const LeafFrame f = leaf_frame(n);
         const Segment local =
             Segment::make({f.local(0, a[0]), f.local(1, a[1]), f.local(2, a[2])},
                           {f.local(0, b[0]), f.local(1, b[1]), f.local(2, b[2])});
         const auto begin = static_cast<std::size_t>(n.first);
         const std::size_t end = begin + static_cast<std::size_t>(n.count);
         for (std::size_t k = begin; k < end; ++k) {
           const QuantBox& q = boxes_[k];
           if (local.touches(std::array<std::uint16_t, 3>{q[0], q[1], q[2]},
                             std::array<std::uint16_t, 3>{q[3], q[4], q[5]})) {
             visit(order_[k]);
           }
         }
       });
}

}  // namespace softplan
