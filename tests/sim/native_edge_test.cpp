// Edge-edge contact: a long, coarse body draped over a box's ridge. No vertex lies over the ridge,
// so vertex contacts alone let the ridge cut through the body between vertices.

#include <gtest/gtest.h>

#include <cstdio>

#include "geometry/closest_point.hpp"
#include "sim_test_support.hpp"

namespace softplan::test {
namespace {

// A 1 × 1 × 2 m box turned 45° about z: its top edge is a ridge along z at x = 0, y = √½.
Obstacle ridge_box() {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.name = "ridge";
  o.half_extents = {0.5, 0.5, 1.0};
  o.rotation = rotation_from_euler_deg({0.0, 0.0, 45.0});
  return o;
}

struct DrapeResult {
  int steps_with_edge_contacts = 0;
  bool ridge_crossed_the_body = false;
  double final_centroid_y = 0.0;
};

DrapeResult drape(bool edge_contacts) {
  Scene scene = empty_scene();
  scene.world.gravity = {0.0, -9.81, 0.0};
  scene.obstacles = {ridge_box()};
  scene.body.mass = 0.2;
  scene.body.stiffness = 20.0;
  scene.body.gas_amount = 0.05;
  scene.simulation.drag = 2.0;
  scene.simulation.edge_contacts = edge_contacts;
  const double ridge_y = std::sqrt(0.5);
  // A level-1 ellipsoid (42 nodes) 2 m long and 0.2 m thick, shifted along x so that the ridge
  // passes between two rings of nodes.
  TriMesh mesh = make_ellipsoid(1, {1.0, 0.1, 0.1});
  translate_mesh(mesh, {0.16, ridge_y + 0.12, 0.0});
  auto sim = make_native(scene, build_soft_body_model(mesh, scene.body));
  const Vec3 ridge_a{0.0, ridge_y, -1.0};
  const Vec3 ridge_b{0.0, ridge_y, 1.0};
  DrapeResult out;
  for (int n = 0; n < 1500; ++n) {
    if (!sim->step(1e-3).ok()) {
      ADD_FAILURE() << sim->status().message;
      break;
    }
    if (sim->last_stats().edge_contact_count > 0) ++out.steps_with_edge_contacts;
    const auto x = sim->positions();
    for (const Face& f : sim->model().faces) {
      if (segment_triangle_intersection(ridge_a, ridge_b, x[f[0]], x[f[1]], x[f[2]])) {
        out.ridge_crossed_the_body = true;
      }
    }
  }
  out.final_centroid_y = mass_centroid(sim->model(), sim->positions()).y;
  return out;
}

TEST(EdgeContact, RidgeDoesNotPassThroughADrapedBody) {
  const DrapeResult with_edges = drape(true);
  const DrapeResult without = drape(false);
  std::printf("edge contacts on: %d steps with edge contacts, crossed %d, centroid y %.3f\n",
              with_edges.steps_with_edge_contacts, with_edges.ridge_crossed_the_body ? 1 : 0,
              with_edges.final_centroid_y);
  std::printf("edge contacts off: crossed %d, centroid y %.3f\n",
              without.ridge_crossed_the_body ? 1 : 0, without.final_centroid_y);
  EXPECT_GT(with_edges.steps_with_edge_contacts, 100);
  EXPECT_FALSE(with_edges.ridge_crossed_the_body);
  // The control: vertex contacts alone let the ridge cut into the body.
  EXPECT_TRUE(without.ridge_crossed_the_body);
  EXPECT_EQ(without.steps_with_edge_contacts, 0);
}

}  // namespace
}  // namespace softplan::test
