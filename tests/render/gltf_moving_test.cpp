// The GLB of a run with a moving obstacle: its node carries one translation per frame (in its
// extras and as a STEP translation channel), equal to the motion's offset at each frame's
// simulator time relative to the first frame.

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstring>

#include "geometry/generators.hpp"
#include "scene_geometry.hpp"
#include "softplan/render/gltf_export.hpp"

namespace softplan::render {
namespace {

Scene door_scene() {
  Scene scene;
  scene.world.bounds = {{-2, -2, -2}, {2, 2, 2}};
  Obstacle wall;
  wall.kind = ObstacleKind::kBox;
  wall.name = "wall";
  wall.center = {0, 0, -1};
  wall.half_extents = {0.1, 0.5, 0.5};
  Obstacle door = wall;
  door.name = "door";
  door.center = {0, 0, 0};
  door.motion.kind = MotionKind::kLinear;
  door.motion.velocity = {0, 0, 0.5};
  scene.obstacles = {wall, door};
  return scene;
}

// Moving obstacles are not part of the static scene; build_moving_triangles puts them at t.
TEST(GltfMoving, MovingObstaclesAreDrawnWhereTheyAreAtTheTime) {
  const Scene scene = door_scene();
  EXPECT_EQ(detail::build_static_scene(scene).solid_triangles.size(), 36U);  // the wall only
  std::vector<detail::LitVertex> at0;
  std::vector<detail::LitVertex> at2;
  detail::build_moving_triangles(scene.obstacles, 0.0, at0);
  detail::build_moving_triangles(scene.obstacles, 2.0, at2);
  ASSERT_EQ(at0.size(), 36U);
  ASSERT_EQ(at2.size(), 36U);
  for (std::size_t i = 0; i < at0.size(); ++i) {
    EXPECT_FLOAT_EQ(at2[i].position[2] - at0[i].position[2], 1.0F);  // 0.5 m/s for 2 s
    EXPECT_FLOAT_EQ(at2[i].position[0], at0[i].position[0]);
  }
}

TEST(GltfMoving, TheMovingNodeHasATranslationPerFrame) {
  const Scene scene = door_scene();
  const TriMesh body = make_icosphere(1, 0.2);
  FrameLogHeader header;
  header.node_count = static_cast<std::uint32_t>(body.vertices.size());
  header.faces = body.faces;
  std::vector<LoggedFrame> frames(3);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    frames[k].time = 0.1 * static_cast<double>(k);  // the run clock
    frames[k].positions = body.vertices;
    frames[k].node_strain.assign(body.vertices.size(), 0.0);
    FrameStatus status;
    status.world_time = 1.0 + static_cast<double>(k);  // the simulator's clock differs
    frames[k].status = status;
  }
  Camera camera;
  Result<std::vector<std::uint8_t>> glb =
      export_run_glb(scene, header, frames, nullptr, camera, 1.0);
  ASSERT_TRUE(glb.ok());
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error;
  std::string warning;
  ASSERT_TRUE(loader.LoadBinaryFromMemory(&model, &error, &warning, glb->data(),
                                          static_cast<unsigned>(glb->size())))
      << error;
  int moving = -1;
  for (std::size_t n = 0; n < model.nodes.size(); ++n)
    if (model.nodes[n].extras.Has("softplan_frame_translations")) moving = static_cast<int>(n);
  ASSERT_GE(moving, 0);
  const int accessor = model.nodes[static_cast<std::size_t>(moving)]
                           .extras.Get("softplan_frame_translations")
                           .GetNumberAsInt();
  const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(accessor)];
  ASSERT_EQ(a.count, 3U);
  const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const unsigned char* data = model.buffers[static_cast<std::size_t>(view.buffer)].data.data() +
                              view.byteOffset + a.byteOffset;
  for (std::size_t k = 0; k < 3; ++k) {
    float xyz[3];
    std::memcpy(xyz, data + 12 * k, 12);
    EXPECT_FLOAT_EQ(xyz[2], 0.5F * static_cast<float>(k));  // offset(1 + k) − offset(1)
    EXPECT_FLOAT_EQ(xyz[0], 0.0F);
  }
  bool channel = false;
  for (const tinygltf::AnimationChannel& c : model.animations.at(0).channels)
    channel = channel || (c.target_node == moving && c.target_path == "translation");
  EXPECT_TRUE(channel);
}

}  // namespace
}  // namespace softplan::render
