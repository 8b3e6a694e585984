#include "geometry/triangle_bvh.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>

namespace softplan {
namespace {

// Binned SAH (Wald 2007): 16 bins along the longest centroid axis lose little against a full
// sweep and keep the build at two linear passes per level.
constexpr std::size_t kBins = 16;
constexpr int kLastBin = static_cast<int>(kBins) - 1;
// From this depth on every split is a median split. Halving fewer than 2^31 triangles reaches
// leaves of at most 4 within 29 levels, so no leaf lies deeper than 61 <= kMaxDepth however
// unbalanced the SAH splits above were.
constexpr int kMedianDepth = 32;
static_assert(kMedianDepth + 29 <= TriangleBvh::kMaxDepth);

// The float just below FLT_MAX: coordinates are clamped to it so that rounding outward by one
// more ulp stays finite, which keeps every leaf extent finite and positive.
constexpr double kCoordLimit = 0x1.fffffcp+127;
constexpr float kInf = std::numeric_limits<float>::infinity();

float round_down(double x) {
  const double c = std::isnan(x) ? -kCoordLimit : std::clamp(x, -kCoordLimit, kCoordLimit);
  return std::nextafter(static_cast<float>(c), -kInf);
}
float round_up(double x) {
  const double c = std::isnan(x) ? kCoordLimit : std::clamp(x, -kCoordLimit, kCoordLimit);
  return std::nextafter(static_cast<float>(c), kInf);
}

// round_down / round_up of a non-NaN coordinate by bit steps instead of libm's nextafter (the
// same values: one float step outward from the nearest float of the clamped value), for refit(),
// which runs every simulation step.
float step_down(float f) {
  if (f == 0.0f) return -std::numeric_limits<float>::denorm_min();
  const auto bits = std::bit_cast<std::uint32_t>(f);
  return std::bit_cast<float>(f > 0.0f ? bits - 1U : bits + 1U);
}
float fast_round_down(double x) {
  return step_down(static_cast<float>(std::clamp(x, -kCoordLimit, kCoordLimit)));
}
float fast_round_up(double x) {
  return -step_down(-static_cast<float>(std::clamp(x, -kCoordLimit, kCoordLimit)));
}

// Plain comparisons (one minss/maxss each); all operands are finite or the empty box's infinities.
float fmin(float a, float b) { return b < a ? b : a; }
float fmax(float a, float b) { return a < b ? b : a; }

struct FloatBox {
  std::array<float, 3> lo{kInf, kInf, kInf};
  std::array<float, 3> hi{-kInf, -kInf, -kInf};
  // Written out per axis: the build spends much of its time here, and GCC 12 at -O2 kept the
  // loop form rolled.
  void grow(const FloatBox& b) {
    lo = {fmin(lo[0], b.lo[0]), fmin(lo[1], b.lo[1]), fmin(lo[2], b.lo[2])};
    hi = {fmax(hi[0], b.hi[0]), fmax(hi[1], b.hi[1]), fmax(hi[2], b.hi[2])};
  }
  void grow(const std::array<float, 3>& p) {
    lo = {fmin(lo[0], p[0]), fmin(lo[1], p[1]), fmin(lo[2], p[2])};
    hi = {fmax(hi[0], p[0]), fmax(hi[1], p[1]), fmax(hi[2], p[2])};
  }
  // Half the surface area, in double: float extents up to 2 * FLT_MAX would overflow.
  [[nodiscard]] double half_area() const {
    const double dx = static_cast<double>(hi[0]) - static_cast<double>(lo[0]);
    const double dy = static_cast<double>(hi[1]) - static_cast<double>(lo[1]);
    const double dz = static_cast<double>(hi[2]) - static_cast<double>(lo[2]);
    return dx * dy + dy * dz + dz * dx;
  }
};

// Leaves are filled up to kMaxLeafSize, so a side costs by the leaves it needs, not by its
// triangles: the SAH then prefers full leaves and the tree needs about #F / 2 nodes.
double leaf_blocks(std::size_t n) {
  const std::size_t blocks = (n + TriangleBvh::kMaxLeafSize - 1) / TriangleBvh::kMaxLeafSize;
  return static_cast<double>(blocks);
}

struct Task {
  std::int32_t node;
  std::size_t begin;
  std::size_t end;
  int depth;
  FloatBox box;        // of the triangles' boxes
  FloatBox centroids;  // of their centroids
};

// A triangle during the build. The records themselves are partitioned (not indices into them), so
// every pass over a node's range reads memory sequentially: at a million triangles an indirection
// costs a cache miss per triangle per level.
struct Record {
  FloatBox box;
  std::int32_t triangle;
  // Halves first: lo + hi could overflow float near the clamp.
  [[nodiscard]] float centroid(std::size_t axis) const {
    return 0.5f * box.lo[axis] + 0.5f * box.hi[axis];
  }
  [[nodiscard]] std::array<float, 3> centroid() const {
    return {centroid(0), centroid(1), centroid(2)};
  }
};

Record make_record(std::span<const Vec3> vertices, const Face& f, std::size_t index) {
  const Vec3& p = vertices[static_cast<std::size_t>(f[0])];
  const Vec3& q = vertices[static_cast<std::size_t>(f[1])];
  const Vec3& r = vertices[static_cast<std::size_t>(f[2])];
  Record rec{{}, static_cast<std::int32_t>(index)};
  for (int a = 0; a < 3; ++a) {
    const auto ua = static_cast<std::size_t>(a);
    // A NaN coordinate (or +inf with -inf) makes the sum NaN: that axis gets the full range.
    const bool nan = std::isnan(p[a] + q[a] + r[a]);
    rec.box.lo[ua] = nan ? round_down(std::nan("")) : round_down(std::min({p[a], q[a], r[a]}));
    rec.box.hi[ua] = nan ? round_up(std::nan("")) : round_up(std::max({p[a], q[a], r[a]}));
  }
  return rec;
}

// The axis along which the node's centroids spread most, and that spread (`extent`).
std::size_t widest_axis(const Task& t, double& extent) {
  std::size_t axis = 0;
  extent = -1.0;
  for (std::size_t a = 0; a < 3; ++a) {
    const double e =
        static_cast<double>(t.centroids.hi[a]) - static_cast<double>(t.centroids.lo[a]);
    if (e > extent) {
      extent = e;
      axis = a;
    }
  }
  return axis;
}

// The bin of a record's centroid along one axis (kBins bins over the centroids' extent).
struct Binning {
  std::size_t axis;
  double origin;
  double scale;
  // Through int: a double -> size_t conversion costs a branch for the unsigned range.
  [[nodiscard]] std::size_t operator()(const Record& r) const {
    const double c = static_cast<double>(r.centroid(axis));
    return static_cast<std::size_t>(std::min(static_cast<int>((c - origin) * scale), kLastBin));
  }
};

// Per bin: how many records, the bounds of their boxes and of their centroids.
struct Bins {
  std::array<std::size_t, kBins> count{};
  std::array<FloatBox, kBins> box{};
  std::array<FloatBox, kBins> centroids{};
};

// The bin after which the surface-area heuristic splits best, with at least 2 triangles on each
// side; kBins when no split leaves that.
std::size_t best_bin_split(const Bins& bins) {
  // Right-to-left sweep: right_area[i] and right_count[i] describe bins i..15.
  std::array<double, kBins> right_area{};
  std::array<std::size_t, kBins> right_count{};
  FloatBox acc;
  std::size_t acc_count = 0;
  for (std::size_t i = kBins; i-- > 1;) {
    acc.grow(bins.box[i]);
    acc_count += bins.count[i];
    right_area[i] = acc_count > 0 ? acc.half_area() : 0.0;
    right_count[i] = acc_count;
  }
  std::size_t best = kBins;  // split after bin `best`; kBins: none valid
  double best_cost = std::numeric_limits<double>::infinity();
  FloatBox left_acc;
  std::size_t left_count = 0;
  for (std::size_t i = 0; i + 1 < kBins; ++i) {
    left_acc.grow(bins.box[i]);
    left_count += bins.count[i];
    const std::size_t rc = right_count[i + 1];
    if (left_count < 2 || rc < 2) continue;
    const double cost =
        left_acc.half_area() * leaf_blocks(left_count) + right_area[i + 1] * leaf_blocks(rc);
    if (cost < best_cost) {
      best_cost = cost;
      best = i;
    }
  }
  return best;
}

using RecordIt = std::vector<Record>::iterator;

// The binned SAH split of [first, last): the split point, or nothing when no bin boundary leaves
// 2 triangles on each side. Fills the children's bounds.
std::optional<std::size_t> binned_split(RecordIt first, RecordIt last, const Task& t,
                                        const Binning& bin_of, Task& left, Task& right) {
  Bins bins;
  for (auto it = first; it != last; ++it) {
    const std::size_t b = bin_of(*it);
    ++bins.count[b];
    bins.box[b].grow(it->box);
    bins.centroids[b].grow(it->centroid());
  }
  const std::size_t best = best_bin_split(bins);
  if (best >= kBins) return std::nullopt;
  // Branch-free Lomuto partition: the side of a record is a coin flip to the branch
  // predictor, and std::partition's mispredictions cost more than this loop's extra moves.
  auto mid = first;
  for (auto it = first; it != last; ++it) {
    const Record r = *it;
    *it = *mid;
    *mid = r;
    mid += static_cast<std::ptrdiff_t>(bin_of(r) <= best);
  }
  for (std::size_t i = 0; i < kBins; ++i) {
    if (bins.count[i] == 0) continue;
    Task& side = i <= best ? left : right;
    side.box.grow(bins.box[i]);
    side.centroids.grow(bins.centroids[i].lo);
    side.centroids.grow(bins.centroids[i].hi);
  }
  const auto split_at = t.begin + static_cast<std::size_t>(mid - first);
  assert(split_at - t.begin >= 2 && t.end - split_at >= 2);
  return split_at;
}

// Partitions records [t.begin, t.end) and returns the split point, with at least 2 triangles on
// each side so that every leaf holds >= 2 and #nodes <= #F - 1 fits an int32 node id. Fills the
// children's bounds.
std::size_t split(std::vector<Record>& records, const Task& t, Task& left, Task& right) {
  const std::size_t count = t.end - t.begin;
  assert(count > TriangleBvh::kMaxLeafSize);
  double extent = -1.0;
  const std::size_t axis = widest_axis(t, extent);
  const auto first = records.begin() + static_cast<std::ptrdiff_t>(t.begin);
  const auto last = records.begin() + static_cast<std::ptrdiff_t>(t.end);
  if (extent > 0.0 && t.depth < kMedianDepth) {
    const Binning bin_of{axis, static_cast<double>(t.centroids.lo[axis]),
                         static_cast<double>(kBins) / extent};
    if (const auto at = binned_split(first, last, t, bin_of, left, right)) return *at;
  }
  // Median split: when the centroids coincide (any order is as good, keep it), when no binned
  // split leaves two triangles per side, and near the depth limit.
  const auto mid = first + static_cast<std::ptrdiff_t>(count / 2);
  if (extent > 0.0) {
    std::nth_element(first, mid, last, [&](const Record& u, const Record& v) {
      const float cu = u.centroid(axis);
      const float cv = v.centroid(axis);
      return cu < cv || (cu == cv && u.triangle < v.triangle);
    });
  }
  for (auto it = first; it != last; ++it) {
    Task& side = it < mid ? left : right;
    side.box.grow(it->box);
    side.centroids.grow(it->centroid());
  }
  return t.begin + count / 2;
}

}  // namespace

TriangleBvh::TriangleBvh(std::span<const Vec3> vertices, std::span<const Face> faces) {
  const std::size_t n = faces.size();
  if (n == 0) return;
  assert(n < (std::size_t{1} << 31));
  std::vector<Record> records;
  records.reserve(n);
  Task root{0, 0, n, 1, {}, {}};
  for (std::size_t i = 0; i < n; ++i) {
    records.push_back(make_record(vertices, faces[i], i));
    root.box.grow(records.back().box);
    root.centroids.grow(records.back().centroid());
  }
  // Leaves hold >= 2 triangles (one only for a single-triangle mesh), so #nodes < max(n, 2).
  // Reserving that bound costs address space only (pages are touched as nodes are written) and
  // rules out a regrowth; shrink_to_fit then copies the ~0.55 n nodes actually used.
  nodes_.reserve(std::max<std::size_t>(n, 2));
  order_.resize(n);
  boxes_.resize(n);
  nodes_.push_back({});
  std::vector<Task> tasks{root};
  while (!tasks.empty()) {
    const Task t = tasks.back();
    tasks.pop_back();
    depth_ = std::max(depth_, t.depth);
    nodes_[static_cast<std::size_t>(t.node)].lo = t.box.lo;
    nodes_[static_cast<std::size_t>(t.node)].hi = t.box.hi;
    const std::size_t count = t.end - t.begin;
    if (count > kMaxLeafSize) {
      Task left{static_cast<std::int32_t>(nodes_.size()), t.begin, 0, t.depth + 1, {}, {}};
      Task right{left.node + 1, 0, t.end, t.depth + 1, {}, {}};
      const std::size_t mid = split(records, t, left, right);
      left.end = mid;
      right.begin = mid;
      Node& inner = nodes_[static_cast<std::size_t>(t.node)];
      inner.first = left.node;
      inner.count = 0;
      nodes_.push_back({});
      nodes_.push_back({});
      tasks.push_back(right);
      tasks.push_back(left);
      continue;
    }
    // A leaf: its range of records is final, so quantise its triangles now.
    Node& leaf = nodes_[static_cast<std::size_t>(t.node)];
    leaf.first = static_cast<std::int32_t>(t.begin);
    leaf.count = static_cast<std::int32_t>(count);
    const LeafFrame frame = leaf_frame(leaf);
    for (std::size_t k = t.begin; k < t.end; ++k) {
      const FloatBox& b = records[k].box;
      order_[k] = records[k].triangle;
      QuantBox& q = boxes_[k];
      for (int a = 0; a < 3; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        // One quantum of slack each side keeps segment tests conservative despite rounding.
        const double lo = std::floor(frame.local(a, static_cast<double>(b.lo[ua]))) - 1.0;
        const double hi = std::ceil(frame.local(a, static_cast<double>(b.hi[ua]))) + 1.0;
        q[ua] = static_cast<std::uint16_t>(std::clamp(lo, 0.0, kQuantMax));
        q[ua + 3] = static_cast<std::uint16_t>(std::clamp(hi, 0.0, kQuantMax));
      }
    }
  }
  nodes_.shrink_to_fit();
  assert(depth_ <= kMaxDepth);
}

void TriangleBvh::refit(std::span<const Aabb> triangle_boxes) {
  assert(triangle_boxes.size() == order_.size());
  const auto float_box = [&](std::int32_t triangle) {
    const Aabb& b = triangle_boxes[static_cast<std::size_t>(triangle)];
    FloatBox f;
    const std::array<double, 3> lo{b.min.x, b.min.y, b.min.z};
    const std::array<double, 3> hi{b.max.x, b.max.y, b.max.z};
    for (std::size_t a = 0; a < 3; ++a) {
      const bool nan = std::isnan(lo[a] + hi[a]);
      f.lo[a] = nan ? round_down(std::nan("")) : fast_round_down(lo[a]);
      f.hi[a] = nan ? round_up(std::nan("")) : fast_round_up(hi[a]);
    }
    return f;
  };
  std::array<FloatBox, kMaxLeafSize> leaf_boxes;
  // Children always follow their parent in nodes_, so one backward pass sees them first.
  for (std::size_t k = nodes_.size(); k-- > 0;) {
    Node& node = nodes_[k];
    FloatBox box;
    if (node.count == 0) {
      for (const std::int32_t child : {node.first, node.first + 1}) {
        const Node& c = nodes_[static_cast<std::size_t>(child)];
        box.grow(FloatBox{c.lo, c.hi});
      }
      node.lo = box.lo;
      node.hi = box.hi;
      continue;
    }
    const auto begin = static_cast<std::size_t>(node.first);
    const std::size_t end = begin + static_cast<std::size_t>(node.count);
    for (std::size_t i = begin; i < end; ++i) {
      leaf_boxes[i - begin] = float_box(order_[i]);
      box.grow(leaf_boxes[i - begin]);
    }
    node.lo = box.lo;
    node.hi = box.hi;
    const LeafFrame frame = leaf_frame(node);
    for (std::size_t i = begin; i < end; ++i) {
      const FloatBox& b = leaf_boxes[i - begin];
      QuantBox& q = boxes_[i];
      for (int a = 0; a < 3; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        const double lo = std::floor(frame.local(a, static_cast<double>(b.lo[ua]))) - 1.0;
        const double hi = std::ceil(frame.local(a, static_cast<double>(b.hi[ua]))) + 1.0;
        q[ua] = static_cast<std::uint16_t>(std::clamp(lo, 0.0, kQuantMax));
        q[ua + 3] = static_cast<std::uint16_t>(std::clamp(hi, 0.0, kQuantMax));
      }
    }
  }
}

std::size_t TriangleBvh::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + order_.capacity() * sizeof(std::int32_t) +
         boxes_.capacity() * sizeof(QuantBox);
}

}  // namespace softplan
