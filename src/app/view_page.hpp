#pragma once
// `softplan view RUN_DIR`: RUN_DIR/view/, an interactive replay that opens from file:// with no
// server and no network (docs/rendering.md, "Interactive replay"):
//   index.html            the page (src/app/view/index.html, compiled in);
//   run.glb               the run as glTF (gltf_export.hpp), which also opens in Blender;
//   run_glb.js            the same bytes as base64 for the page (browsers refuse to fetch
//                         file:// URLs from a page, but do run its scripts);
//   three.min.js, GLTFLoader.js, OrbitControls.js   copied from Debian's libjs-three.

#include <cstdint>
#include <string>
#include <vector>

namespace softplan::app {

extern const char* const kViewPageHtml;

// Where Debian's libjs-three is ($SOFTPLAN_THREE_DIR overrides it).
std::string three_js_dir();

// The files three_js_dir() must hold, relative to it, and the names they get in view/.
struct ThreeFile {
  const char* source;
  const char* name;
};
inline constexpr ThreeFile kThreeFiles[] = {
    {"three.min.js", "three.min.js"},
    {"examples/js/loaders/GLTFLoader.js", "GLTFLoader.js"},
    {"examples/js/controls/OrbitControls.js", "OrbitControls.js"}};

// `bytes` as standard base64 (RFC 4648, with padding).
std::string base64(const std::vector<std::uint8_t>& bytes);

}  // namespace softplan::app
