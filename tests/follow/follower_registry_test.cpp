// The follower table: the same names, ids and order as the scene's name table, and each entry
// makes a follower of its own kind.

#include <gtest/gtest.h>

#include <memory>

#include "follow/follower.hpp"
#include "scene/scene_enums.hpp"

namespace softplan {
namespace {

TEST(FollowerRegistry, BuiltinTableIsTheScenesNameTable) {
  const std::span<const FollowerEntry> entries = builtin_followers();
  ASSERT_EQ(entries.size(), std::size(kFollowerKindNames));
  for (std::size_t i = 0; i < entries.size(); ++i) {
    EXPECT_EQ(entries[i].name, kFollowerKindNames[i].name);
    EXPECT_EQ(entries[i].id, kFollowerKindNames[i].value);
    EXPECT_EQ(&builtin_follower(entries[i].id), &entries[i]);
  }
}

TEST(FollowerRegistry, EachEntryMakesItsKind) {
  for (const FollowerEntry& e : builtin_followers()) {
    FollowerSettings settings;
    settings.kind = e.id;
    const std::unique_ptr<Follower> made = e.make(settings);
    ASSERT_NE(made, nullptr) << e.name;
    EXPECT_EQ(made->kind(), e.id) << e.name;
    EXPECT_EQ(make_follower(settings)->kind(), e.id) << e.name;
  }
  EXPECT_TRUE(builtin_follower(FollowerKind::kDrag).traits.drives_node);
  EXPECT_FALSE(builtin_follower(FollowerKind::kHybrid).traits.drives_node);
}

}  // namespace
}  // namespace softplan
