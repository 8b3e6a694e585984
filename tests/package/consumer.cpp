// A program outside the softplan tree: built against an installed softplan (find_package or
// pkg-config), it loads a scene, runs it with a step callback and checks the result.
// Usage: consumer SCENE   (exit 0 when the run succeeded and the callback saw every step)

#include <cstdio>

#include "softplan/softplan.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer SCENE\n");
    return 2;
  }
  softplan::Result<softplan::Scene> scene = softplan::load_scene(argv[1]);
  if (!scene) {
    for (const softplan::Diagnostic& d : scene.diagnostics())
      std::fprintf(stderr, "%s\n", d.to_string().c_str());
    return 2;
  }
  softplan::Result<softplan::run::RunContext> context =
      softplan::run::RunContext::create(scene.value());
  if (!context) return 2;
  long long records = 0;
  softplan::run::StepCallback count([&records](const softplan::run::StepRecord&) { ++records; });
  softplan::run::RunObserver* observers[] = {&count};
  const softplan::run::RunResult result = softplan::run::run_scene(context.value(), {}, observers);
  std::printf("%s: %s after %lld steps (%lld records), report of %zu bytes\n", argv[1],
              std::string(softplan::run::outcome_name(result.outcome)).c_str(),
              static_cast<long long>(result.stats.steps), records,
              softplan::run::report_json(result).size());
  return result.success() && records == result.stats.steps + 1 ? 0 : 1;
}
