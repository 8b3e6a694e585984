// The native backend under trapped floating-point exceptions: every test arms
// FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW (feenableexcept, glibc), so an operation that would
// silently make a NaN or inf (0/0, inf − inf, sqrt(−1), x/0, overflow) raises SIGFPE at the
// faulting instruction and kills the test, with a backtrace on stderr. The scenarios cover the
// backend's code paths: free fall, inflation, plane/box/sphere/mesh contacts with edge contacts
// and swept (continuous) contacts, the repulsion mode, the three integrators, the other volume
// and pressure rules, bending springs, external forces, the driven node, snapshots, the guard
// that stops a blow-up, and the shipped scenes. FE_UNDERFLOW and FE_INEXACT stay masked: they
// are harmless and routine.

#include <execinfo.h>
#include <fenv.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "geometry/generators.hpp"
#include "sim/material_monitor.hpp"
#include "sim/simulator_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/geometry/mat3.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

constexpr int kTrapped = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW;

// Names the exception and prints a backtrace, then lets the default action end the process with
// SIGFPE (the faulting instruction runs again once the handler returns).
void on_sigfpe(int /*signal*/, siginfo_t* info, void* /*context*/) {
  const char* what = "floating-point exception";
  switch (info->si_code) {
    case FPE_FLTINV:
      what = "FE_INVALID (an operation without a defined result: 0/0, inf-inf, sqrt(<0), NaN <)";
      break;
    case FPE_FLTDIV:
      what = "FE_DIVBYZERO (finite / 0)";
      break;
    case FPE_FLTOVF:
      what = "FE_OVERFLOW (a result too large for a double)";
      break;
    default:
      break;
  }
  const char* head = "\nSIGFPE trapped: ";
  (void)!write(STDERR_FILENO, head, std::strlen(head));
  (void)!write(STDERR_FILENO, what, std::strlen(what));
  (void)!write(STDERR_FILENO, "\n", 1);
  void* frames[64];
  backtrace_symbols_fd(frames, backtrace(frames, 64), STDERR_FILENO);
  std::signal(SIGFPE, SIG_DFL);
}

class FpTrap : public ::testing::Test {
 protected:
  void SetUp() override {
    struct sigaction action {};
    action.sa_sigaction = on_sigfpe;
    action.sa_flags = SA_SIGINFO;
    sigemptyset(&action.sa_mask);
    ASSERT_EQ(sigaction(SIGFPE, &action, nullptr), 0);
    std::feclearexcept(FE_ALL_EXCEPT);
    ASSERT_NE(feenableexcept(kTrapped), -1);
  }
  void TearDown() override { fedisableexcept(kTrapped); }
};

Scene base_scene() {
  Scene scene;
  scene.source_path = "<fp-trap>";
  scene.world.gravity = {0.0, -9.81, 0.0};
  scene.body.mass = 0.5;
  scene.body.stiffness = 500.0;
  scene.body.damping = 0.05;
  scene.body.gas_amount = 5.0;
  scene.simulation.dt = 1e-3;
  return scene;
}

Obstacle plane_obstacle() {
  Obstacle o;
  o.kind = ObstacleKind::kPlane;
  o.name = "floor";
  o.normal = {0, 1, 0};
  o.offset = 0.0;
  return o;
}

Obstacle box_obstacle() {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.name = "box";
  o.center = {0.1, -0.25, 0.0};
  o.half_extents = {0.5, 0.25, 0.5};
  o.rotation = rotation_from_euler_deg({0, 0, 12});
  return o;
}

Obstacle sphere_obstacle() {
  Obstacle o;
  o.kind = ObstacleKind::kSphere;
  o.name = "ball";
  o.center = {0.15, -0.6, 0.05};
  o.radius = 0.6;
  return o;
}

// An open mesh: a shallow roof of four triangles whose ridge runs along z at y = 0. A body
// landing on the ridge makes node-face, swept and edge-edge contacts (ridge edge against body
// edges).
Obstacle mesh_obstacle() {
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.name = "roof";
  o.mesh.vertices = {{-1, -0.1, -1}, {-1, -0.1, 1}, {0, 0, 1},
                     {0, 0, -1},     {1, -0.1, 1},  {1, -0.1, -1}};
  o.mesh.faces = {{0, 1, 2}, {0, 2, 3}, {3, 2, 4}, {3, 4, 5}};  // normals up
  return o;
}

// A closed box mesh (12 triangles) below the body. Until f389a1b the contact query took a far
// face of a closed mesh that had the node behind its plane for a deep contact and threw the body
// through the box in its first step (V/V0 < 0).
Obstacle closed_mesh_obstacle() {
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.name = "mesh_box";
  o.mesh = make_box({0.4, 0.2, 0.4});
  translate_mesh(o.mesh, {0.0, -0.6, 0.0});
  return o;
}

