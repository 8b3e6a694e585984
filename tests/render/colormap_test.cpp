#include "softplan/render/colormap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "render/gl_test_support.hpp"

namespace softplan::render {
namespace {

using testing::hue_deg;

TEST(Colormap, RestIsBlueAndTheLimitIsRed) {
  const Rgb rest = strain_colour(0.0, 0.5);
  const Rgb limit = strain_colour(0.5, 0.5);
  EXPECT_GT(rest.b, rest.r + 0.4F);
  EXPECT_GT(rest.b, rest.g + 0.4F);
  EXPECT_GT(limit.r, limit.g + 0.4F);
  EXPECT_GT(limit.r, limit.b + 0.4F);
  // Published Turbo values at t = 0.10 and 0.85 (the polynomial fit is good to ≈ 0.01).
  EXPECT_NEAR(rest.r, 0.288, 0.01);
  EXPECT_NEAR(rest.b, 0.867, 0.01);
  EXPECT_NEAR(limit.r, 0.851, 0.01);
  EXPECT_NEAR(limit.g, 0.232, 0.01);
}

TEST(Colormap, HueFallsMonotonicallyFromBlueToRed) {
  double previous = 361.0;
  for (int i = 0; i <= 100; ++i) {
    const Rgb c = strain_colour(0.5 * i / 100.0, 0.5);
    const double h = hue_deg(c.r, c.g, c.b);
    EXPECT_LT(h, previous) << "at s = " << i / 100.0;
    previous = h;
    for (const float v : {c.r, c.g, c.b}) {
      EXPECT_GE(v, 0.0F);
      EXPECT_LE(v, 1.0F);
    }
  }
}

TEST(Colormap, ClampsCompressionOverstretchAndNonFinite) {
  const Rgb rest = strain_colour(0.0, 0.5);
  const Rgb limit = strain_colour(0.5, 0.5);
  const Rgb compressed = strain_colour(-0.3, 0.5);
  const Rgb over = strain_colour(2.0, 0.5);
  const Rgb nan = strain_colour(std::nan(""), 0.5);
  EXPECT_EQ(compressed.b, rest.b);
  EXPECT_EQ(over.r, limit.r);
  EXPECT_EQ(nan.r, limit.r);  // a blown-up strain must not look like rest
}

TEST(Colormap, NodeStrainIsTheWorstIncidentSpring) {
  const std::vector<Edge> springs{{0, 1}, {1, 2}, {0, 2}, {2, 9}};  // 9 is out of range
  const std::vector<double> strain{0.1, -0.2, 0.3, 5.0};
  const std::vector<double> node = node_strain_from_springs(springs, strain, 4);
  ASSERT_EQ(node.size(), 4U);
  EXPECT_DOUBLE_EQ(node[0], 0.3);
  EXPECT_DOUBLE_EQ(node[1], 0.1);
  EXPECT_DOUBLE_EQ(node[2], 5.0);  // the spring to 9 still belongs to node 2
  EXPECT_DOUBLE_EQ(node[3], 0.0);  // no springs
  const std::vector<double> only_compressed =
      node_strain_from_springs(std::vector<Edge>{{0, 1}}, std::vector<double>{-0.2}, 2);
  EXPECT_DOUBLE_EQ(only_compressed[0], -0.2);
}

TEST(Colormap, NodeStrainFromFacesIsTheWorstIncidentFace) {
  // Two triangles sharing the edge 1-2, a third reaching past the nodes, node 4 on none.
  const std::vector<Face> faces{{0, 1, 2}, {1, 3, 2}, {2, 3, 9}};
  const std::vector<double> strain{0.1, 0.4, 0.2};
  const std::vector<double> node = node_strain_from_faces(faces, strain, 5);
  ASSERT_EQ(node.size(), 5U);
  EXPECT_DOUBLE_EQ(node[0], 0.1);
  EXPECT_DOUBLE_EQ(node[1], 0.4);
  EXPECT_DOUBLE_EQ(node[2], 0.4);
  EXPECT_DOUBLE_EQ(node[3], 0.4);
  EXPECT_DOUBLE_EQ(node[4], 0.0);  // an interior node: on no face
  // A NaN (a blown-up element) stays visible whatever its neighbours say.
  const std::vector<double> blown{std::nan(""), 0.4, 0.2};
  const std::vector<double> nan_node = node_strain_from_faces(faces, blown, 5);
  EXPECT_TRUE(std::isnan(nan_node[0]) && std::isnan(nan_node[1]) && std::isnan(nan_node[2]));
  EXPECT_DOUBLE_EQ(nan_node[3], 0.4);
}

}  // namespace
}  // namespace softplan::render
