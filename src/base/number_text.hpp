#pragma once
// A double as short text that reads back to the same double: 9 significant digits when they
// suffice, else 17 (which always do). "" for NaN and infinities (an empty CSV cell). The one
// number format of the CSV files (trajectory.csv, sweep.csv).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace softplan {

inline std::string round_trip_text(double value) {
  if (!std::isfinite(value)) return "";
  char buffer[32];
  for (int precision = 9; precision <= 17; precision += 8) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (precision == 17 || std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

}  // namespace softplan
