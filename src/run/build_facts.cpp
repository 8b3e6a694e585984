#include "run/build_facts.hpp"

#include <LinearMath/btScalar.h>
#include <assimp/version.h>
#include <ompl/config.h>

namespace softplan::run {
namespace {

std::string dotted(unsigned major, unsigned minor, unsigned patch) {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
}

}  // namespace

BuildFacts build_facts() {
  BuildFacts facts;
  facts.revision = std::string(source_revision());
  facts.ompl = dotted(OMPL_MAJOR_VERSION, OMPL_MINOR_VERSION, OMPL_PATCH_VERSION);
  facts.bullet =
      std::to_string(BT_BULLET_VERSION / 100) + "." + std::to_string(BT_BULLET_VERSION % 100);
  facts.assimp = dotted(aiGetVersionMajor(), aiGetVersionMinor(), aiGetVersionPatch());
  return facts;
}

}  // namespace softplan::run
