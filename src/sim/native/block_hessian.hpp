#pragma once
// BlockHessian: a symmetric 3#V by 3#V sparse matrix (Eigen, compressed column storage, both
// triangles stored) with a 3×3 block on the diagonal and on every node pair the body couples:
// structural springs, bending springs, the corner pairs of every face (which the pressure
// Hessian couples; they are structural-spring pairs on a closed mesh) and the six edges of every
// tetrahedron of a volumetric body (its element stiffness couples all four corners). The pattern is
// built once per model; assembly writes values in place through precomputed offsets, so it never
// allocates and the symbolic factorisation of a direct solver stays valid for the whole run.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <vector>

#include "sim/soft_body_model.hpp"

namespace softplan::native {

using Block3 = Eigen::Matrix3d;

// A tet's six corner pairs (local corner indices), in the order of BlockHessian::tet_pairs.
inline constexpr std::array<std::array<std::size_t, 2>, 6> kTetEdges{
    {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}}};

class BlockHessian {
 public:
  explicit BlockHessian(const SoftBodyModel& model);

  void set_zero();
  // block (i, i) += b (b symmetric).
  void add_diagonal(std::int32_t i, const Block3& b);
  // A spring-like coupling between nodes i and j with the symmetric 3×3 stiffness k:
  // (i, i) += k, (j, j) += k, (i, j) −= k, (j, i) −= k. `pair` is the pair's index.
  void add_coupling(std::int32_t pair, const Block3& k);
  // block (row, column) += b and (column, row) += bᵀ for the pair `pair` with
  // row = pair_nodes(pair)[0] when `forward`, else swapped.
  void add_off_diagonal(std::int32_t pair, bool forward, const Block3& b);

  // The index of the pair coupling structural spring s, bending spring s, and the pairs of face f's
  // corners (a, b), (b, c), (c, a) with their orientation (true: the first corner is the pair's
  // first node).
  [[nodiscard]] std::int32_t spring_pair(std::size_t s) const { return spring_pairs_[s]; }
  [[nodiscard]] std::int32_t bending_pair(std::size_t s) const { return bending_pairs_[s]; }
  struct FacePair {
    std::int32_t pair = 0;
    bool forward = true;
  };
  [[nodiscard]] const std::array<FacePair, 3>& face_pairs(std::size_t f) const {
    return face_pairs_[f];
  }
  // The pairs of tet t's corners in kTetEdges order (forward: the first local corner is the
  // pair's first node).
  [[nodiscard]] const std::array<FacePair, 6>& tet_pairs(std::size_t t) const {
    return tet_pairs_[t];
  }
  [[nodiscard]] const std::array<std::int32_t, 2>& pair_nodes(std::int32_t pair) const {
    return pairs_[static_cast<std::size_t>(pair)];
  }

  [[nodiscard]] const Eigen::SparseMatrix<double>& matrix() const { return matrix_; }
  // Zeroes row and column block of `node` and puts `diagonal`·I on its diagonal block (a driven
  // node: its motion is prescribed, so its unknowns decouple).
  void pin(std::int32_t node, double diagonal);

 private:
  // Value offsets of a 3×3 block: the first of its three rows in each of its three columns (the
  // three rows are consecutive in a column of compressed storage).
  using BlockOffsets = std::array<std::int32_t, 3>;
  void add_block(const BlockOffsets& at, const Block3& b, double sign);
  [[nodiscard]] std::int32_t pair_index(std::int32_t a, std::int32_t b) const;
  // The construction's stages, in order: the adjacency of pairs_, the matrix's pattern with the
  // value offsets of its blocks, and each spring's and face edge's pair.
  void build_adjacency(std::int32_t n);
  void build_pattern(std::int32_t n);
  [[nodiscard]] BlockOffsets offsets_of(std::int32_t row, std::int32_t column) const;
  void map_model_pairs(const SoftBodyModel& model);

  Eigen::SparseMatrix<double> matrix_;
  std::vector<std::array<std::int32_t, 2>> pairs_;  // (i, j) with i < j
  std::vector<BlockOffsets> diagonal_;              // #V
  std::vector<BlockOffsets> upper_;                 // per pair: block (i, j)
  std::vector<BlockOffsets> lower_;                 // per pair: block (j, i)
  std::vector<std::int32_t> spring_pairs_;
  std::vector<std::int32_t> bending_pairs_;
  std::vector<std::array<FacePair, 3>> face_pairs_;
  std::vector<std::array<FacePair, 6>> tet_pairs_;
  // Adjacency for pair_index at construction: per node its neighbours and pair ids, sorted.
  std::vector<std::int32_t> neighbour_start_;
  std::vector<std::int32_t> neighbours_;
  std::vector<std::int32_t> neighbour_pairs_;
};

}  // namespace softplan::native
