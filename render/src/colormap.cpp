#include "softplan/render/colormap.hpp"

#include <algorithm>
#include <cmath>

namespace softplan::render {
namespace {

// Degree-5 polynomial fit of Turbo, coefficients of t^0 … t^5 (Mikhailov 2019, Apache-2.0).
constexpr double kRed[6] = {0.13572138,   4.61539260,    -42.66032258,
                            132.13108234, -152.94239396, 59.28637943};
constexpr double kGreen[6] = {0.09140261,   2.19418839, 4.84296658,
                              -14.18503333, 4.27729857, 2.82956604};
constexpr double kBlue[6] = {0.10667330,   12.64194608,  -60.58204836,
                             110.36276771, -89.90310912, 27.34824973};

float horner(const double (&c)[6], double t) {
  double v = c[5];
  for (int i = 4; i >= 0; --i) v = v * t + c[i];
  return static_cast<float>(std::clamp(v, 0.0, 1.0));
}

// The blue-to-red stretch of Turbo used for strain (its dark-violet and dark-red ends are left
// out).
constexpr double kRestT = 0.10;
constexpr double kLimitT = 0.85;

}  // namespace

Rgb turbo(double t) {
  const double x = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 1.0;
  return {horner(kRed, x), horner(kGreen, x), horner(kBlue, x)};
}

Rgb strain_colour(double strain, double strain_limit) {
  // A NaN strain (a blown-up step) shows as the limit colour rather than as rest.
  double s = 1.0;
  if (std::isfinite(strain) && strain_limit > 0.0) s = std::clamp(strain / strain_limit, 0.0, 1.0);
  return turbo(kRestT + (kLimitT - kRestT) * s);
}

std::vector<double> node_strain_from_springs(std::span<const Edge> springs,
                                             std::span<const double> spring_strain,
                                             std::size_t node_count) {
  std::vector<double> node(node_count, 0.0);
  std::vector<bool> touched(node_count, false);
  const std::size_t n = std::min(springs.size(), spring_strain.size());
  for (std::size_t s = 0; s < n; ++s) {
    for (const std::int32_t v : springs[s]) {
      if (v < 0 || static_cast<std::size_t>(v) >= node_count) continue;
      const auto i = static_cast<std::size_t>(v);
      node[i] = touched[i] ? std::max(node[i], spring_strain[s]) : spring_strain[s];
      touched[i] = true;
    }
  }
  return node;
}

StrainMeasure strain_measure_of(const Scene& scene) {
  return scene.body.material ? StrainMeasure::kPrincipal : StrainMeasure::kSpring;
}

double strain_limit_of(const Scene& scene) {
  return strain_measure_of(scene) == StrainMeasure::kPrincipal
             ? scene.constraints.max_principal_strain
             : scene.constraints.max_spring_strain;
}

const char* strain_title(StrainMeasure measure) {
  return measure == StrainMeasure::kPrincipal ? "principal strain" : "strain";
}

std::vector<double> node_strain_from_faces(std::span<const Face> faces,
                                           std::span<const double> face_strain,
                                           std::size_t node_count) {
  std::vector<double> node(node_count, 0.0);
  std::vector<bool> touched(node_count, false);
  const std::size_t n = std::min(faces.size(), face_strain.size());
  for (std::size_t f = 0; f < n; ++f) {
    for (const std::int32_t v : faces[f]) {
      if (v < 0 || static_cast<std::size_t>(v) >= node_count) continue;
      const auto i = static_cast<std::size_t>(v);
      // A NaN stays visible: std::max would drop it in favour of a finite neighbour.
      const bool worse = !touched[i] || std::isnan(face_strain[f]) || face_strain[f] > node[i];
      if (worse && !std::isnan(node[i])) node[i] = face_strain[f];
      touched[i] = true;
    }
  }
  return node;
}

}  // namespace softplan::render
