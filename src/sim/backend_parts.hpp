#pragma once
// The backends as parts: what a backend is, for the code that must treat backends differently.

#include <string_view>

namespace softplan {

// The backends as parts: what a backend is, for the code that must treat backends differently
// (the stable-step estimate, the run's warnings). The factories are zipped to this table in
// src/sim/simulator_factory.cpp, which checks at compile time that both list the same names in
// the same order; a backend is its library (src/sim/<name>/) plus one line in each.
struct BackendTraits {
  // Steps with simulation.integrator; false: like semi-implicit Euler whatever it says (Bullet).
  bool honours_integrator = true;
  // Splits a step into sub-steps so that nodes do not pass through thin obstacles (reported).
  bool substeps_thin_obstacles = false;
};
struct BackendPart {
  std::string_view name;  // simulation.backend, as the scene file spells it
  BackendTraits traits;
};
inline constexpr BackendPart kBackendParts[] = {
    {"native", {}},
    {"bullet", {.honours_integrator = false, .substeps_thin_obstacles = true}},
};
// The traits of `backend` (a default BackendTraits for a name the table does not hold).
[[nodiscard]] constexpr BackendTraits backend_traits(std::string_view backend) {
  for (const BackendPart& part : kBackendParts)
    if (part.name == backend) return part.traits;
  return {};
}

}  // namespace softplan
