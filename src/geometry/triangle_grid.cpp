#include "softplan/geometry/triangle_grid.hpp"

#include <algorithm>
#include <cmath>

namespace softplan {
namespace {

// Caps the grid so a tiny cell size on a huge scene cannot exhaust memory.
constexpr double kMaxCells = 4.0e6;

}  // namespace

TriangleGrid::TriangleGrid(std::span<const Vec3> vertices, std::span<const Face> faces,
                           double cell_size) {
  if (faces.empty()) return;
  Vec3 lo = vertices[faces[0][0]];
  Vec3 hi = lo;
  double mean_extent = 0.0;
  for (const Face& f : faces) {
    Vec3 flo = vertices[f[0]];
    Vec3 fhi = flo;
    for (int k = 1; k < 3; ++k) {
      flo = component_min(flo, vertices[f[k]]);
      fhi = component_max(fhi, vertices[f[k]]);
    }
    lo = component_min(lo, flo);
    hi = component_max(hi, fhi);
    const Vec3 e = fhi - flo;
    mean_extent += std::max({e.x, e.y, e.z});
  }
  mean_extent /= static_cast<double>(faces.size());
  const Vec3 span = hi - lo;
  const double largest = std::max({span.x, span.y, span.z, 1e-9});
  cell_size_ = cell_size > 0.0 ? cell_size : std::max(mean_extent, largest / 256.0);
  // Grow cells until the grid fits the cap.
  for (;;) {
    double cells = 1.0;
    for (int i = 0; i < 3; ++i) cells *= std::floor(span[i] / cell_size_) + 1.0;
    if (cells <= kMaxCells) break;
    cell_size_ *= 1.5;
  }
  origin_ = lo;
  for (int i = 0; i < 3; ++i) dims_[i] = static_cast<int>(std::floor(span[i] / cell_size_)) + 1;
  const std::size_t ncells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];

  // Two passes (count, fill) into compressed rows: one allocation, cache-friendly queries.
  cell_start_.assign(ncells + 1, 0);
  auto for_each_cell = [&](const Face& f, auto&& fn) {
    Vec3 flo = vertices[f[0]];
    Vec3 fhi = flo;
    for (int k = 1; k < 3; ++k) {
      flo = component_min(flo, vertices[f[k]]);
      fhi = component_max(fhi, vertices[f[k]]);
    }
    int ilo[3];
    int ihi[3];
    cell_range(flo, fhi, ilo, ihi);
    for (int k = ilo[2]; k <= ihi[2]; ++k)
      for (int j = ilo[1]; j <= ihi[1]; ++j)
        for (int i = ilo[0]; i <= ihi[0]; ++i) fn(cell_index(i, j, k));
  };
  for (const Face& f : faces) for_each_cell(f, [&](std::size_t c) { ++cell_start_[c + 1]; });
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.assign(static_cast<std::size_t>(cell_start_.back()), 0);
  std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    for_each_cell(faces[fi],
                  [&](std::size_t c) { cell_items_[fill[c]++] = static_cast<std::int32_t>(fi); });
  }
}

void TriangleGrid::cell_range(const Vec3& lo, const Vec3& hi, int* ilo, int* ihi) const {
  for (int a = 0; a < 3; ++a) {
    const double l = std::floor((lo[a] - origin_[a]) / cell_size_);
    const double h = std::floor((hi[a] - origin_[a]) / cell_size_);
    const double top = static_cast<double>(dims_[a] - 1);
    ilo[a] = static_cast<int>(std::clamp(l, 0.0, top));
    ihi[a] = static_cast<int>(std::clamp(h, 0.0, top));
  }
}

}  // namespace softplan
