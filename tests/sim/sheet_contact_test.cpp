// A two-sided sheet (an open mesh: a square of two triangles) stops the ball from either side.
// A one-sided face would let a ball coming from behind through (the sweep only catches
// front-to-back crossings of a solid's face) or push its nodes through to the front (behind a
// solid's face the distance is negative and the normal points to the front), so the throws from
// behind are the cases that fail for a sheet treated as one-sided. Every throw is made from both
// sides with the same numbers: a sheet must not care which way its triangles are wound.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include "geometry/measures.hpp"
#include "sim_test_support.hpp"

namespace softplan::test {
namespace {

constexpr double kBallRadius = 0.1;

// The square x = 0, |y|, |z| <= 1, wound so that its normal is +x (the front).
Obstacle sheet() {
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.name = "sheet";
  o.mesh.vertices = {{0.0, -1.0, -1.0}, {0.0, 1.0, -1.0}, {0.0, 1.0, 1.0}, {0.0, -1.0, 1.0}};
  o.mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  return o;
}

struct Throw {
  double side;   // +1: from the front (+x), −1: from behind
  double speed;  // m/s toward the sheet
};

struct Outcome {
  double worst = std::numeric_limits<double>::infinity();  // min over steps, nodes of side·x
  double final_centroid = 0.0;                             // side·x of the mass centroid
  double final_velocity = 0.0;                             // side·v_x of the mean velocity
  int contact_steps = 0;
  bool stable = true;
  std::string status;
};

Outcome throw_at_sheet(const Throw& t, double seconds) {
  Scene scene = empty_scene();  // no gravity, no drag
  scene.obstacles = {sheet()};
  scene.body.stiffness = 100.0;
  scene.body.gas_amount = 1.0;
  scene.body.velocity = {-t.side * t.speed, 0.0, 0.0};
  // Off the sheet's centre and its diagonal; 0.3 m from the sheet, 0.2 m from the surface.
  const Vec3 start{t.side * 0.3, 0.2, -0.1};
  auto sim = make_native(scene, icosphere_model(scene, 2, kBallRadius, start));
  Outcome out;
  if (!sim) {
    out.stable = false;
    return out;
  }
  const double dt = 1.0 / 600.0;
  const int steps = static_cast<int>(seconds / dt);
  for (int n = 0; n < steps; ++n) {
    if (!sim->step(dt).ok()) {
      out.stable = false;
      break;
    }
    if (sim->last_stats().contact_count > 0) ++out.contact_steps;
    for (const Vec3& p : sim->positions()) out.worst = std::min(out.worst, t.side * p.x);
  }
  out.status = sim->status().message;
  out.final_centroid = t.side * mass_centroid(sim->model(), sim->positions()).x;
  Vec3 momentum;
  double mass = 0.0;
  for (std::size_t i = 0; i < sim->velocities().size(); ++i) {
    momentum += sim->velocities()[i] * sim->model().masses[i];
    mass += sim->model().masses[i];
  }
  out.final_velocity = t.side * momentum.x / mass;
  return out;
}

void expect_stays_on_its_side(const Throw& t) {
  SCOPED_TRACE(std::string(t.side > 0 ? "from the front" : "from behind") + " at " +
               std::to_string(t.speed) + " m/s");
  // Unimpeded, the ball would travel 0.6·speed m: well through the sheet.
  const double seconds = 0.6;
  ASSERT_GT(t.speed * seconds, 0.3 + 2.0 * kBallRadius);
  const Outcome o = throw_at_sheet(t, seconds);
  std::printf(
      "sheet, side %+.0f, %.0f m/s: worst node %.5f, centroid %.4f, velocity %.3f, "
      "contact steps %d\n",
      t.side, t.speed, o.worst, o.final_centroid, o.final_velocity, o.contact_steps);
  ASSERT_TRUE(o.stable) << o.status;
  EXPECT_GT(o.contact_steps, 0) << "the ball reached the sheet";
  // No node ever got beyond the contact margin (5 mm) to the far side.
  EXPECT_GT(o.worst, -0.005);
  // The body stays on its side: its centroid at least half a radius away from the sheet, and
  // it is no longer moving toward the sheet (it stopped against it or bounced back).
  EXPECT_GT(o.final_centroid, 0.5 * kBallRadius);
  EXPECT_GT(o.final_velocity, -0.05 * t.speed);
}

TEST(SheetContact, TheSheetIsTwoSided) {
  const ObstacleField field({sheet()});
  ASSERT_EQ(field.mesh_faces().size(), 2u);
  EXPECT_TRUE(field.face_is_two_sided(0));
  EXPECT_TRUE(field.face_is_two_sided(1));
}

TEST(SheetContact, SlowBallFromTheFrontStaysInFront) { expect_stays_on_its_side({+1.0, 2.0}); }

TEST(SheetContact, SlowBallFromBehindStaysBehind) { expect_stays_on_its_side({-1.0, 2.0}); }

// One step at 15 m/s travels 2.5 cm, five times the margin: only the sweep stops the nodes.
TEST(SheetContact, FastBallFromTheFrontStaysInFront) { expect_stays_on_its_side({+1.0, 15.0}); }

TEST(SheetContact, FastBallFromBehindStaysBehind) { expect_stays_on_its_side({-1.0, 15.0}); }

// At 20 m/s and dt = 1/600 s a step is exactly 1/30 m, so the ball's equator node, 0.3 m away,
// lands exactly on the sheet's plane at its ninth step (0.3 − 9/30 = 0 in floating point). Round
// numbers like these are what scene files hold. Landing on the plane is no crossing for the
// sweep; the contact must then still push the node back to the side it came from.
TEST(SheetContact, NodeLandingOnTheSheetFromTheFrontStaysInFront) {
  expect_stays_on_its_side({+1.0, 20.0});
}

TEST(SheetContact, NodeLandingOnTheSheetFromBehindStaysBehind) {
  expect_stays_on_its_side({-1.0, 20.0});
}

}  // namespace
}  // namespace softplan::test
