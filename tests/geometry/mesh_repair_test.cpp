// Mesh repair and classification (mesh_repair.hpp): each step on a small mesh whose answer is
// known, then the chain (repair_obstacle_mesh) and its one-line report.

#include "geometry/mesh_repair.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "geometry/measures.hpp"

namespace softplan {
namespace {

// The 1 m cube centred at the origin, 12 triangles wound outward (as tests/geometry/data/cube.obj).
TriMesh unit_cube(const Vec3& centre = {}) {
  TriMesh cube;
  cube.vertices = {{-0.5, -0.5, -0.5}, {0.5, -0.5, -0.5}, {0.5, 0.5, -0.5}, {-0.5, 0.5, -0.5},
                   {-0.5, -0.5, 0.5},  {0.5, -0.5, 0.5},  {0.5, 0.5, 0.5},  {-0.5, 0.5, 0.5}};
  cube.faces = {{0, 3, 2}, {0, 2, 1}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                {3, 7, 6}, {3, 6, 2}, {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
  translate_mesh(cube, centre);
  return cube;
}

// Every face with its own three vertices, in face order (what STL exporters write).
TriMesh soup_of(const TriMesh& mesh) {
  TriMesh soup;
  for (const Face& f : mesh.faces) {
    const auto base = static_cast<std::int32_t>(soup.vertices.size());
    for (const std::int32_t v : f)
      soup.vertices.push_back(mesh.vertices[static_cast<std::size_t>(v)]);
    soup.faces.push_back({base, base + 1, base + 2});
  }
  return soup;
}

TriMesh joined(const TriMesh& a, const TriMesh& b) {
  TriMesh out = a;
  const auto base = static_cast<std::int32_t>(a.vertices.size());
  out.vertices.insert(out.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const Face& f : b.faces) out.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  return out;
}

void flip(Face& f) { std::swap(f[1], f[2]); }

// Triangles as a set of (sorted corners, orientation about `centre`): the same geometry and
// winding whatever the numbering.
using Corner = std::array<std::int64_t, 3>;
using TriangleKey = std::tuple<Corner, Corner, Corner, int>;
std::multiset<TriangleKey> triangle_set(const TriMesh& mesh, const Vec3& centre = {}) {
  std::multiset<TriangleKey> out;
  auto round = [](const Vec3& p) {
    return Corner{std::llround(p.x * 1e6), std::llround(p.y * 1e6), std::llround(p.z * 1e6)};
  };
  for (const Face& f : mesh.faces) {
    const Vec3 a = mesh.vertices[static_cast<std::size_t>(f[0])] - centre;
    const Vec3 b = mesh.vertices[static_cast<std::size_t>(f[1])] - centre;
    const Vec3 c = mesh.vertices[static_cast<std::size_t>(f[2])] - centre;
    std::array<Corner, 3> corners{round(a), round(b), round(c)};
    std::sort(corners.begin(), corners.end());
    const double s = dot(a, cross(b, c));
    out.insert({corners[0], corners[1], corners[2], s > 0 ? 1 : (s < 0 ? -1 : 0)});
  }
  return out;
}

bool contains(const std::string& text, const std::string& fragment) {
  return text.find(fragment) != std::string::npos;
}

// ---- weld ---------------------------------------------------------------------------------

TEST(MeshRepair, WeldMergesASoupCube) {
  TriMesh soup = soup_of(unit_cube());
  ASSERT_EQ(soup.vertices.size(), 36u);
  const double tolerance = default_weld_tolerance(soup);
  EXPECT_NEAR(tolerance, 1e-6 * std::sqrt(3.0), 1e-15);
  EXPECT_EQ(weld_vertices(soup, tolerance), 28u);
  EXPECT_EQ(soup.vertices.size(), 8u);
  ASSERT_EQ(soup.faces.size(), 12u);
  EXPECT_NEAR(signed_volume(soup), 1.0, 1e-12);
  EXPECT_EQ(triangle_set(soup), triangle_set(unit_cube()));
  // The kept vertices are the first occurrences, in file order: face 0's corners come first.
  EXPECT_EQ(soup.faces[0], (Face{0, 1, 2}));
  EXPECT_EQ(soup.vertices[1].x, -0.5);
  EXPECT_EQ(soup.vertices[1].y, 0.5);
  EXPECT_EQ(soup.vertices[1].z, -0.5);
}

TEST(MeshRepair, WeldKeepsTheFileNumberingWhenNothingWelds) {
  TriMesh cube = unit_cube();
  // A non-sorted numbering, plus a vertex no face uses, must survive unchanged.
  std::reverse(cube.vertices.begin(), cube.vertices.end());
  for (Face& f : cube.faces) {
    for (std::int32_t& v : f) v = 7 - v;
  }
  cube.vertices.push_back({3, 3, 3});
  const TriMesh before = cube;
  EXPECT_EQ(weld_vertices(cube, default_weld_tolerance(cube)), 0u);
  ASSERT_EQ(cube.vertices.size(), before.vertices.size());
  for (std::size_t i = 0; i < cube.vertices.size(); ++i) {
    EXPECT_EQ(cube.vertices[i].x, before.vertices[i].x) << i;
    EXPECT_EQ(cube.vertices[i].y, before.vertices[i].y) << i;
    EXPECT_EQ(cube.vertices[i].z, before.vertices[i].z) << i;
  }
  EXPECT_EQ(cube.faces, before.faces);
}

TEST(MeshRepair, WeldMergesIntoTheFirstRepresentativeAndIsNotTransitive) {
  const double tol = 1e-3;
  TriMesh m;
  // a, b 1.5·tol apart (both kept); p within tol of both merges into the earlier, a.
  m.vertices = {{0, 0, 0}, {1.5e-3, 0, 0}, {0.75e-3, 0, 0}, {1, 1, 1}};
  m.faces = {{0, 1, 3}, {2, 1, 3}};
  EXPECT_EQ(weld_vertices(m, tol), 1u);
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.faces[1], (Face{0, 1, 2}));
  // A chain a - b - c, 0.8·tol steps: b merges into a; c is 1.6·tol from a and stays.
  TriMesh chain;
  chain.vertices = {{0, 0, 0}, {0.8e-3, 0, 0}, {1.6e-3, 0, 0}};
  EXPECT_EQ(weld_vertices(chain, tol), 1u);
  ASSERT_EQ(chain.vertices.size(), 2u);
  EXPECT_EQ(chain.vertices[1].x, 1.6e-3);
}

// Pairs of points `distance` apart in each of 26 directions, the first point at many positions
// within its hash cell (cells are 2·tol wide from the box corner, which an anchor at the origin
// pins): near each cell face, at the cell's middle (where the near-side choice flips) and
// between. Pairs sit 8 cells apart, so only the two points of a pair can weld. (Laid out in 3-D:
// CellTable's hash ignores the x cell, so a long row along x alone makes the weld quadratic.)
TriMesh straddling_pairs(double tol, double distance, std::size_t& pairs) {
  const double cell = 2.0 * tol;
  const std::array<double, 9> fractions{0.0, 1e-9,      0.1,  0.25,      0.4999999,
                                        0.5, 0.5000001, 0.75, 1.0 - 1e-9};
  std::vector<Vec3> directions;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx != 0 || dy != 0 || dz != 0)
          directions.push_back(normalized(Vec3{1.0 * dx, 1.0 * dy, 1.0 * dz}));
      }
    }
  }
  TriMesh m;
  m.vertices.push_back({0, 0, 0});  // pins the box corner: cell boundaries at multiples of `cell`
  pairs = 0;
  int slot = 0;
  for (const double fx : fractions) {
    for (const double fy : fractions) {
      for (const double fz : fractions) {
        for (const Vec3& d : directions) {
          // Slots on a 3-D lattice, 8 cells apart on each axis.
          const int i = slot % 28;
          const int j = (slot / 28) % 28;
          const int k = slot / (28 * 28);
          ++slot;
          const Vec3 p{8.0 * cell * (2 + i) + fx * cell, 8.0 * cell * (2 + j) + fy * cell,
                       8.0 * cell * (2 + k) + fz * cell};
          m.vertices.push_back(p);
          m.vertices.push_back(p + d * distance);
          ++pairs;
        }
      }
    }
  }
  return m;
}

