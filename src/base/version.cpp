#include "softplan/base/version.hpp"

namespace softplan {

std::string_view softplan_version() { return SOFTPLAN_VERSION; }

}  // namespace softplan
