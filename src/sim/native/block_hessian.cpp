#include "sim/native/block_hessian.hpp"

#include <algorithm>
#include <cassert>

namespace softplan::native {
namespace {

std::array<std::int32_t, 2> ordered(std::int32_t a, std::int32_t b) {
  return a < b ? std::array<std::int32_t, 2>{a, b} : std::array<std::int32_t, 2>{b, a};
}

// Every node pair a spring, bending spring, face edge or tet edge couples, once, as (i, j) with i <
// j.
std::vector<std::array<std::int32_t, 2>> coupled_pairs(const SoftBodyModel& model) {
  std::vector<std::array<std::int32_t, 2>> pairs;
  for (const Spring& s : model.springs) pairs.push_back(ordered(s.i, s.j));
  for (const Spring& s : model.bending_springs) pairs.push_back(ordered(s.i, s.j));
  for (const Face& f : model.faces) {
    for (int k = 0; k < 3; ++k) pairs.push_back(ordered(f[k], f[(k + 1) % 3]));
  }
  for (const Tet& t : model.tets) {
    for (const auto& [a, b] : kTetEdges) pairs.push_back(ordered(t[a], t[b]));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  pairs.erase(std::remove_if(pairs.begin(), pairs.end(),
                             [](const std::array<std::int32_t, 2>& p) { return p[0] == p[1]; }),
              pairs.end());
  return pairs;
}

}  // namespace

BlockHessian::BlockHessian(const SoftBodyModel& model) {
  const auto n = static_cast<std::int32_t>(model.node_count());
  pairs_ = coupled_pairs(model);
  build_adjacency(n);
  build_pattern(n);
  map_model_pairs(model);
}

// Adjacency (both directions) for pair_index.
void BlockHessian::build_adjacency(std::int32_t n) {
  neighbour_start_.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const auto& p : pairs_) {
    ++neighbour_start_[static_cast<std::size_t>(p[0]) + 1];
    ++neighbour_start_[static_cast<std::size_t>(p[1]) + 1];
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i)
    neighbour_start_[i + 1] += neighbour_start_[i];
  neighbours_.resize(2 * pairs_.size());
  neighbour_pairs_.resize(2 * pairs_.size());
  std::vector<std::int32_t> fill(neighbour_start_.begin(), neighbour_start_.end() - 1);
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    for (int end = 0; end < 2; ++end) {
      const std::int32_t node = pairs_[p][end];
      const auto at = static_cast<std::size_t>(fill[static_cast<std::size_t>(node)]++);
      neighbours_[at] = pairs_[p][1 - end];
      neighbour_pairs_[at] = static_cast<std::int32_t>(p);
    }
  }
}

void BlockHessian::build_pattern(std::int32_t n) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(9 * (static_cast<std::size_t>(n) + 2 * pairs_.size()));
  const auto add_block_pattern = [&](std::int32_t row, std::int32_t column) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) entries.emplace_back(3 * row + r, 3 * column + c, 0.0);
  };
  for (std::int32_t i = 0; i < n; ++i) add_block_pattern(i, i);
  for (const auto& p : pairs_) {
    add_block_pattern(p[0], p[1]);
    add_block_pattern(p[1], p[0]);
  }
  const Eigen::Index size = Eigen::Index{3} * n;
  matrix_.resize(size, size);
  matrix_.setFromTriplets(entries.begin(), entries.end());
  matrix_.makeCompressed();

  diagonal_.resize(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) diagonal_[static_cast<std::size_t>(i)] = offsets_of(i, i);
  upper_.resize(pairs_.size());
  lower_.resize(pairs_.size());
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    upper_[p] = offsets_of(pairs_[p][0], pairs_[p][1]);
    lower_[p] = offsets_of(pairs_[p][1], pairs_[p][0]);
  }
}

