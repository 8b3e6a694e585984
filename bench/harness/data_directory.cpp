#include "harness/data_directory.hpp"

#include <filesystem>

#include "sweep/shell_command.hpp"

namespace softplan::bench {

std::string data_directory() {
  const std::filesystem::path program = sweep::this_executable();
  return (program.parent_path() / SOFTPLAN_BIN_TO_DATA).lexically_normal().string();
}

}  // namespace softplan::bench
