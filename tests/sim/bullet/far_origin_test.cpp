// The Bullet backend far from the origin: the backend builds its Bullet world
// relative to a floating origin (src/sim/bullet/local_frame.hpp), so a body dropped onto an
// obstacle 1e6 m out follows the same trajectory as at the origin, to the rounding of the
// scene's own coordinates there (a double keeps ~1.2e-10 m at 1e6 m).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "geometry/generators.hpp"
#include "sim/bullet/bullet_test_support.hpp"
#include "sim/bullet/local_frame.hpp"

namespace softplan {
namespace {

using testing::centroid;
using testing::empty_scene;
using testing::make_bullet;

// A 162-node ball dropped from 0.3 m above the top of `kind` (plane, box, sphere or mesh), the
// whole scene moved by (by, by, by).
Scene drop_scene(ObstacleKind kind, double by) {
  Scene scene = empty_scene(2, 0.5);
  scene.world.gravity = {0, -9.81, 0};
  const Vec3 shift{by, by, by};
  scene.world.bounds = {Vec3{-2, -1, -2} + shift, Vec3{2, 3, 2} + shift};
  Obstacle o;
  o.kind = kind;
  switch (kind) {
    case ObstacleKind::kPlane:
      o.normal = {0, 1, 0};
      o.offset = by;  // n̂·shift
      break;
    case ObstacleKind::kBox:
      o.center = Vec3{0, -0.25, 0} + shift;
      o.half_extents = {1.0, 0.25, 1.0};
      break;
    case ObstacleKind::kSphere:
      o.center = Vec3{0, -1.0, 0} + shift;
      o.radius = 1.0;
      break;
    case ObstacleKind::kMesh:
      o.mesh = make_box({1.0, 0.25, 1.0});
      translate_mesh(o.mesh, Vec3{0, -0.25, 0} + shift);
      break;
  }
  scene.obstacles.push_back(o);
  scene.body.position = Vec3{0, 0.8, 0} + shift;
  return scene;
}

// Largest distance of a node from its place in the run at the origin (shift taken back), m.
double largest_gap(const Simulator& near, const Simulator& far, double by) {
  double gap = 0.0;
  for (std::size_t i = 0; i < near.positions().size(); ++i) {
    const Vec3 back = far.positions()[i] - Vec3{by, by, by};
    gap = std::max(gap, norm(back - near.positions()[i]));
  }
  return gap;
}

TEST(BulletFarFromOrigin, FrameOriginIsZeroNearTheOriginAndWholeFarAway) {
  EXPECT_FALSE(bullet::LocalFrame::for_bounds({{-2, -0.5, -2}, {2, 3, 2}}).shifted());
  EXPECT_FALSE(bullet::LocalFrame::for_bounds({{500, 500, 500}, {510, 510, 510}}).shifted());
  const bullet::LocalFrame far =
      bullet::LocalFrame::for_bounds({{1e6 - 2, 1e6 - 1, 1e6 - 2}, {1e6 + 2, 1e6 + 3, 1e6 + 2}});
  EXPECT_EQ(far.origin(), (Vec3{1000448, 1000448, 1000448}));  // 977 · 1024
  // Whole numbers: a world point goes to the frame and back exactly where it can.
  const Vec3 p{1e6 + 0.25, 1e6 - 0.5, 1e6 + 0.125};
  EXPECT_EQ(far.to_world(far.to_local(p)), p);
  EXPECT_DOUBLE_EQ(far.plane_offset({0, 1, 0}, 1e6), 1e6 - 1000448);
  // Non-finite bounds keep the world's origin.
  EXPECT_FALSE(bullet::LocalFrame::for_bounds({{-INFINITY, 0, 0}, {INFINITY, 1, 1}}).shifted());
}

// The reported class: at 1e6 m the body fell through the plane (the box standing for it sat
// around the world origin, kilometres away). Now each step of the fall and of the first 29 steps
// in contact (the body touches at step 146) stays within 1e-6 m of the run at the origin, with the
// same contacts. Measured (162 nodes, dt 1/600 s): 1.9e-10 m through the fall (the rounding of
// the scene's coordinates at 1e6 m), 4e-8 m at step 175. In contact Bullet's solve amplifies any
// difference by about 1.4 per step, the origin's own too: a 1e-16 m nudge of the start at the
// origin grows to 1.4e-8 m by step 200 and to 8e-4 m by step 250, so the bound holds for a
// window, not for the whole run. Afterwards the body rests on the obstacle far out as at home.
TEST(BulletFarFromOrigin, DropFollowsTheSameTrajectoryAt1e6) {
  constexpr double kBy = 1e6;
  constexpr double kDt = 1.0 / 600.0;
  constexpr int kSameSteps = 175;
  constexpr int kSteps = 600;
  for (const ObstacleKind kind :
       {ObstacleKind::kPlane, ObstacleKind::kBox, ObstacleKind::kSphere, ObstacleKind::kMesh}) {
    SCOPED_TRACE(static_cast<int>(kind));
    auto near = make_bullet(drop_scene(kind, 0.0));
    auto far = make_bullet(drop_scene(kind, kBy));
    ASSERT_TRUE(near && far);
    double worst = largest_gap(*near, *far, kBy);
    int contacts = 0;
    for (int k = 0; k < kSameSteps; ++k) {
      near->step(kDt);
      far->step(kDt);
      ASSERT_TRUE(near->status().ok() && far->status().ok()) << "step " << k;
      worst = std::max(worst, largest_gap(*near, *far, kBy));
      contacts = std::max(contacts, far->last_stats().contact_count);
      ASSERT_EQ(far->last_stats().contact_count, near->last_stats().contact_count) << "step " << k;
    }
    std::printf("kind %d: largest node gap over %d steps %.3g m\n", static_cast<int>(kind),
                kSameSteps, worst);
    EXPECT_LT(worst, 1e-6);
    EXPECT_GT(contacts, 0);  // it landed (and did not fall through)
    for (int k = kSameSteps; k < kSteps && far->status().ok(); ++k) far->step(kDt);
    ASSERT_TRUE(far->status().ok());
    EXPECT_GT(centroid(*far).y - kBy, 0.2);
    EXPECT_LT(far->last_stats().max_penetration, 0.02);
  }
}

// A plane under a scene a few hundred metres out (the frame's origin stays at 0 there) holds the
// body too: the box standing for it is centred under the scene, not under the origin.
TEST(BulletFarFromOrigin, PlaneHoldsTheBodyHundredsOfMetresOut) {
  for (const double by : {300.0, 500.0, -700.0}) {
    SCOPED_TRACE(by);
    auto sim = make_bullet(drop_scene(ObstacleKind::kPlane, by));
    ASSERT_TRUE(sim);
    for (int k = 0; k < 900 && sim->status().ok(); ++k) sim->step(1.0 / 600.0);
    ASSERT_TRUE(sim->status().ok());
    EXPECT_GT(centroid(*sim).y - by, 0.2);
    EXPECT_LT(sim->last_stats().max_penetration, 0.02);
  }
}

// A snapshot taken far out restores exactly (the frame's positions are kept, not recomputed from
// the world ones, which have lost their last bits).
TEST(BulletFarFromOrigin, SnapshotRestoresBitExactlyAt1e6) {
  auto sim = make_bullet(drop_scene(ObstacleKind::kPlane, 1e6));
  ASSERT_TRUE(sim);
  const double dt = 1.0 / 600.0;
  for (int k = 0; k < 200; ++k) sim->step(dt);
  ASSERT_GT(sim->last_stats().contact_count, 0);
  const SimSnapshot snap = sim->snapshot();
  for (int k = 0; k < 100; ++k) sim->step(dt);
  const std::vector<Vec3> first(sim->positions().begin(), sim->positions().end());
  ASSERT_TRUE(sim->restore(snap).ok());
  for (int k = 0; k < 100; ++k) sim->step(dt);
  for (std::size_t i = 0; i < first.size(); ++i) ASSERT_EQ(sim->positions()[i], first[i]) << i;
}

}  // namespace
}  // namespace softplan
