#include "geometry/measures.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/generators.hpp"

namespace softplan {
namespace {

TEST(Volume, UnitCubeIsOneAndTranslationInvariant) {
  TriMesh cube = make_box({0.5, 0.5, 0.5});
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-12);
  translate_mesh(cube, {123.25, -7.5, 40.0});
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-12);
  TriMesh sphere = make_icosphere(3, 1.0);
  const double v0 = signed_volume(sphere);
  translate_mesh(sphere, {3.0, -2.0, 5.0});
  EXPECT_NEAR(signed_volume(sphere), v0, 1e-12 * v0);
}

TEST(Volume, FlippedWindingIsNegative) {
  TriMesh cube = make_box({0.5, 0.5, 0.5});
  for (Face& f : cube.faces) std::swap(f[1], f[2]);
  EXPECT_NEAR(signed_volume(cube), -1.0, 1e-12);
}

TEST(BoundingEllipsoid, IsTheEllipsoidInscribedInTheBoundingBox) {
  // For a cube of side 2 the inscribed ellipsoid is the unit sphere.
  const TriMesh cube = make_box({1.0, 1.0, 1.0});
  EXPECT_NEAR(bounding_ellipsoid_volume(cube.vertices), 4.0 / 3.0 * M_PI, 1e-12);
}

TEST(Area, CrossProductOfARightTriangle) {
  EXPECT_DOUBLE_EQ(triangle_area({0, 0, 0}, {3, 0, 0}, {0, 4, 0}), 6.0);
  const Vec3 n = triangle_normal({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  EXPECT_EQ(n, (Vec3{0, 0, 1}));  // CCW seen from +z
  EXPECT_EQ(triangle_normal({0, 0, 0}, {1, 0, 0}, {2, 0, 0}), Vec3{});
}

// Needle triangles given by exact double side lengths. The references are the exact areas of
// those inputs, computed with 60-digit decimal arithmetic (Python's decimal module). Naive Heron
// subtracts nearly equal numbers and loses most digits; Kahan's ordering keeps them.
TEST(Area, StableHeronIsAccurateOnNeedlesWhereNaiveHeronFails) {
  struct Needle {
    double a, b, c, area;
  };
  const Needle needles[] = {
      {100000.0, 99999.99979, 0.00029, 10.000000077021038323},  // Kahan's example, aspect 5e8
      {1.0, 1.0 - 0x1p-27, 0x1p-27 + 0x1p-52, 9.0949470516105997013e-13},  // aspect 5e11
  };
  for (const Needle& n : needles) {
    const double stable = triangle_area_heron_stable(n.a, n.b, n.c);
    const double naive = triangle_area_heron_naive(n.a, n.b, n.c);
    EXPECT_NEAR(stable / n.area, 1.0, 1e-12) << n.a << " " << n.b << " " << n.c;
    EXPECT_GT(std::abs(naive / n.area - 1.0), 1e3 * std::abs(stable / n.area - 1.0) + 1e-9)
        << "naive Heron unexpectedly accurate";
  }
}

// A needle given by coordinates whose side lengths are exact integers (two Pythagorean triangles
// (k²−1, 2k, k²+1) back to back; k = 6.7e7, aspect ≈ k): the stable formula reproduces the
// cross-product area. (With side lengths computed by sqrt the inputs themselves carry the error,
// which is why the failure of naive Heron is shown on exact side lengths above.)
TEST(Area, StableHeronMatchesCrossProductOnACoordinateNeedle) {
  const double k = 67108864.0;  // 2^26
  const double m = k * k - 1.0;
  const Vec3 a{0, 0, 0}, b{2 * m, 0, 0}, c{m, 2 * k, 0};
  const double reference = triangle_area(a, b, c);
  EXPECT_EQ(norm(c - a), k * k + 1.0);  // exact inputs
  EXPECT_NEAR(triangle_area_heron_stable(norm(b - c), norm(c - a), norm(a - b)) / reference, 1.0,
              1e-14);
}

TEST(Area, HeronVariantsAgreeOnOrdinaryTriangles) {
  EXPECT_NEAR(triangle_area_heron_stable(3, 4, 5), 6.0, 1e-14);
  EXPECT_NEAR(triangle_area_heron_naive(3, 4, 5), 6.0, 1e-14);
  EXPECT_NEAR(triangle_area_heron_stable(5, 3, 4), 6.0, 1e-14);  // side order does not matter
}

}  // namespace
}  // namespace softplan