std::unique_ptr<Simulator> make_sim(const Scene& scene, int level, double radius,
                                    const Vec3& centre) {
  TriMesh mesh = make_icosphere(level, radius);
  translate_mesh(mesh, centre);
  Result<std::unique_ptr<Simulator>> made =
      make_simulator("native", scene, build_soft_body_model(mesh, scene.body));
  EXPECT_TRUE(made.ok());
  return made.ok() ? std::move(made).value() : nullptr;
}

// Steps `steps` times; every step must stay stable. Returns the contacts seen in total.
int run_stable(Simulator& sim, int steps, double dt) {
  int contacts = 0;
  for (int n = 0; n < steps; ++n) {
    const SimStatus& status = sim.step(dt);
    EXPECT_TRUE(status.ok()) << status.message;
    if (!status.ok()) break;
    contacts += sim.last_stats().contact_count + sim.last_stats().edge_contact_count;
  }
  return contacts;
}

const char* integrator_label(Integrator integrator) {
  switch (integrator) {
    case Integrator::kSemiImplicitEuler:
      return "SemiImplicitEuler";
    case Integrator::kRk4:
      return "Rk4";
    case Integrator::kImplicitEuler:
      return "ImplicitEuler";
  }
  return "Unknown";
}

class FpTrapIntegrator : public FpTrap, public ::testing::WithParamInterface<Integrator> {};

TEST_P(FpTrapIntegrator, FreeFall) {
  Scene scene = base_scene();
  scene.simulation.integrator = GetParam();
  auto sim = make_sim(scene, 2, 0.3, {0, 1, 0});
  ASSERT_TRUE(sim);
  run_stable(*sim, 300, scene.simulation.dt);
  EXPECT_LT(mass_centroid(sim->model(), sim->positions()).y, 1.0);  // it fell
}

TEST_P(FpTrapIntegrator, InflationFromRest) {
  Scene scene = base_scene();
  scene.world.gravity = {0, 0, 0};
  scene.body.gas_amount = 20.0;
  scene.simulation.integrator = GetParam();
  auto sim = make_sim(scene, 2, 0.3, {});
  ASSERT_TRUE(sim);
  run_stable(*sim, 400, scene.simulation.dt);
  EXPECT_GT(sim->last_stats().volume_ratio, 1.0);  // the gas inflated it
}