TEST(MeshRepair, WeldMergesWithinHalfTheToleranceAcrossCellBoundaries) {
  for (const double tol : {1e-3, 0.37, 2.5e-6}) {
    std::size_t pairs = 0;
    TriMesh m = straddling_pairs(tol, 0.5 * tol, pairs);
    EXPECT_EQ(weld_vertices(m, tol), pairs) << "tol " << tol;
    EXPECT_EQ(m.vertices.size(), pairs + 1) << "tol " << tol;
  }
}

TEST(MeshRepair, WeldMergesJustInsideTheTolerance) {
  for (const double tol : {1e-3, 0.37}) {
    std::size_t pairs = 0;
    TriMesh m = straddling_pairs(tol, 0.999 * tol, pairs);
    EXPECT_EQ(weld_vertices(m, tol), pairs) << "tol " << tol;
  }
}

TEST(MeshRepair, WeldKeepsPointsBeyondTheTolerance) {
  for (const double tol : {1e-3, 0.37}) {
    for (const double factor : {2.0, 1.001}) {
      std::size_t pairs = 0;
      TriMesh m = straddling_pairs(tol, factor * tol, pairs);
      EXPECT_EQ(weld_vertices(m, tol), 0u) << "tol " << tol << " distance " << factor << "·tol";
      EXPECT_EQ(m.vertices.size(), 2 * pairs + 1);
    }
  }
}

