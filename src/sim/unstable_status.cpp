#include "sim/unstable_status.hpp"

#include <cstdio>
#include <utility>

namespace softplan {

std::string status_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

SimStatus unstable_status(std::int64_t step, std::int32_t node, std::string quantity, double value,
                          const std::string& what) {
  SimStatus status;
  status.code = SimStatusCode::kUnstable;
  status.step = step;
  status.node = node;
  status.quantity = std::move(quantity);
  status.value = value;
  status.message = "step " + std::to_string(step) +
                   (node >= 0 ? ", node " + std::to_string(node) : std::string()) + ": " + what;
  return status;
}

}  // namespace softplan