TEST_P(FpTrapIntegrator, DropOnEveryObstacleKind) {
  for (const Obstacle& obstacle : {plane_obstacle(), box_obstacle(), sphere_obstacle(),
                                   mesh_obstacle(), closed_mesh_obstacle()}) {
    SCOPED_TRACE(obstacle.name);
    Scene scene = base_scene();
    scene.obstacles = {obstacle};
    scene.simulation.integrator = GetParam();
    scene.body.velocity = {0.3, -1.0, 0.1};
    scene.body.friction = 0.6;
    scene.body.restitution = 0.2;
    auto sim = make_sim(scene, 2, 0.25, {0.03, 0.45, 0});
    ASSERT_TRUE(sim);
    EXPECT_GT(run_stable(*sim, 500, scene.simulation.dt), 0);  // it landed
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, FpTrapIntegrator,
                         ::testing::Values(Integrator::kSemiImplicitEuler, Integrator::kRk4,
                                           Integrator::kImplicitEuler),
                         [](const ::testing::TestParamInfo<Integrator>& param_info) {
                           return std::string(integrator_label(param_info.param));
                         });

TEST_F(FpTrap, RepulsionContactMode) {
  Scene scene = base_scene();
  scene.obstacles = {plane_obstacle(), sphere_obstacle()};
  scene.obstacles[1].center = {0.8, 0.1, 0.0};
  scene.simulation.contact_mode = ContactMode::kRepulsion;
  scene.simulation.contact_margin = 0.02;
  scene.body.velocity = {1.0, 0.0, 0.0};
  auto sim = make_sim(scene, 2, 0.25, {0, 0.3, 0});
  ASSERT_TRUE(sim);
  run_stable(*sim, 600, scene.simulation.dt);
}

TEST_F(FpTrap, EllipsoidVolumeValencePressureAndBendingSprings) {
  Scene scene = base_scene();
  scene.obstacles = {plane_obstacle()};
  scene.body.volume_method = VolumeMethod::kBoundingEllipsoid;
  scene.body.pressure_distribution = PressureDistribution::kValence;
  scene.body.bending_stiffness = 20.0;
  TriMesh mesh = make_ellipsoid(2, {0.35, 0.2, 0.25});
  translate_mesh(mesh, {0, 0.4, 0});
  Result<std::unique_ptr<Simulator>> made =
      make_simulator("native", scene, build_soft_body_model(mesh, scene.body));
  ASSERT_TRUE(made.ok());
  EXPECT_GT(run_stable(*made.value(), 600, scene.simulation.dt), 0);
}

TEST_F(FpTrap, WithoutSweptOrEdgeContacts) {
  Scene scene = base_scene();
  scene.obstacles = {mesh_obstacle()};
  scene.simulation.continuous_contacts = false;
  scene.simulation.edge_contacts = false;
  auto sim = make_sim(scene, 2, 0.25, {0, 0.4, 0});
  ASSERT_TRUE(sim);
  EXPECT_GT(run_stable(*sim, 500, scene.simulation.dt), 0);
}

// A body without gas is a spring net only (pressure nRT/V with nRT = 0).
TEST_F(FpTrap, NoGasOnAPlane) {
  Scene scene = base_scene();
  scene.obstacles = {plane_obstacle()};
  scene.body.gas_amount = 0.0;
  scene.simulation.drag = 0.5;
  auto sim = make_sim(scene, 1, 0.25, {0, 0.3, 0});
  ASSERT_TRUE(sim);
  EXPECT_GT(run_stable(*sim, 500, scene.simulation.dt), 0);
}

// The followers' levers: per-node forces every step and a kinematically driven node, pushed
// into a wall, then a snapshot restored and the run continued.
TEST_F(FpTrap, ExternalForcesDrivenNodeAndSnapshots) {
  Scene scene = base_scene();
  scene.world.gravity = {0, 0, 0};
  Obstacle wall = box_obstacle();
  wall.center = {0.6, 0.0, 0.0};
  wall.half_extents = {0.1, 0.5, 0.5};
  scene.obstacles = {wall};
  auto sim = make_sim(scene, 2, 0.25, {});
  ASSERT_TRUE(sim);
  const std::vector<Vec3> push(sim->model().node_count(), Vec3{0.05, 0.0, 0.0});
  const SimSnapshot start = sim->snapshot();
  int contacts = 0;
  for (int n = 0; n < 400; ++n) {
    sim->set_external_forces(push);
    contacts += run_stable(*sim, 1, scene.simulation.dt);
  }
  EXPECT_GT(contacts, 0);
  ASSERT_TRUE(sim->restore(start).ok());
  for (int n = 0; n < 300; ++n) {
    const double t = n * scene.simulation.dt;
    sim->drive_node(0, {0.2 + 0.5 * t, 0.0, 0.0}, {0.5, 0.0, 0.0});
    run_stable(*sim, 1, scene.simulation.dt);
  }
  sim->release_driven_node();
  run_stable(*sim, 100, scene.simulation.dt);
}

// A time step 160 times the stability limit blows the body up; the guard must stop it as an
// unstable status (tests/reliability/cases/explode_dt.yaml) before any NaN or inf is made.
TEST_F(FpTrap, GuardStopsABlowUpBeforeAnyNanOrInf) {
  Scene scene = base_scene();
  scene.obstacles = {plane_obstacle()};
  scene.body.mass = 0.1;
  scene.body.stiffness = 1e5;
  auto sim = make_sim(scene, 2, 0.3, {0, 1, 0});
  ASSERT_TRUE(sim);
  bool unstable = false;
  for (int n = 0; n < 100 && !unstable; ++n) unstable = !sim->step(0.01).ok();
  EXPECT_TRUE(unstable);
  EXPECT_EQ(sim->status().quantity, "speed");
}

// Each shipped scene as loaded: a drop scene for its whole max_time, a planning scene with the
// body pushed toward the goal (2 N in total; gravity-free) so that it meets the obstacles.
class FpTrapShippedScene : public FpTrap, public ::testing::WithParamInterface<const char*> {};

TEST_P(FpTrapShippedScene, Runs) {
  Result<Scene> scene =
      load_scene(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/" + GetParam() + ".yaml");
  ASSERT_TRUE(scene.ok()) << scene.diagnostics().front().to_string();
  Result<SoftBodyModel> model = build_soft_body_model(scene.value());
  ASSERT_TRUE(model.ok());
  Result<std::unique_ptr<Simulator>> made =
      make_simulator("native", scene.value(), std::move(model).value());
  ASSERT_TRUE(made.ok());
  Simulator& sim = *made.value();
  const double dt = scene->simulation.dt;
  if (!scene->task) {
    EXPECT_GT(run_stable(sim, static_cast<int>(scene->simulation.max_time / dt), dt), 0);
    return;
  }
  const Vec3 toward = scene->task->goal - scene->task->start;
  const auto nodes = static_cast<double>(sim.model().node_count());
  const std::vector<Vec3> push(sim.model().node_count(), toward * (2.0 / norm(toward) / nodes));
  for (int n = 0; n < 1500 && sim.status().ok(); ++n) {
    sim.set_external_forces(push);
    run_stable(sim, 1, dt);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, FpTrapShippedScene,
                         ::testing::Values("drop_low_pressure", "drop_high_pressure", "narrow_gap",
                                           "detour", "jumble", "no_path"),
                         [](const ::testing::TestParamInfo<const char*>& param_info) {
                           return std::string(param_info.param);
                         });

// The trap is armed: a division by zero in a test body kills it.
TEST_F(FpTrap, TrapIsArmed) {
  EXPECT_DEATH(
      {
        volatile double zero = 0.0;
        volatile double one = 1.0;
        volatile double q = one / zero;
        (void)q;
      },
      "");
}

}  // namespace
}  // namespace softplan