TEST(MeshRepair, WeldWithZeroToleranceMergesOnlyExactCopies) {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3.0000000000000004}, {5, 5, 5}};
  EXPECT_EQ(weld_vertices(m, 0.0), 1u);
  EXPECT_EQ(m.vertices.size(), 4u);
}

TEST(MeshRepair, WeldOfAnEmptyMesh) {
  TriMesh m;
  EXPECT_EQ(weld_vertices(m, 1e-3), 0u);
  EXPECT_TRUE(m.vertices.empty());
}

// ---- cleaning -----------------------------------------------------------------------------

TEST(MeshRepair, ZeroAreaFacesAreDroppedAndCounted) {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {0, 0, 1e-7}};
  m.faces = {{0, 1, 2},   // area 0.5: kept
             {0, 1, 3},   // collinear: zero area
             {0, 0, 2},   // repeated vertex
             {0, 1, 4},   // area 5e-8: above the threshold below, kept
             {2, 1, 0}};  // area 0.5 (opposite winding): kept
  EXPECT_EQ(remove_degenerate_faces(m, 1e-12), 2u);
  ASSERT_EQ(m.faces.size(), 3u);
  EXPECT_EQ(m.faces[0], (Face{0, 1, 2}));
  EXPECT_EQ(m.faces[1], (Face{0, 1, 4}));
  EXPECT_EQ(m.faces[2], (Face{2, 1, 0}));
  // A threshold above the sliver's area drops it too.
  EXPECT_EQ(remove_degenerate_faces(m, 1e-7), 1u);
  EXPECT_EQ(m.faces.size(), 2u);
}

TEST(MeshRepair, DuplicateFacesSameWindingAreDropped) {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.faces = {{0, 1, 2}, {1, 2, 0}, {0, 1, 3}, {2, 0, 1}};  // rotations wind the same way
  const DuplicateCounts counts = remove_duplicate_faces(m);
  EXPECT_EQ(counts.same_winding, 2u);
  EXPECT_EQ(counts.opposite_winding, 0u);
  ASSERT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(m.faces[0], (Face{0, 1, 2})) << "the first of the set is kept";
  EXPECT_EQ(m.faces[1], (Face{0, 1, 3}));
}

TEST(MeshRepair, OppositeWindingPairIsCountedAsDoubleSidedAndOneSideKept) {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.faces = {{1, 0, 2}, {0, 3, 1}, {2, 0, 1}, {0, 1, 2}};
  // {1,0,2} first; {2,0,1} is the opposite winding of it, {0,1,2} too.
  const DuplicateCounts counts = remove_duplicate_faces(m);
  EXPECT_EQ(counts.same_winding, 0u);
  EXPECT_EQ(counts.opposite_winding, 2u);
  ASSERT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(m.faces[0], (Face{1, 0, 2}));
  EXPECT_EQ(m.faces[1], (Face{0, 3, 1}));
  // Each winding against each.
  TriMesh both;
  both.vertices = m.vertices;
  both.faces = {{0, 1, 2}, {0, 2, 1}, {1, 2, 0}, {2, 1, 0}};
  const DuplicateCounts mixed = remove_duplicate_faces(both);
  EXPECT_EQ(mixed.same_winding, 1u);
  EXPECT_EQ(mixed.opposite_winding, 2u);
  EXPECT_EQ(both.faces.size(), 1u);
}