BlockHessian::BlockOffsets BlockHessian::offsets_of(std::int32_t row, std::int32_t column) const {
  BlockOffsets at{};
  for (int c = 0; c < 3; ++c) {
    const int col = 3 * column + c;
    const int* begin = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[col];
    const int* end = matrix_.innerIndexPtr() + matrix_.outerIndexPtr()[col + 1];
    const int* found = std::lower_bound(begin, end, 3 * row);
    assert(found != end && *found == 3 * row);
    at[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(found - matrix_.innerIndexPtr());
  }
  return at;
}

void BlockHessian::map_model_pairs(const SoftBodyModel& model) {
  for (const Spring& s : model.springs) spring_pairs_.push_back(pair_index(s.i, s.j));
  for (const Spring& s : model.bending_springs) bending_pairs_.push_back(pair_index(s.i, s.j));
  face_pairs_.resize(model.faces.size());
  for (std::size_t f = 0; f < model.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::int32_t a = model.faces[f][k];
      const std::int32_t b = model.faces[f][(k + 1) % 3];
      const std::int32_t pair = pair_index(a, b);
      face_pairs_[f][static_cast<std::size_t>(k)] = {pair, pair >= 0 && pairs_[pair][0] == a};
    }
  }
  tet_pairs_.resize(model.tets.size());
  for (std::size_t t = 0; t < model.tets.size(); ++t) {
    for (std::size_t e = 0; e < kTetEdges.size(); ++e) {
      const std::int32_t a = model.tets[t][kTetEdges[e][0]];
      const std::int32_t pair = pair_index(a, model.tets[t][kTetEdges[e][1]]);
      tet_pairs_[t][e] = {pair, pair >= 0 && pairs_[pair][0] == a};
    }
  }
}

std::int32_t BlockHessian::pair_index(std::int32_t a, std::int32_t b) const {
  if (a == b) return -1;
  const auto begin = neighbour_start_[static_cast<std::size_t>(a)];
  const auto end = neighbour_start_[static_cast<std::size_t>(a) + 1];
  for (std::int32_t k = begin; k < end; ++k) {
    if (neighbours_[static_cast<std::size_t>(k)] == b)
      return neighbour_pairs_[static_cast<std::size_t>(k)];
  }
  return -1;
}

void BlockHessian::set_zero() {
  std::fill(matrix_.valuePtr(), matrix_.valuePtr() + matrix_.nonZeros(), 0.0);
}

void BlockHessian::add_block(const BlockOffsets& at, const Block3& b, double sign) {
  double* values = matrix_.valuePtr();
  for (int c = 0; c < 3; ++c) {
    double* column = values + at[static_cast<std::size_t>(c)];
    column[0] += sign * b(0, c);
    column[1] += sign * b(1, c);
    column[2] += sign * b(2, c);
  }
}

void BlockHessian::add_diagonal(std::int32_t i, const Block3& b) {
  add_block(diagonal_[static_cast<std::size_t>(i)], b, 1.0);
}

void BlockHessian::add_coupling(std::int32_t pair, const Block3& k) {
  const auto& nodes = pairs_[static_cast<std::size_t>(pair)];
  add_block(diagonal_[static_cast<std::size_t>(nodes[0])], k, 1.0);
  add_block(diagonal_[static_cast<std::size_t>(nodes[1])], k, 1.0);
  add_block(upper_[static_cast<std::size_t>(pair)], k, -1.0);
  add_block(lower_[static_cast<std::size_t>(pair)], k, -1.0);
}

void BlockHessian::add_off_diagonal(std::int32_t pair, bool forward, const Block3& b) {
  // upper_ is block (first, second). Forward: b is (first, second); else b is (second, first).
  const Block3 upper = forward ? b : Block3(b.transpose());
  add_block(upper_[static_cast<std::size_t>(pair)], upper, 1.0);
  add_block(lower_[static_cast<std::size_t>(pair)], upper.transpose(), 1.0);
}

void BlockHessian::pin(std::int32_t node, double diagonal) {
  // Every column of the node's three: zero it; every row of them: zero it in each column that
  // holds it (the node's neighbours' columns).
  double* values = matrix_.valuePtr();
  const int* outer = matrix_.outerIndexPtr();
  const int* inner = matrix_.innerIndexPtr();
  for (int c = 3 * node; c < 3 * node + 3; ++c) {
    for (int k = outer[c]; k < outer[c + 1]; ++k) values[k] = inner[k] == c ? diagonal : 0.0;
  }
  const auto begin = neighbour_start_[static_cast<std::size_t>(node)];
  const auto end = neighbour_start_[static_cast<std::size_t>(node) + 1];
  for (std::int32_t k = begin; k < end; ++k) {
    const std::int32_t pair = neighbour_pairs_[static_cast<std::size_t>(k)];
    // The block in the neighbour's columns and the node's rows.
    const bool node_first = pairs_[static_cast<std::size_t>(pair)][0] == node;
    const BlockOffsets& at = node_first ? upper_[static_cast<std::size_t>(pair)]
                                        : lower_[static_cast<std::size_t>(pair)];
    for (int c = 0; c < 3; ++c) {
      double* column = values + at[static_cast<std::size_t>(c)];
      column[0] = column[1] = column[2] = 0.0;
    }
  }
}

}  // namespace softplan::native
