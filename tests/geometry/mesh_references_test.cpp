// The files a mesh refers to (mesh_references.hpp): only regular files inside the mesh's own
// folder, symlinks resolved, whoever asks: Assimp through GuardedIOSystem (which records what
// it refused), the glTF checks, and the OBJ material libraries tinyobjloader opens.

#include "geometry/mesh_references.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <assimp/IOStream.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "geometry/mesh_import.hpp"
#include "geometry/mesh_import_helpers.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;
using detail::GuardedIOSystem;
using detail::MeshFolder;
using mesh_test::all_messages;
using mesh_test::expect_error_at;
using mesh_test::import_promptly;
using mesh_test::scratch_dir;

void write_at(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

// scratch/refs/{mesh.gltf, beside.bin, sub/deeper.bin, fifo, dir/, out.bin -> ../secret.bin}
// and scratch/secret.bin.
struct Layout {
  fs::path dir = scratch_dir() / "refs";
  fs::path mesh = dir / "mesh.gltf";
  Layout() {
    fs::create_directories(dir / "sub");
    fs::create_directories(dir / "dir");
    write_at(mesh, "{}");
    write_at(dir / "beside.bin", "x");
    write_at(dir / "sub" / "deeper.bin", "x");
    write_at(scratch_dir() / "secret.bin", "x");
    std::error_code ec;
    fs::create_symlink(scratch_dir() / "secret.bin", dir / "out.bin", ec);
    ::mkfifo((dir / "fifo").c_str(), 0600);
  }
};

TEST(MeshReferences, OnlyRegularFilesInsideTheMeshFolder) {
  const Layout l;
  const MeshFolder folder(l.mesh.string());
  EXPECT_EQ(folder.reference_refusal("beside.bin"), std::nullopt);
  EXPECT_EQ(folder.reference_refusal("sub/deeper.bin"), std::nullopt);
  EXPECT_EQ(folder.reference_refusal("sub/../beside.bin"), std::nullopt);
  EXPECT_EQ(folder.reference_refusal("fifo"), "is a FIFO, not a regular file");
  EXPECT_EQ(folder.reference_refusal("dir"), "is a directory, not a regular file");
  EXPECT_EQ(folder.reference_refusal("nothing.bin"), "does not exist");
  for (const std::string outside : {"../secret.bin", "out.bin", "sub/../../secret.bin"}) {
    const std::optional<std::string> why = folder.reference_refusal(outside);
    ASSERT_TRUE(why.has_value()) << outside;
    EXPECT_NE(why->find("is outside the mesh's folder"), std::string::npos) << *why;
  }
  EXPECT_NE(folder.reference_refusal("/etc/passwd")->find("is an absolute path"),
            std::string::npos);
}

TEST(MeshReferences, GuardedIoSystemRefusesAndRecordsWithoutOpening) {
  const Layout l;
  const MeshFolder folder(l.mesh.string());
  std::vector<GuardedIOSystem::Refusal> refused;
  GuardedIOSystem io(folder, refused);
  // The FIFO would block DefaultIOSystem::Exists and Open for ever; here both return at once.
  EXPECT_FALSE(io.Exists((l.dir / "fifo").c_str()));
  EXPECT_EQ(io.Open((l.dir / "fifo").c_str(), "rb"), nullptr);
  EXPECT_EQ(io.Open((l.dir / "out.bin").c_str(), "rb"), nullptr);
  EXPECT_EQ(io.Open("/etc/passwd", "rb"), nullptr);
  EXPECT_EQ(io.Open((l.dir / "beside.bin").c_str(), "wb"), nullptr) << "never for writing";
  ASSERT_EQ(refused.size(), 3u);  // the FIFO once, however often it was asked for
  EXPECT_EQ(refused[0].path, (l.dir / "fifo").string());
  EXPECT_EQ(refused[0].why, "is a FIFO, not a regular file");
  EXPECT_FALSE(refused[0].missing);
  EXPECT_NE(refused[1].why.find("outside the mesh's folder"), std::string::npos);
  Assimp::IOStream* beside = io.Open((l.dir / "beside.bin").c_str(), "rb");
  ASSERT_NE(beside, nullptr);
  EXPECT_EQ(beside->FileSize(), 1u);
  io.Close(beside);
  Assimp::IOStream* itself = io.Open(l.mesh.c_str(), "rb");
  ASSERT_NE(itself, nullptr) << "the mesh file itself";
  io.Close(itself);
  EXPECT_FALSE(io.Exists((l.dir / "nothing.bin").c_str()));
  ASSERT_EQ(refused.size(), 4u);
  EXPECT_TRUE(refused[3].missing);
}

TEST(MeshReferences, ObjMaterialLibraryThatIsAFifoIsRefusedPromptly) {
  const fs::path dir = scratch_dir() / "obj_mtl";
  fs::create_directories(dir);
  const fs::path fifo = dir / "materials.mtl";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string obj =
      "# a triangle\nmtllib   materials.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  write_at(dir / "tri.obj", obj);
  const std::string path = (dir / "tri.obj").string();
  expect_error_at(import_promptly(path, fifo.string()), path, 2, 10,
                  "mtllib 'materials.mtl' is a FIFO, not a regular file");
  write_at(dir / "up.obj", "mtllib ok.mtl ../../../../../../../dev/zero\nv 0 0 0\nf 1 1 1\n");
  expect_error_at(import_mesh((dir / "up.obj").string()), (dir / "up.obj").string(), 1, 15,
                  "is outside the mesh's folder");
  // A missing library costs only the materials, which are not used.
  write_at(dir / "missing.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const Result<TriMesh> r = import_mesh((dir / "missing.obj").string());
  EXPECT_TRUE(r.ok()) << all_messages(r.diagnostics());
}

}  // namespace
}  // namespace softplan