TEST(MeshRepair, UnusedVerticesAreDroppedAndFacesRenumbered) {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {9, 9, 9}, {1, 0, 0}, {8, 8, 8}, {0, 1, 0}, {7, 7, 7}};
  m.faces = {{0, 2, 4}, {4, 2, 0}};
  EXPECT_EQ(remove_unused_vertices(m), 3u);
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.vertices[1].x, 1.0);
  EXPECT_EQ(m.vertices[2].y, 1.0);
  EXPECT_EQ(m.faces[0], (Face{0, 1, 2}));
  EXPECT_EQ(m.faces[1], (Face{2, 1, 0}));
  EXPECT_EQ(remove_unused_vertices(m), 0u);
}

// ---- parts and classification -------------------------------------------------------------

TEST(MeshRepair, FacePartsSplitsTwoSeparateCubes) {
  const TriMesh two = joined(unit_cube(), unit_cube({3, 0, 0}));
  const std::vector<std::int32_t> parts = face_parts(two);
  ASSERT_EQ(parts.size(), 24u);
  for (std::size_t f = 0; f < 24; ++f) EXPECT_EQ(parts[f], f < 12 ? 0 : 1) << f;
  // Numbered by first appearance: interleave the faces, second cube first.
  TriMesh mixed = two;
  mixed.faces.clear();
  for (std::size_t f = 0; f < 12; ++f) {
    mixed.faces.push_back(two.faces[12 + f]);
    mixed.faces.push_back(two.faces[f]);
  }
  const std::vector<std::int32_t> mixed_parts = face_parts(mixed);
  for (std::size_t f = 0; f < 24; ++f) EXPECT_EQ(mixed_parts[f], f % 2 == 0 ? 0 : 1) << f;
}

TEST(MeshRepair, FacePartsJoinsFacesSharingOnlyAVertex) {
  TriMesh m;
  m.vertices = {{0, 0, 0},  {1, 0, 0}, {0, 1, 0}, {-1, 0, 0},
                {0, -1, 0}, {5, 5, 5}, {6, 5, 5}, {5, 6, 5}};
  m.faces = {{0, 1, 2}, {5, 6, 7}, {0, 3, 4}};
  EXPECT_EQ(face_parts(m), (std::vector<std::int32_t>{0, 1, 0}));
}

TEST(MeshRepair, ClosedCubeIsASolid) {
  TriMesh cube = unit_cube();
  RepairSummary s;
  const Result<std::vector<MeshPart>> parts = classify_parts(cube, MeshSides::kAuto, s, "cube");
  ASSERT_TRUE(parts.ok());
  ASSERT_EQ(parts->size(), 1u);
  EXPECT_TRUE(parts.value()[0].solid);
  EXPECT_EQ(parts.value()[0].first_face, 0);
  EXPECT_EQ(parts.value()[0].end_face, 12);
  EXPECT_EQ(s.solids, 1u);
  EXPECT_EQ(s.sheets, 0u);
  EXPECT_EQ(s.rewound_faces, 0u);
  EXPECT_EQ(s.flipped_solids, 0u);
  EXPECT_EQ(cube.faces, unit_cube().faces) << "nothing to change";
}

TEST(MeshRepair, InwardWoundCubeIsFlippedOutward) {
  TriMesh cube = unit_cube();
  for (Face& f : cube.faces) flip(f);
  ASSERT_NEAR(signed_volume(cube), -1.0, 1e-12);
  RepairSummary s;
  const Result<std::vector<MeshPart>> parts = classify_parts(cube, MeshSides::kAuto, s, "cube");
  ASSERT_TRUE(parts.ok());
  ASSERT_EQ(parts->size(), 1u);
  EXPECT_TRUE(parts.value()[0].solid);
  EXPECT_EQ(s.flipped_solids, 1u);
  EXPECT_EQ(s.rewound_faces, 0u);
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-12);
  EXPECT_EQ(triangle_set(cube), triangle_set(unit_cube()));
}

