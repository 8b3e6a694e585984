#include "app/progress_line.hpp"

#include <cstdio>

namespace softplan::app {

void ProgressLine::on_step(const run::StepRecord& r) {
  const Clock::time_point now = Clock::now();
  if (shown_ && now - last_ < std::chrono::milliseconds(250)) return;
  shown_ = true;
  last_ = now;
  std::fprintf(stderr,
               "\r  t %7.2f s  %s %d -> %d  replans %d  strain %.3f  V/V0 %.3f  to goal %.3f m ",
               r.time, r.returning ? "back" : "seg ", r.segment_from, r.segment_to, r.replans,
               r.max_spring_strain, r.volume_ratio, norm(r.centroid - goal_));
}

bool ProgressLog::due() {
  const Clock::time_point now = Clock::now();
  if (now - last_ < std::chrono::seconds(5)) return false;
  last_ = now;
  return true;
}

void ProgressLog::on_step(const run::StepRecord& r) {
  if (!due()) return;
  std::fprintf(stderr,
               "softplan: %.1f s wall: %.3f s simulated, %lld steps, segment %d -> %d, %d "
               "replans, strain %.3f, V/V0 %.3f\n",
               std::chrono::duration<double>(Clock::now() - start_).count(), r.time,
               static_cast<long long>(r.index), r.segment_from, r.segment_to, r.replans,
               r.max_spring_strain, r.volume_ratio);
}

void ProgressLog::on_planning(std::size_t milestones) {
  if (!due()) return;
  std::fprintf(stderr, "softplan: %.1f s wall: planning, %zu milestones\n",
               std::chrono::duration<double>(Clock::now() - start_).count(), milestones);
}

void ProgressLine::on_finish(const run::RunResult& /*result*/) {
  if (shown_) std::fprintf(stderr, "\n");
}

}  // namespace softplan::app
