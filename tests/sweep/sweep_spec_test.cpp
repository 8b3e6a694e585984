// The sweep spec loader and its expansion into runs (sweep_spec.hpp, sweep_plan.hpp).

#include "sweep/sweep_spec.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "sweep/run_inputs.hpp"
#include "sweep/sweep_plan.hpp"

namespace softplan::sweep {
namespace {

const std::string kScenes = std::string(SOFTPLAN_SOURCE_DIR) + "/scenes";

std::string spec_text(const std::string& body) { return "softplan_sweep: 1\n" + body; }

Result<SweepSpec> load(const std::string& body) {
  return load_sweep_spec_from_string(spec_text(body), kScenes + "/sweeps/test.yaml");
}

// The first error's "file:line:col: error: key: message".
std::string first_error(const Result<SweepSpec>& r) {
  for (const Diagnostic& d : r.diagnostics())
    if (d.severity == Severity::kError) return d.to_string();
  return "";
}

TEST(SweepSpec, AxesAndSeedsMultiplyIntoRunCount) {
  const Result<SweepSpec> spec = load(
      "scenes: [../narrow_gap.yaml, ../plate_hole_fits.yaml]\nplanners: [prm, rrt_connect]\n"
      "backends: [native, bullet]\nseeds: {from: 3, to: 7}\n"
      "overrides:\n  body.stiffness: [100, 500, 1000]\n");
  ASSERT_TRUE(spec.ok()) << first_error(spec);
  EXPECT_EQ(spec->name, "test");
  ASSERT_EQ(spec->scenes.size(), 2U);
  EXPECT_EQ(spec->scenes[0].relative, "../narrow_gap.yaml");
  ASSERT_EQ(spec->axes.size(), 3U);  // backend, planner, then the override
  EXPECT_EQ(spec->axes[0].key, "backend");
  EXPECT_EQ(spec->axes[1].key, "planner");
  EXPECT_TRUE(spec->axes[2].is_override);
  EXPECT_EQ(spec->axes[2].values[1].text, "500");
  EXPECT_EQ(spec->seeds, (std::vector<unsigned>{3, 4, 5, 6, 7}));
  EXPECT_EQ(run_count(spec.value()), 2U * 2U * 2U * 3U * 5U);
}

TEST(SweepSpec, GlobsExpandSortedAndOnce) {
  const Result<SweepSpec> spec =
      load("scenes: [\"../plate_hole*.yaml\", ../plate_hole_fits.yaml]\n");
  ASSERT_TRUE(spec.ok()) << first_error(spec);
  std::vector<std::string> names;
  for (const auto& s : spec->scenes) names.push_back(s.relative);
  EXPECT_EQ(names, (std::vector<std::string>{
                       "../plate_hole.yaml", "../plate_hole_fits.yaml", "../plate_hole_sealed.yaml",
                       "../plate_hole_squeeze.yaml", "../plate_hole_too_big.yaml"}));
}

TEST(SweepSpec, ErrorsAreLocatedAndAllReported) {
  const Result<SweepSpec> spec = load(
      "scenes: [../nowhere_*.yaml]\nplaners: [prm]\nfollowers: [hybrid, teleport]\n"
      "seeds: {from: 5, to: 2}\n");
  ASSERT_FALSE(spec.ok());
  std::vector<std::string> errors;
  for (const Diagnostic& d : spec.diagnostics()) errors.push_back(d.to_string());
  ASSERT_EQ(errors.size(), 4U);
  EXPECT_NE(errors[0].find("test.yaml:2:"), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find("matches no file"), std::string::npos);
  EXPECT_NE(errors[1].find("test.yaml:3:1"), std::string::npos) << errors[1];
  EXPECT_NE(errors[1].find("did you mean `planners`"), std::string::npos);
  EXPECT_NE(errors[2].find("test.yaml:4:21"), std::string::npos) << errors[2];
  EXPECT_NE(errors[2].find("unknown follower `teleport`"), std::string::npos);
  EXPECT_NE(errors[3].find("ends before it starts"), std::string::npos) << errors[3];
}

TEST(SweepSpec, ASceneFileIsNotASpec) {
  const Result<SweepSpec> spec = load_sweep_spec(kScenes + "/narrow_gap.yaml");
  ASSERT_FALSE(spec.ok());
  EXPECT_NE(first_error(spec).find("this is a scene file, not a sweep spec"), std::string::npos)
      << first_error(spec);
}

TEST(SweepSpec, RepeatedValuesAndHugeSweepsAreRefused) {
  EXPECT_NE(first_error(load("scenes: [../narrow_gap.yaml]\nplanners: [prm, prm]\n"))
                .find("listed twice"),
            std::string::npos);
  EXPECT_NE(first_error(load("scenes: [../narrow_gap.yaml]\nseeds: [1, 2, 1]\n"))
                .find("seed 1 is listed twice"),
            std::string::npos);
  const Result<SweepSpec> huge = load(
      "scenes: [../narrow_gap.yaml]\nseeds: {from: 0, to: 99999}\n"
      "overrides:\n  body.stiffness: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]\n");
  EXPECT_NE(first_error(huge).find("more than 1000000 runs"), std::string::npos)
      << first_error(huge);
  // 64 axes of two values: 2^64 runs, which a plain product would wrap to 0.
  std::string wide = "scenes: [../narrow_gap.yaml]\noverrides:\n";
  for (int i = 0; i < 64; ++i) wide += "  obstacles.0.k" + std::to_string(i) + ": [1, 2]\n";
  const Result<SweepSpec> overflow = load(wide);
  EXPECT_NE(first_error(overflow).find("more than 1000000 runs"), std::string::npos)
      << first_error(overflow);
  EXPECT_NE(first_error(load("scenes: [../narrow_gap.yaml]\noverrides:\n"
                             "  simulation.max_time: [0.5, 0.50, 0.5]\n"))
                .find("overrides.simulation.max_time.2: the value 0.5 is listed twice"),
            std::string::npos);
}

// An override of a key an axis, the seeds or the limits set would run one thing under the label
// of another.
TEST(SweepSpec, OverridesMayNotSetWhatAnAxisSets) {
  const Result<SweepSpec> spec = load(
      "scenes: [../narrow_gap.yaml]\nplanners: [prm]\nseeds: [1]\n"
      "limits: {max_wall_seconds: 10}\noverrides:\n  planner.type: [rrt_connect]\n"
      "  planner.seed: [5, 6]\n  simulation.max_wall_seconds: [3]\n  body.mass: [1]\n");
  ASSERT_FALSE(spec.ok());
  std::vector<std::string> errors;
  for (const Diagnostic& d : spec.diagnostics()) errors.push_back(d.to_string());
  ASSERT_EQ(errors.size(), 3U);
  EXPECT_NE(errors[0].find("test.yaml:7:18: error: overrides.planner.type: `planner.type` is "
                           "already set by `planners`"),
            std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find("already set by `seeds`"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find("already set by `limits.max_wall_seconds`"), std::string::npos);
  EXPECT_TRUE(load("scenes: [../narrow_gap.yaml]\noverrides:\n  planner.type: [prm]\n").ok())
      << "without a planners axis, planner.type is an ordinary key";
  EXPECT_NE(first_error(load("scenes: [../narrow_gap.yaml]\n"
                             "limits: {max_wall_seconds: 10, kill_after_seconds: 5}\n"))
                .find("kill_after_seconds must exceed max_wall_seconds"),
            std::string::npos);
}

TEST(SweepSpec, UnsafeNamesAreRefused) {
  for (const char* name : {"../up", "a/b", "..", "two words"}) {
    const Result<SweepSpec> spec =
        load("name: \"" + std::string(name) + "\"\nscenes: [../narrow_gap.yaml]\n");
    EXPECT_NE(first_error(spec).find("names the output folder"), std::string::npos) << name;
  }
  // A default name from an awkward file name is made safe instead.
  const Result<SweepSpec> stem = load_sweep_spec_from_string(
      "softplan_sweep: 1\nscenes: [../narrow_gap.yaml]\n", kScenes + "/sweeps/it's a test.yaml");
  ASSERT_TRUE(stem.ok()) << first_error(stem);
  EXPECT_EQ(stem->name, "it_s_a_test");
}

// Whatever the bytes, the loader answers with errors (never a crash, an exception or a hang).
TEST(SweepSpec, MalformedInputIsAnErrorNotACrash) {
  const std::vector<std::string> inputs = {
      "",
      "\t\tscenes: [",
      "softplan_sweep: 1\nscenes: {a: b}\n",
      "softplan_sweep: [1]\n",
      "softplan_sweep: 1\nscenes: [&a x, *a]\nseeds: *a\n",
      "softplan_sweep: 1\nscenes: [../narrow_gap.yaml]\noverrides: [1, 2]\n",
      "softplan_sweep: 1\nscenes: [../narrow_gap.yaml]\noverrides: {body.mass: }\n",
      "softplan_sweep: 1\nscenes: [../narrow_gap.yaml]\nseeds: {from: -1, to: 1e3}\n",
      "softplan_sweep: 1\nscenes: [../narrow_gap.yaml]\nlimits: {max_wall_seconds: .nan}\n",
      "softplan_sweep: 1\n---\nsoftplan_sweep: 1\n",
      std::string("softplan_sweep: 1\0\xff", 19),
      "softplan_sweep: 1\nscenes: [[[[[[[[[[]]]]]]]]]]\n"};
  for (const std::string& text : inputs) {
    const Result<SweepSpec> spec = load_sweep_spec_from_string(text, kScenes + "/sweeps/x.yaml");
    EXPECT_FALSE(spec.ok()) << text;
    EXPECT_FALSE(first_error(spec).empty()) << text;
  }
}

// yaml-cpp 0.7's LoadAll never returns on this 160-byte input (found by fuzz_scene_loader): the
// spec loader goes through the same hardened parser as scenes (load_one_document).
TEST(SweepSpec, TheInputThatHangsLoadAllIsAPromptLocatedError) {
  const std::string path =
      std::string(SOFTPLAN_SOURCE_DIR) + "/tests/scene/bad/fuzz_loadall_hang.yaml";
  const Result<SweepSpec> spec = load_sweep_spec(path);
  ASSERT_FALSE(spec.ok());
  EXPECT_EQ(first_error(spec).rfind(path + ":1:1: error:", 0), 0U) << first_error(spec);
}

// A second document is refused where it starts, whatever the first one holds.
TEST(SweepSpec, ASecondDocumentIsRefusedWhereItStarts) {
  const std::string source = kScenes + "/sweeps/x.yaml";
  for (const std::string& text :
       {std::string("softplan_sweep: 1\nscenes: [../narrow_gap.yaml]\n---\nname: x\n"),
        std::string("softplan_sweep: 1\nscenes: [../narrow_gap.yaml]\n---\n"),
        std::string("softplan_sweep: 1\nscenes: [../narrow_gap.yaml]\n--- # two\n{}\n")}) {
    const Result<SweepSpec> spec = load_sweep_spec_from_string(text, source);
    ASSERT_FALSE(spec.ok()) << text;
    EXPECT_EQ(first_error(spec),
              source + ":3:1: error: expected one YAML document, found 2 or more")
        << text;
  }
  // One document with its explicit start and end markers is one document.
  const Result<SweepSpec> one = load_sweep_spec_from_string(
      "---\nsoftplan_sweep: 1\nscenes: [../narrow_gap.yaml]\n...\n", source);
  EXPECT_TRUE(one.ok()) << first_error(one);
}

TEST(SweepSpec, AnEmptySpecSaysSo) {
  for (const char* text : {"", "# nothing here\n", "---\n", "---\n...\n", "\n\n"}) {
    const Result<SweepSpec> spec = load_sweep_spec_from_string(text, "empty.yaml");
    ASSERT_FALSE(spec.ok()) << text;
    EXPECT_NE(first_error(spec).find("the spec is empty"), std::string::npos)
        << text << ": " << first_error(spec);
  }
}

// A folder or a FIFO given as the spec is refused before anything opens it (opening a FIFO
// would block until a writer comes).
TEST(SweepSpec, AFolderOrAFifoIsNotASpec) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("softplan-spec-fifo-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Result<SweepSpec> folder = load_sweep_spec(dir.string());
  ASSERT_FALSE(folder.ok());
  EXPECT_NE(first_error(folder).find("is a directory, not a regular file"), std::string::npos)
      << first_error(folder);
  const std::string fifo = (dir / "spec.yaml").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const Result<SweepSpec> piped = load_sweep_spec(fifo);
  ASSERT_FALSE(piped.ok());
  EXPECT_NE(first_error(piped).find("is a FIFO, not a regular file"), std::string::npos)
      << first_error(piped);
  std::filesystem::remove_all(dir);
}

// An override's value is user text like a scene file: one YAML document through the same parser
// (before, YAML::Load kept the first of two documents and dropped the rest silently).
TEST(RunInputs, AnOverrideValueMustBeOneYamlDocument) {
  std::ifstream in(kScenes + "/no_path.yaml");
  std::stringstream text;
  text << in.rdbuf();
  RunInputs inputs;
  inputs.scene_path = kScenes + "/no_path.yaml";
  inputs.axis_values = {{"simulation.max_time", "0.5"}};
  const Result<Scene> fine = load_run_scene(text.str(), inputs);
  ASSERT_TRUE(fine.ok()) << fine.diagnostics().front().to_string();
  EXPECT_EQ(fine->simulation.max_time, 0.5);
  const std::string prefix =
      "<override simulation.max_time>: error: simulation.max_time: the value is not ";
  for (const std::string value : {"0.5\n---\n2\n", "0.5\n--- x\n", "[0.5\n"}) {
    inputs.axis_values = {{"simulation.max_time", value}};
    const Result<Scene> scene = load_run_scene(text.str(), inputs);
    ASSERT_FALSE(scene.ok()) << value;
    const std::string error = scene.diagnostics().front().to_string();
    const bool syntax = value[0] == '[';
    EXPECT_EQ(error.rfind(prefix + (syntax ? "YAML: "
                                           : "one YAML document: expected one YAML "
                                             "document, found 2 or more"),
                          0),
              0U)
        << error;
  }
}

// `-j N` and simulation.threads compose: a sweep's run takes 1 thread unless its scene or the spec
// says otherwise (`auto` included), so N runs at once use N cores.
TEST(RunInputs, ARunTakesOneThreadUnlessTheSceneOrTheSpecSaysOtherwise) {
  std::ifstream in(kScenes + "/no_path.yaml");
  std::stringstream read;
  read << in.rdbuf();
  const std::string text = read.str();
  ASSERT_EQ(text.find("threads"), std::string::npos) << "the case needs a scene without the key";
  RunInputs inputs;
  inputs.scene_path = kScenes + "/no_path.yaml";
  const Result<Scene> plain = load_run_scene(text, inputs);
  ASSERT_TRUE(plain.ok()) << plain.diagnostics().front().to_string();
  EXPECT_EQ(plain->simulation.threads, 1);
  for (const auto& [value, expected] : {std::pair<std::string, int>{"auto", 0}, {"3", 3}}) {
    inputs.axis_values = {{"simulation.threads", value}};
    const Result<Scene> spec = load_run_scene(text, inputs);
    ASSERT_TRUE(spec.ok()) << spec.diagnostics().front().to_string();
    EXPECT_EQ(spec->simulation.threads, expected) << value;
  }
  inputs.axis_values = {};
  for (const auto& [value, expected] : {std::pair<std::string, int>{"auto", 0}, {"2", 2}}) {
    std::string own = text;
    const std::size_t at = own.find("\nsimulation:\n");
    ASSERT_NE(at, std::string::npos) << "the case needs the scene's simulation map";
    own.insert(at + std::string("\nsimulation:\n").size(), "  threads: " + value + "\n");
    const Result<Scene> scene = load_run_scene(own, inputs);
    ASSERT_TRUE(scene.ok()) << scene.diagnostics().front().to_string();
    EXPECT_EQ(scene->simulation.threads, expected) << value;
  }
}

TEST(SweepPlan, OrderIsSceneThenAxesThenSeeds) {
  const Result<SweepSpec> spec = load(
      "scenes: [../narrow_gap.yaml, ../no_path.yaml]\nplanners: [prm, rrt_connect]\n"
      "seeds: [1, 2]\n");
  ASSERT_TRUE(spec.ok()) << first_error(spec);
  const Result<SweepPlan> plan = plan_sweep(spec.value());
  ASSERT_TRUE(plan.ok());
  ASSERT_EQ(plan->runs.size(), 8U);
  EXPECT_EQ(plan->runs[0].scene_name, "narrow_gap");
  EXPECT_EQ(plan->runs[0].configuration, "prm");
  EXPECT_EQ(plan->runs[1].seed, 2U);
  EXPECT_EQ(plan->runs[2].configuration, "rrt_connect");
  EXPECT_EQ(plan->runs[4].scene_name, "no_path");
  std::set<std::string> ids;
  for (const PlannedRun& run : plan->runs) {
    EXPECT_EQ(run.id.size(), 16U);
    ids.insert(run.id);
  }
  EXPECT_EQ(ids.size(), 8U) << "every run has its own folder";
}

TEST(SweepPlan, IdsDependOnEveryInputAndNothingElse) {
  const std::string body = "scenes: [../narrow_gap.yaml]\nplanners: [prm]\nseeds: [4]\n";
  const Result<SweepPlan> a = plan_sweep(load(body).value());
  const Result<SweepPlan> b = plan_sweep(load(body).value());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->runs[0].id, b->runs[0].id);
  const Result<SweepPlan> other_seed =
      plan_sweep(load("scenes: [../narrow_gap.yaml]\nplanners: [prm]\nseeds: [5]\n").value());
  const Result<SweepPlan> other_planner =
      plan_sweep(load("scenes: [../narrow_gap.yaml]\nplanners: [lazy_prm]\nseeds: [4]\n").value());
  const Result<SweepPlan> other_limit =
      plan_sweep(load(body + "limits: {max_wall_seconds: 30}\n").value());
  ASSERT_TRUE(other_seed.ok() && other_planner.ok() && other_limit.ok());
  EXPECT_NE(a->runs[0].id, other_seed->runs[0].id);
  EXPECT_NE(a->runs[0].id, other_planner->runs[0].id);
  EXPECT_NE(a->runs[0].id, other_limit->runs[0].id);
  // The scene's bytes are an input: a copy of the scene with one more comment is another run.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("softplan-sweep-ids-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(kScenes + "/narrow_gap.yaml", dir / "narrow_gap.yaml");
  const std::string local =
      "softplan_sweep: 1\nscenes: [narrow_gap.yaml]\nplanners: [prm]\nseeds: [4]\n";
  const std::string before =
      plan_sweep(load_sweep_spec_from_string(local, (dir / "s.yaml").string()).value())->runs[0].id;
  std::ofstream(dir / "narrow_gap.yaml", std::ios::app) << "# edited\n";
  const std::string after =
      plan_sweep(load_sweep_spec_from_string(local, (dir / "s.yaml").string()).value())->runs[0].id;
  EXPECT_NE(before, after);
  std::filesystem::remove_all(dir);
}

TEST(SweepPlan, AnOverrideNoSceneAcceptsIsLocatedAtTheSpec) {
  const Result<SweepSpec> spec =
      load("scenes: [../narrow_gap.yaml]\noverrides:\n  body.stiffness: [100, -5]\n");
  ASSERT_TRUE(spec.ok());
  const Result<SweepPlan> plan = plan_sweep(spec.value());
  ASSERT_FALSE(plan.ok());
  const std::string error = plan.diagnostics().front().to_string();
  EXPECT_NE(error.find("test.yaml:4:"), std::string::npos) << error;
  EXPECT_NE(error.find("body.stiffness = -5"), std::string::npos) << error;
}

TEST(SweepPlan, ChunksCoverThePlanOnce) {
  const Result<SweepPlan> plan =
      plan_sweep(load("scenes: [../narrow_gap.yaml]\nseeds: {from: 1, to: 7}\n").value());
  ASSERT_TRUE(plan.ok());
  EXPECT_EQ(chunk_count(plan.value(), 3), 3U);
  std::vector<std::size_t> seen;
  for (std::size_t task = 0; task < 3; ++task)
    for (const PlannedRun* run : chunk_runs(plan.value(), task, 3)) seen.push_back(run->index);
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_TRUE(chunk_runs(plan.value(), 3, 3).empty());
}

TEST(SweepPlan, JsonRoundTrip) {
  const Result<SweepPlan> plan =
      plan_sweep(load("scenes: [../narrow_gap.yaml]\nplanners: [prm]\nseeds: [2, 9]\n"
                      "overrides:\n  body.gas_amount: [4.5]\nlimits: {max_wall_seconds: 60}\n")
                     .value());
  ASSERT_TRUE(plan.ok()) << plan.diagnostics().front().to_string();
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("softplan-plan-" + std::to_string(getpid()) + ".json");
  std::ofstream(file) << plan_json(plan.value());
  const Result<SweepPlan> back = read_plan_json(file.string());
  ASSERT_TRUE(back.ok()) << back.diagnostics().front().to_string();
  EXPECT_EQ(back->spec_hash, plan->spec_hash);
  EXPECT_EQ(back->axis_keys, plan->axis_keys);
  ASSERT_EQ(back->runs.size(), 2U);
  EXPECT_EQ(back->runs[1].id, plan->runs[1].id);
  EXPECT_EQ(back->runs[1].seed, 9U);
  EXPECT_EQ(back->runs[1].axis_values, plan->runs[1].axis_values);
  EXPECT_EQ(back->limits.max_wall_seconds, 60.0);
  std::ofstream(file) << "{\"format\": \"something else\"}";
  EXPECT_FALSE(read_plan_json(file.string()).ok());
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace softplan::sweep

namespace softplan::sweep {
namespace {

// scenes/sweeps/example.yaml, the spec docs/sweeps.md starts from: 2 scenes x 2 planners x 5
// seeds, every one of which loads.
TEST(SweepPlan, TheShippedExampleIsTwentyRuns) {
  const Result<SweepSpec> spec = load_sweep_spec(kScenes + "/sweeps/example.yaml");
  ASSERT_TRUE(spec.ok()) << first_error(spec);
  const Result<SweepPlan> plan = plan_sweep(spec.value());
  ASSERT_TRUE(plan.ok()) << plan.diagnostics().front().to_string();
  EXPECT_EQ(plan->runs.size(), 20U);
  std::set<std::string> scenes;
  std::set<std::string> configurations;
  for (const PlannedRun& run : plan->runs) {
    scenes.insert(run.scene_name);
    configurations.insert(run.configuration);
  }
  EXPECT_EQ(scenes.size(), 2U);
  EXPECT_EQ(configurations, (std::set<std::string>{"prm", "rrt_connect"}));
}

}  // namespace
}  // namespace softplan::sweep