// One face of the cube flipped: that face is rewound and the part is a solid. The summary counts
// what changed, so one face, whichever face it is.
void expect_one_face_rewound(std::size_t bad_face) {
  SCOPED_TRACE("flipped face " + std::to_string(bad_face));
  TriMesh cube = unit_cube();
  flip(cube.faces[bad_face]);
  RepairSummary s;
  const Result<std::vector<MeshPart>> parts = classify_parts(cube, MeshSides::kAuto, s, "cube");
  ASSERT_TRUE(parts.ok());
  ASSERT_EQ(parts->size(), 1u);
  EXPECT_TRUE(parts.value()[0].solid);
  EXPECT_EQ(s.solids, 1u);
  EXPECT_NEAR(signed_volume(cube), 1.0, 1e-12);
  EXPECT_EQ(triangle_set(cube), triangle_set(unit_cube()));
  EXPECT_EQ(s.rewound_faces, 1u);
  EXPECT_EQ(s.flipped_solids, 0u);
}

TEST(MeshRepair, CubeWithOneFlippedFaceIsRewound) { expect_one_face_rewound(5); }

TEST(MeshRepair, CubeWithItsFirstFaceFlippedCountsOneRewoundFace) {
  // The orientation search starts at the part's first face; when that face is the odd one, the
  // other eleven disagree with it. The mesh comes out right either way, but the notice must not
  // say "rewound 11 faces ... turned 1 inward-wound solid outward" for a file with one bad face.
  expect_one_face_rewound(0);
}

TEST(MeshRepair, OpenBoxIsASheet) {
  TriMesh box = unit_cube();
  box.faces.erase(box.faces.begin() + 2, box.faces.begin() + 4);  // the +z side: 5 sides left
  ASSERT_EQ(box.faces.size(), 10u);
  RepairSummary s;
  const Result<std::vector<MeshPart>> parts = classify_parts(box, MeshSides::kAuto, s, "box");
  ASSERT_TRUE(parts.ok());
  ASSERT_EQ(parts->size(), 1u);
  EXPECT_FALSE(parts.value()[0].solid);
  EXPECT_EQ(s.sheets, 1u);
  EXPECT_EQ(s.solids, 0u);
  EXPECT_EQ(s.rewound_faces, 0u);
  EXPECT_EQ(s.flipped_solids, 0u);
}

TEST(MeshRepair, SolidAndSheetPartsAreGroupedAndClassifiedEach) {
  TriMesh open = unit_cube({3, 0, 0});
  open.faces.pop_back();
  TriMesh inward = unit_cube({-3, 0, 0});
  for (Face& f : inward.faces) flip(f);
  // Interleave the faces of a closed cube and an open one; then an inward-wound cube.
  const TriMesh a = unit_cube();
  TriMesh mesh = joined(joined(a, open), inward);
  mesh.faces.clear();
  for (std::size_t f = 0; f < 12; ++f) {
    mesh.faces.push_back(a.faces[f]);
    if (f < 11)
      mesh.faces.push_back({open.faces[f][0] + 8, open.faces[f][1] + 8, open.faces[f][2] + 8});
  }
  for (const Face& f : inward.faces) mesh.faces.push_back({f[0] + 16, f[1] + 16, f[2] + 16});
  RepairSummary s;
  const Result<std::vector<MeshPart>> parts = classify_parts(mesh, MeshSides::kAuto, s, "three");
  ASSERT_TRUE(parts.ok());
  ASSERT_EQ(parts->size(), 3u);
  EXPECT_EQ(parts.value()[0].first_face, 0);
  EXPECT_EQ(parts.value()[0].end_face, 12);
  EXPECT_EQ(parts.value()[1].first_face, 12);
  EXPECT_EQ(parts.value()[1].end_face, 23);
  EXPECT_EQ(parts.value()[2].first_face, 23);
  EXPECT_EQ(parts.value()[2].end_face, 35);
  EXPECT_TRUE(parts.value()[0].solid);
  EXPECT_FALSE(parts.value()[1].solid);
  EXPECT_TRUE(parts.value()[2].solid);
  EXPECT_EQ(s.solids, 2u);
  EXPECT_EQ(s.sheets, 1u);
  EXPECT_EQ(s.flipped_solids, 1u);
  // Faces stay in their part's range: the first 12 are the first cube's, in their order.
  for (std::size_t f = 0; f < 12; ++f) EXPECT_EQ(mesh.faces[f], a.faces[f]) << f;
  TriMesh third;
  third.vertices = mesh.vertices;
  third.faces.assign(mesh.faces.begin() + 23, mesh.faces.end());
  EXPECT_NEAR(signed_volume(third), 1.0, 1e-12);
}

