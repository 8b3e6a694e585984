#pragma once
/// @file
/// The whole public API of softplan in one include: load a scene (scene_loader.hpp), make a run
/// context and run it with step observers (run.hpp), read the result (run_result.hpp) or its
/// report.json (report_json.hpp), and snapshot or restore the run's simulator (simulator.hpp).
/// See docs/embedding.md.

#include "softplan/base/diagnostic.hpp"
#include "softplan/base/exit_codes.hpp"
#include "softplan/base/result.hpp"
#include "softplan/base/version.hpp"
#include "softplan/run/report_json.hpp"
#include "softplan/run/run.hpp"
#include "softplan/run/run_context.hpp"
#include "softplan/run/run_observer.hpp"
#include "softplan/run/run_result.hpp"
#include "softplan/run/step_record.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "softplan/sim/simulator.hpp"
