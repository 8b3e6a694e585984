#pragma once
// A uniform grid that bins individual triangles (not whole objects) by their bounding boxes, so a
// query near a point visits only the triangles whose cells it overlaps. Built once for static
// obstacles; queries are const and allocation-free.

#include <cstdint>
#include <span>
#include <vector>

#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

class TriangleGrid {
 public:
  TriangleGrid() = default;
  // Bins every triangle of `faces` (indices into `vertices`). cell_size <= 0 picks one from the
  // mean triangle extent. The grid covers the triangles' bounding box; queries outside it clamp.
  TriangleGrid(std::span<const Vec3> vertices, std::span<const Face> faces, double cell_size = 0.0);

  // Calls visit(triangle_index) for every triangle binned in a cell overlapping [lo, hi]. A
  // triangle spanning several cells may be visited more than once: callers whose result depends
  // on multiplicity (counting) must deduplicate; closest-point searches need not.
  template <class Visit>
  void for_each_candidate(const Vec3& lo, const Vec3& hi, Visit&& visit) const {
    if (cell_start_.empty()) return;
    int ilo[3];
    int ihi[3];
    cell_range(lo, hi, ilo, ihi);
    for (int k = ilo[2]; k <= ihi[2]; ++k)
      for (int j = ilo[1]; j <= ihi[1]; ++j)
        for (int i = ilo[0]; i <= ihi[0]; ++i) {
          const std::size_t c = cell_index(i, j, k);
          for (std::int32_t e = cell_start_[c]; e < cell_start_[c + 1]; ++e) visit(cell_items_[e]);
        }
  }

  [[nodiscard]] bool empty() const { return cell_items_.empty(); }
  [[nodiscard]] double cell_size() const { return cell_size_; }
  [[nodiscard]] std::size_t cell_count() const {
    return cell_start_.empty() ? 0 : cell_start_.size() - 1;
  }

 private:
  void cell_range(const Vec3& lo, const Vec3& hi, int* ilo, int* ihi) const;
  [[nodiscard]] std::size_t cell_index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * dims_[1] + j) * dims_[0] + i;
  }

  Vec3 origin_;
  double cell_size_ = 1.0;
  int dims_[3] = {0, 0, 0};
  std::vector<std::int32_t> cell_start_;  // CSR offsets, #cells + 1
  std::vector<std::int32_t> cell_items_;  // triangle indices
};

}  // namespace softplan