TEST(MeshRepair, SidesSolidWithAnOpenPartIsAnErrorNamingThePart) {
  TriMesh open = unit_cube({3, 0, 0});
  open.faces.erase(open.faces.begin() + 2, open.faces.begin() + 4);
  TriMesh mesh = joined(unit_cube(), open);
  RepairSummary s;
  const Result<std::vector<MeshPart>> parts =
      classify_parts(mesh, MeshSides::kSolid, s, "rock.stl");
  ASSERT_FALSE(parts.ok());
  ASSERT_EQ(parts.diagnostics().size(), 1u);
  const Diagnostic& d = parts.diagnostics()[0];
  EXPECT_EQ(d.severity, Severity::kError);
  EXPECT_EQ(d.where.file, "rock.stl");
  EXPECT_EQ(d.message,
            "sides: solid, but part 1 is not closed (4 faces have an open or non-manifold edge)");
}

TEST(MeshRepair, SidesSolidOnClosedPartsIsFine) {
  TriMesh mesh = joined(unit_cube(), unit_cube({3, 0, 0}));
  RepairSummary s;
  const Result<std::vector<MeshPart>> parts = classify_parts(mesh, MeshSides::kSolid, s, "two");
  ASSERT_TRUE(parts.ok());
  ASSERT_EQ(parts->size(), 2u);
  EXPECT_TRUE(parts.value()[0].solid && parts.value()[1].solid);
  EXPECT_EQ(s.solids, 2u);
}

TEST(MeshRepair, SidesTwoSidedMakesEverythingASheet) {
  TriMesh inward = unit_cube({3, 0, 0});
  for (Face& f : inward.faces) flip(f);
  TriMesh mesh = joined(unit_cube(), inward);
  const TriMesh before = mesh;
  RepairSummary s;
  const Result<std::vector<MeshPart>> parts = classify_parts(mesh, MeshSides::kTwoSided, s, "two");
  ASSERT_TRUE(parts.ok());
  ASSERT_EQ(parts->size(), 2u);
  EXPECT_FALSE(parts.value()[0].solid);
  EXPECT_FALSE(parts.value()[1].solid);
  EXPECT_EQ(s.sheets, 2u);
  EXPECT_EQ(s.solids, 0u);
  EXPECT_EQ(s.flipped_solids, 0u) << "a sheet has no inside to turn outward";
  EXPECT_EQ(s.rewound_faces, 0u);
  EXPECT_EQ(mesh.faces, before.faces);
}

// ---- the chain ----------------------------------------------------------------------------

