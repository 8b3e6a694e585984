// A volumetric body in the run layer: the scene's element limits reach the material monitor
// (material_limits), a segment that strains an element past constraints.max_principal_strain
// fails with that constraint (its edge goes, the loop replans), and report.json's `body` says
// what ran: the kind, the element count and, for a volumetric body, the worst elements and where
// (a pressure body's report has the kind only). Runs the native FEM on a 27-node block.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "run/run_test_support.hpp"
#include "run/step_watch.hpp"
#include "sim/material_monitor.hpp"
#include "softplan/run/report_json.hpp"

namespace softplan::run {
namespace {

TEST(VolumetricRunTest, MaterialLimitsCarryTheElementLimits) {
  ConstraintSettings c;
  c.max_spring_strain = 0.3;
  c.min_volume_ratio = 0.6;
  c.max_principal_strain = 0.15;
  c.min_element_volume_ratio = 0.35;
  const MaterialLimits limits = material_limits(c);
  EXPECT_EQ(limits.max_spring_strain, 0.3);
  EXPECT_EQ(limits.min_volume_ratio, 0.6);
  EXPECT_EQ(limits.max_principal_strain, 0.15);
  EXPECT_EQ(limits.min_element_volume_ratio, 0.35);

  MaterialReading reading;  // a volumetric body's reading, within every limit
  reading.worst_element = 4;
  reading.smallest_element = 2;
  reading.max_principal_strain = 0.14;
  reading.min_element_volume_ratio = 0.36;
  EXPECT_EQ(check_material(reading, limits), MaterialViolation::kNone);
  reading.max_principal_strain = 0.16;
  EXPECT_EQ(check_material(reading, limits), MaterialViolation::kPrincipalStrain);
  reading.min_element_volume_ratio = 0.34;  // an element's volume first
  EXPECT_EQ(check_material(reading, limits), MaterialViolation::kElementVolume);
  reading.max_principal_strain = std::nan("");
  reading.min_element_volume_ratio = 0.5;
  EXPECT_EQ(check_material(reading, limits), MaterialViolation::kPrincipalStrain);
}

// A 0.4 m stiff cube (27 nodes, 48 tets) pushed at a 0.3 m slot: it would have to give 25%,
// the limit is 10%.
const char* const kStiffBlock = R"(softplan: 1
world:
  bounds: {min: [-2.0, -1.0, -1.0], max: [2.0, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]
obstacles:
  - {type: box, name: lower_slab, center: [0.0, -0.66, 0.0], half_extents: [0.1, 0.51, 1.2]}
  - {type: box, name: upper_slab, center: [0.0, 0.66, 0.0], half_extents: [0.1, 0.51, 1.2]}
body:
  mesh: {type: tet_box, size: [0.4, 0.4, 0.4], resolution: 2}
  material: {model: corotated, youngs_modulus: 2.0e5, poisson_ratio: 0.3, density: 1000,
             damping: 0.01}
  friction: 0.0
task: {start: [-0.7, 0.0, 0.0], goal: [0.7, 0.0, 0.0], goal_tolerance: 0.1}
planner: {type: prm, clearance: 0.1, max_replans: 2}
follower: {type: hybrid, speed: 0.5, force: 500.0}
simulation: {dt: auto, max_time: 20.0}
constraints: {max_principal_strain: 0.1, min_element_volume_ratio: 0.5}
)";

TEST(VolumetricRunTest, AnElementPastMaxPrincipalStrainFailsTheSegment) {
  Result<Scene> scene = load_scene_from_string(kStiffBlock, "stiff_block_test.yaml");
  ASSERT_TRUE(scene.ok()) << scene.diagnostics().front().to_string();
  RunContext context = test::make_context(scene.value());
  const RunResult r = run_planning(context);
  ASSERT_TRUE(r.planning.has_value());
  EXPECT_EQ(r.outcome, RunOutcome::kReplanBudget) << r.message;
  ASSERT_EQ(r.planning->removed_edges.size(), 3U);  // max_replans 2: the third failure ends it
  for (const RemovedEdge& e : r.planning->removed_edges) {
    EXPECT_EQ(e.constraint, BrokenConstraint::kMaxPrincipalStrain);
    EXPECT_EQ(e.limit, 0.1);
    EXPECT_GT(e.value, 0.1);
    EXPECT_LT(e.value, 0.2);  // caught in the step that crossed the limit, not later
    // Where the block meets the slabs' faces (x = -0.1): its centroid within a block of them.
    EXPECT_LT(e.where.x, 0.1);
    EXPECT_GT(e.where.x, -0.7);
  }
  EXPECT_EQ(r.planning->replans, 3);
  ASSERT_TRUE(r.failure.has_value());
  EXPECT_EQ(r.failure->removed_principal_strain, 3);
  EXPECT_EQ(r.failure->removed_element_volume, 0);
  // The run's worst element is at least the worst a failed segment saw.
  EXPECT_EQ(r.elements, 48U);
  EXPECT_GE(r.stats.max_principal_strain.value, r.planning->removed_edges.front().value);
  EXPECT_GE(r.stats.max_principal_strain.element, 0);
  EXPECT_LT(r.stats.max_principal_strain.element, 48);
  EXPECT_GT(r.stats.max_principal_strain.time, 0.0);
  EXPECT_LE(r.stats.max_principal_strain.time, r.stats.sim_seconds);
  EXPECT_LT(r.stats.min_element_volume_ratio.value, 1.0);
  EXPECT_GE(r.stats.min_element_volume_ratio.element, 0);

  const nlohmann::json j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["schema_version"], kReportSchemaVersion);
  EXPECT_EQ(j["body"]["kind"], "volumetric");
  EXPECT_EQ(j["body"]["elements"], 48);
  const nlohmann::json& worst = j["body"]["max_principal_strain"];
  EXPECT_DOUBLE_EQ(worst["value"].get<double>(), r.stats.max_principal_strain.value);
  EXPECT_EQ(worst["where"]["element"], r.stats.max_principal_strain.element);
  EXPECT_DOUBLE_EQ(worst["where"]["position"][0].get<double>(),
                   r.stats.max_principal_strain.where.x);
  EXPECT_DOUBLE_EQ(worst["where"]["time"].get<double>(), r.stats.max_principal_strain.time);
  EXPECT_DOUBLE_EQ(j["body"]["min_element_volume_ratio"]["value"].get<double>(),
                   r.stats.min_element_volume_ratio.value);
  EXPECT_EQ(j["removed_edges"][0]["constraint"], "max_principal_strain");
  EXPECT_EQ(j["failure"]["failures_by_constraint"]["max_principal_strain"], 3);
  EXPECT_EQ(j["limits"]["max_principal_strain"], 0.1);
  EXPECT_EQ(j["limits"]["min_element_volume_ratio"], 0.5);
}

TEST(VolumetricRunTest, APressureBodysReportSaysPressureOnly) {
  RunContext context = test::make_context(test::drop_scene(1e-3, 0.01));
  const RunResult r = run_free(context);
  EXPECT_EQ(r.elements, 0U);
  const nlohmann::json j = nlohmann::json::parse(report_json(r));
  EXPECT_EQ(j["body"], nlohmann::json({{"kind", "pressure"}, {"elements", 0}}));
}

}  // namespace
}  // namespace softplan::run
