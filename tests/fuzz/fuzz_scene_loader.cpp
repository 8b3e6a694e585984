// Fuzzes the strict scene loader with arbitrary text: it must return diagnostics, never crash,
// hang or trip a sanitizer.
#include <cstddef>
#include <cstdint>
#include <string>

#include "softplan/scene/scene_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const softplan::Result<softplan::Scene> scene =
      softplan::load_scene_from_string(text, "fuzz/scene.yaml");
  if (!scene.ok() && scene.diagnostics().empty()) __builtin_trap();  // a failure must say why
  return 0;
}