TEST(MeshRepair, DoubleSidedSoupPlateGivesOneNotice) {
  // A 2 m square of two triangles, exported double-sided as a soup: 4 triangles, 12 vertices.
  TriMesh plate;
  plate.vertices = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
  plate.faces = {{0, 2, 1}, {0, 3, 2}, {0, 1, 2}, {0, 2, 3}};
  const Result<RepairedMesh> r =
      repair_obstacle_mesh(soup_of(plate), MeshSides::kAuto, "plate.stl");
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.diagnostics().size(), 1u);
  const Diagnostic& notice = r.diagnostics()[0];
  EXPECT_EQ(notice.severity, Severity::kNotice);
  EXPECT_EQ(notice.where.file, "plate.stl");
  EXPECT_TRUE(contains(notice.message, "double-sided")) << notice.message;
  EXPECT_TRUE(contains(notice.message, "welded")) << notice.message;
  EXPECT_TRUE(contains(notice.message, "welded 8 vertices")) << notice.message;
  EXPECT_TRUE(contains(notice.message, "kept one side of 2 double-sided face pairs"))
      << notice.message;
  EXPECT_TRUE(contains(notice.message, "0 solids, 1 two-sided sheet")) << notice.message;
  const RepairSummary& s = r->summary;
  EXPECT_EQ(s.welded_vertices, 8u);
  EXPECT_EQ(s.double_sided_pairs, 2u);
  EXPECT_EQ(s.duplicate_faces, 0u);
  EXPECT_EQ(s.degenerate_faces, 0u);
  EXPECT_EQ(s.sheets, 1u);
  EXPECT_EQ(r->mesh.vertices.size(), 4u);
  ASSERT_EQ(r->mesh.faces.size(), 2u);
  ASSERT_EQ(r->parts.size(), 1u);
  EXPECT_FALSE(r->parts[0].solid);
  EXPECT_NEAR(surface_area(r->mesh), 4.0, 1e-12);
}

TEST(MeshRepair, CleanMeshNeedsNoRepairs) {
  const Result<RepairedMesh> r = repair_obstacle_mesh(unit_cube(), MeshSides::kAuto, "cube.obj");
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.diagnostics().empty()) << r.diagnostics()[0].message;
  EXPECT_FALSE(any_repairs(r->summary));
  const std::string text = describe_repairs(r->summary);
  EXPECT_TRUE(contains(text, "no repairs needed")) << text;
  EXPECT_EQ(text, "1 solid, 0 two-sided sheets; no repairs needed");
  EXPECT_NEAR(r->summary.weld_tolerance, 1e-6 * std::sqrt(3.0), 1e-15);
  EXPECT_EQ(r->mesh.faces, unit_cube().faces);
}

TEST(MeshRepair, DescribeRepairsListsEveryChange) {
  RepairSummary s;
  s.solids = 2;
  s.sheets = 1;
  s.welded_vertices = 1;
  s.degenerate_faces = 3;
  s.duplicate_faces = 1;
  s.double_sided_pairs = 1;
  s.unused_vertices = 2;
  s.rewound_faces = 4;
  s.flipped_solids = 1;
  s.weld_tolerance = 1.7320508e-6;
  EXPECT_TRUE(any_repairs(s));
  EXPECT_EQ(describe_repairs(s),
            "2 solids, 1 two-sided sheet; welded 1 vertex, dropped 3 zero-area faces, dropped 1 "
            "duplicate face, kept one side of 1 double-sided face pair, dropped 2 vertices no face "
            "uses, rewound 4 faces for a consistent winding, turned 1 inward-wound solid outward "
            "(weld tolerance 1.73e-06 m)");
}

TEST(MeshRepair, RepairOfASoupCubeWoundInward) {
  TriMesh cube = unit_cube();
  for (Face& f : cube.faces) flip(f);
  TriMesh soup = soup_of(cube);
  soup.faces.push_back(soup.faces[3]);  // a duplicate
  // A zero-area sliver: two corners of face 4 (cube vertices 0 and 5) and their midpoint.
  ASSERT_EQ(soup.faces[4], (Face{12, 13, 14}));
  const Vec3 mid = (soup.vertices[12] + soup.vertices[13]) * 0.5;
  soup.vertices.push_back(mid);
  soup.faces.push_back({12, 13, static_cast<std::int32_t>(soup.vertices.size() - 1)});
  soup.vertices.push_back({7, 7, 7});  // no face uses it
  const Result<RepairedMesh> r = repair_obstacle_mesh(soup, MeshSides::kAuto, "cube.stl");
  ASSERT_TRUE(r.ok());
  const RepairSummary& s = r->summary;
  EXPECT_EQ(s.welded_vertices, 28u);
  EXPECT_EQ(s.duplicate_faces, 1u);
  EXPECT_EQ(s.degenerate_faces, 1u);
  EXPECT_EQ(s.unused_vertices, 2u) << "the far vertex and the sliver's midpoint";
  EXPECT_EQ(s.flipped_solids, 1u);
  EXPECT_EQ(s.solids, 1u);
  ASSERT_EQ(r.diagnostics().size(), 1u);
  EXPECT_EQ(r->mesh.vertices.size(), 8u);
  EXPECT_EQ(r->mesh.faces.size(), 12u);
  EXPECT_NEAR(signed_volume(r->mesh), 1.0, 1e-12);
  EXPECT_EQ(triangle_set(r->mesh), triangle_set(unit_cube()));
}

