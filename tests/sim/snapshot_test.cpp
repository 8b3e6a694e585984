// Typed snapshots: a snapshot knows its backend and model; restoring a foreign or mismatched one
// is an error value that leaves the simulator untouched, on both backends.

#include <gtest/gtest.h>

#include <string>

#include "geometry/generators.hpp"
#include "sim/simulator_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

Scene ball_scene(double radius) {
  Scene scene;
  scene.source_path = "<snapshot test>";
  scene.body.mesh = make_icosphere(2, radius);
  scene.body.position = {0.0, 1.0, 0.0};
  return scene;
}

std::unique_ptr<Simulator> make(const std::string& backend, const Scene& scene) {
  Result<std::unique_ptr<Simulator>> sim = make_scene_simulator(backend, scene);
  EXPECT_TRUE(sim.ok());
  return sim.ok() ? std::move(sim).value() : nullptr;
}

class SnapshotTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SnapshotTest, TaggedWithBackendAndModel) {
  const auto sim = make(GetParam(), ball_scene(0.5));
  ASSERT_NE(sim, nullptr);
  const SimSnapshot snap = sim->snapshot();
  EXPECT_EQ(snap.backend, GetParam());
  EXPECT_EQ(snap.model_fingerprint, model_fingerprint(sim->model()));
  EXPECT_NE(snap.backend_data, nullptr);
}

TEST_P(SnapshotTest, RestoresIntoAnotherSimulatorOfTheSameModel) {
  const Scene scene = ball_scene(0.5);
  const auto a = make(GetParam(), scene);
  const auto b = make(GetParam(), scene);
  for (int i = 0; i < 20; ++i) a->step(1e-3);
  ASSERT_TRUE(b->restore(a->snapshot()).ok());
  EXPECT_EQ(b->time(), a->time());
  for (int i = 0; i < 20; ++i) {
    a->step(1e-3);
    b->step(1e-3);
  }
  for (std::size_t k = 0; k < a->positions().size(); ++k)
    ASSERT_EQ(a->positions()[k], b->positions()[k]) << "node " << k;
}

TEST_P(SnapshotTest, RefusesAnotherModelAndLeavesTheStateAlone) {
  const auto sim = make(GetParam(), ball_scene(0.5));
  const auto other = make(GetParam(), ball_scene(0.4));  // same node count, other rest shape
  ASSERT_EQ(sim->model().node_count(), other->model().node_count());
  for (int i = 0; i < 5; ++i) sim->step(1e-3);
  const Vec3 before = sim->positions()[0];
  const SnapshotCheck check = sim->restore(other->snapshot());
  EXPECT_FALSE(check.ok());
  EXPECT_NE(check.message.find("another body model"), std::string::npos) << check.message;
  EXPECT_EQ(sim->positions()[0], before);
  EXPECT_EQ(sim->step_count(), 5);
}

TEST_P(SnapshotTest, RefusesAnotherBackend) {
  const std::string foreign = GetParam() == "native" ? "bullet" : "native";
  const Scene scene = ball_scene(0.5);
  const auto sim = make(GetParam(), scene);
  const SnapshotCheck check = sim->restore(make(foreign, scene)->snapshot());
  EXPECT_FALSE(check.ok());
  EXPECT_NE(check.message.find("`" + foreign + "` backend"), std::string::npos) << check.message;
}

TEST_P(SnapshotTest, RefusesATamperedSnapshot) {
  const auto sim = make(GetParam(), ball_scene(0.5));
  SimSnapshot wrong_size = sim->snapshot();
  wrong_size.state.positions.pop_back();
  EXPECT_NE(sim->restore(wrong_size).message.find("positions"), std::string::npos);
  SimSnapshot no_payload = sim->snapshot();
  no_payload.backend_data = nullptr;
  EXPECT_NE(sim->restore(no_payload).message.find("payload"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Backends, SnapshotTest, ::testing::Values("native", "bullet"),
                         [](const auto& param_info) { return param_info.param; });

TEST(ModelFingerprint, DiffersWithAnyParameter) {
  Scene scene = ball_scene(0.5);
  const Result<SoftBodyModel> a = build_soft_body_model(scene);
  scene.body.stiffness *= 1.0 + 1e-12;
  const Result<SoftBodyModel> b = build_soft_body_model(scene);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(model_fingerprint(a.value()), model_fingerprint(a.value()));
  EXPECT_NE(model_fingerprint(a.value()), model_fingerprint(b.value()));
}

}  // namespace
}  // namespace softplan