TEST(MeshRepair, NothingLeftAfterCleaningIsAnError) {
  TriMesh slivers;
  slivers.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  slivers.faces = {{0, 1, 2}, {1, 2, 3}};
  const Result<RepairedMesh> r = repair_obstacle_mesh(slivers, MeshSides::kAuto, "flat.obj");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics()[0].where.file, "flat.obj");
  EXPECT_TRUE(
      contains(r.diagnostics()[0].message, "no faces left after dropping 2 degenerate faces"))
      << r.diagnostics()[0].message;
}

TEST(MeshRepair, RepairWithSidesSolidOnAnOpenMeshFails) {
  TriMesh box = unit_cube();
  box.faces.erase(box.faces.begin() + 2, box.faces.begin() + 4);
  const Result<RepairedMesh> r = repair_obstacle_mesh(box, MeshSides::kSolid, "box.obj");
  ASSERT_FALSE(r.ok());
  ASSERT_FALSE(r.diagnostics().empty());
  EXPECT_TRUE(contains(r.diagnostics()[0].message, "sides: solid, but part 0 is not closed"))
      << r.diagnostics()[0].message;
}

TEST(MeshRepair, LargeMixedSizeMeshRepairs) {
  // Two huge triangles (1 km) and a 250 × 100 grid of 0.1 m quads as a soup: 50 000 small
  // triangles whose 150 000 corners weld to the grid's 251 × 101 vertices.
  TriMesh m;
  m.vertices = {{-500, 100, -500}, {500, 100, -500}, {0, 100, 500},
                {-500, -100, 500}, {0, -100, -500},  {500, -100, 500}};
  m.faces = {{0, 1, 2}, {3, 4, 5}};
  constexpr int kNx = 250;
  constexpr int kNz = 100;
  constexpr double kStep = 0.1;
  for (int j = 0; j < kNz; ++j) {
    for (int i = 0; i < kNx; ++i) {
      const Vec3 p00{i * kStep, 0, j * kStep};
      const Vec3 p10{(i + 1) * kStep, 0, j * kStep};
      const Vec3 p01{i * kStep, 0, (j + 1) * kStep};
      const Vec3 p11{(i + 1) * kStep, 0, (j + 1) * kStep};
      for (const std::array<Vec3, 3>& t :
           {std::array<Vec3, 3>{p00, p01, p10}, std::array<Vec3, 3>{p10, p01, p11}}) {
        const auto base = static_cast<std::int32_t>(m.vertices.size());
        m.vertices.insert(m.vertices.end(), t.begin(), t.end());
        m.faces.push_back({base, base + 1, base + 2});
      }
    }
  }
  ASSERT_EQ(m.faces.size(), 50002u);
  const Result<RepairedMesh> r = repair_obstacle_mesh(std::move(m), MeshSides::kAuto, "mixed.stl");
  ASSERT_TRUE(r.ok());
  const RepairSummary& s = r->summary;
  EXPECT_EQ(s.welded_vertices, 150000u - 251u * 101u);
  EXPECT_EQ(s.degenerate_faces, 0u);
  EXPECT_EQ(s.duplicate_faces, 0u);
  EXPECT_EQ(s.double_sided_pairs, 0u);
  EXPECT_EQ(s.unused_vertices, 0u);
  EXPECT_EQ(s.sheets, 3u);
  EXPECT_EQ(s.solids, 0u);
  EXPECT_EQ(r->mesh.vertices.size(), 6u + 251u * 101u);
  EXPECT_EQ(r->mesh.faces.size(), 50002u);
  ASSERT_EQ(r->parts.size(), 3u);
  EXPECT_EQ(r->parts[0].end_face - r->parts[0].first_face, 1);
  EXPECT_EQ(r->parts[1].end_face - r->parts[1].first_face, 1);
  EXPECT_EQ(r->parts[2].end_face - r->parts[2].first_face, 50000);
}

}  // namespace
}  // namespace softplan
