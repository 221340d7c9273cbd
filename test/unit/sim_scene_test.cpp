// Objects and scenes: mesh loading, object folders, procedural objects, seeded settling.
#include "haf_grasp/sim/convex_parts.hpp"
#include "haf_grasp/sim/error.hpp"
#include "haf_grasp/sim/scene.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <cstdio>
#include <fstream>

using namespace haf_grasp::sim;

namespace {

std::string tempDir(const std::string& name) {
  const std::string dir = std::string(::testing::TempDir()) + "/" + name;
  ::mkdir(dir.c_str(), 0755);
  return dir;
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

const char* kAsciiTetra =
    "solid t\n"
    "facet normal 0 0 -1\n outer loop\n vertex 0 0 0\n vertex 0.05 0 0\n vertex 0 0.05 0\n "
    "endloop\nendfacet\n"
    "facet normal 0 -1 0\n outer loop\n vertex 0 0 0\n vertex 0.05 0 0\n vertex 0 0 0.05\n "
    "endloop\nendfacet\n"
    "facet normal -1 0 0\n outer loop\n vertex 0 0 0\n vertex 0 0.05 0\n vertex 0 0 0.05\n "
    "endloop\nendfacet\n"
    "facet normal 1 1 1\n outer loop\n vertex 0.05 0 0\n vertex 0 0.05 0\n vertex 0 0 0.05\n "
    "endloop\nendfacet\n"
    "endsolid t\n";

std::string sharedYcb() { return std::string(HAF_SHARED_DIR) + "/data/objects/ycb"; }
bool haveShared() {
  struct stat st;
  return ::stat((sharedYcb() + "/masses.tsv").c_str(), &st) == 0;
}

}  // namespace

TEST(SimMesh, AsciiStlAndObjAgree) {
  const std::string dir = tempDir("sim_mesh_formats");
  writeText(dir + "/tetra.stl", kAsciiTetra);
  writeText(
      dir + "/tetra.obj",
      "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2/1 3/1 4/1\n");
  const TriangleMesh a = loadMesh(dir + "/tetra.stl");
  const TriangleMesh b = loadMesh(dir + "/tetra.obj");
  EXPECT_EQ(a.vertices.size(), 4u);  // corners were welded
  EXPECT_EQ(a.triangles.size(), 4u);
  EXPECT_EQ(b.triangles.size(), 4u);
  EXPECT_NEAR(convexVolume(convexHull(a.vertices)), 0.05 * 0.05 * 0.05 / 6, 1e-9);
  EXPECT_NEAR(convexVolume(convexHull(b.vertices)), 0.05 * 0.05 * 0.05 / 6, 1e-9);
}

TEST(SimMesh, BinaryStlRoundTrip) {
  const std::string path = tempDir("sim_mesh_bin") + "/tetra.stl";
  // Header deliberately starts with "solid", as some exporters write it.
  std::string data(80, ' ');
  data.replace(0, 5, "solid");
  const float tris[4][9] = {{0, 0, 0, .05f, 0, 0, 0, .05f, 0},
                            {0, 0, 0, .05f, 0, 0, 0, 0, .05f},
                            {0, 0, 0, 0, .05f, 0, 0, 0, .05f},
                            {.05f, 0, 0, 0, .05f, 0, 0, 0, .05f}};
  const std::uint32_t n = 4;
  data.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    const float normal[3] = {0, 0, 0};
    data.append(reinterpret_cast<const char*>(normal), 12);
    data.append(reinterpret_cast<const char*>(t), 36);
    data.append(2, '\0');
  }
  writeText(path, data);
  const TriangleMesh m = loadMesh(path);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_NEAR(m.maxCorner().z(), 0.05, 1e-7);
}

TEST(SimMesh, BadMeshesNameTheFile) {
  const std::string dir = tempDir("sim_mesh_bad");
  writeText(dir + "/flat.obj", "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nf 1 2 3\n");
  try {
    loadMesh(dir + "/flat.obj");
    FAIL() << "degenerate mesh accepted";
  } catch (const SimError& e) {
    EXPECT_EQ(e.code(), SimErrorCode::kBadMesh);
    EXPECT_NE(std::string(e.what()).find("flat.obj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos) << e.what();
  }
  writeText(dir + "/junk.stl", "hello");
  try {
    loadMesh(dir + "/junk.stl");
    FAIL() << "junk accepted";
  } catch (const SimError& e) {
    EXPECT_EQ(e.code(), SimErrorCode::kBadMesh);
    EXPECT_NE(std::string(e.what()).find("junk.stl"), std::string::npos) << e.what();
  }
  try {
    loadMesh(dir + "/absent.stl");
    FAIL() << "missing file accepted";
  } catch (const SimError& e) {
    EXPECT_EQ(e.code(), SimErrorCode::kIo);
    EXPECT_NE(std::string(e.what()).find("absent.stl"), std::string::npos) << e.what();
  }
}

TEST(SimObjects, DegeneratePartOrNoVolumeIsRefusedWithTheFileNamed) {
  const std::string dir = tempDir("sim_mesh_degenerate_part");
  // A tetrahedron plus a separate flat triangle: the triangle would be a collision part with
  // no volume (no mass, no contacts), so the file is refused rather than silently thinned.
  writeText(dir + "/with_flat_part.obj",
            "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"
            "v 0.1 0 0\nv 0.15 0 0\nv 0.1 0.05 0\nf 5 6 7\n");
  // A tilted sheet: its bounding box is not thin, but it encloses no volume.
  writeText(dir + "/tilted_sheet.obj",
            "v 0 0 0\nv 0.05 0 0\nv 0 0.05 0.05\nv 0.05 0.05 0.05\nf 1 2 3\nf 2 4 3\n");
  const std::pair<const char*, const char*> cases[] = {{"with_flat_part.obj", "part 2 of 2"},
                                                       {"tilted_sheet.obj", "part 1 of 1"}};
  for (const auto& [file, part] : cases) {
    try {
      loadMeshModel(dir + "/" + file, 0.1);
      FAIL() << file << " accepted";
    } catch (const SimError& e) {
      EXPECT_EQ(e.code(), SimErrorCode::kBadMesh);
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
    }
  }
  EXPECT_THROW(loadMeshModel(dir + "/with_flat_part.obj", 0.0), SimError);
}

namespace {

// ASCII STL facets of the axis-aligned box [x0, x1] x [y0, y1] x [z0, z1] in cm (12 triangles).
// The loader welds equal corners, also across boxes, as V-HACD hulls stored as one mesh share
// the vertices where they touch.
std::string stlBox(double x0, double y0, double z0, double x1, double y1, double z1) {
  auto corner = [&](int k) {
    return std::to_string((k & 1 ? x1 : x0) / 100) + " " + std::to_string((k & 2 ? y1 : y0) / 100) +
           " " + std::to_string((k & 4 ? z1 : z0) / 100);
  };
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  std::string s;
  for (const auto& t : f)
    s += "facet normal 0 0 0\n outer loop\n vertex " + corner(t[0]) + "\n vertex " + corner(t[1]) +
         "\n vertex " + corner(t[2]) + "\n endloop\nendfacet\n";
  return s;
}

// An open-topped 8 x 8 x 6 cm cup, 1 cm walls, as a decomposition: a bottom and four walls, the
// x = 0 wall in two halves. Every box's corners are the bottom's top corners or other walls'
// corners, so the whole mesh is one vertex-connected component.
std::string stlCup() {
  return "solid cup\n" + stlBox(0, 0, 0, 8, 8, 1) +             // bottom, 64 cm^3
         stlBox(0, 0, 1, 1, 4, 6) + stlBox(0, 4, 1, 1, 8, 6) +  // wall x = 0, 2 x 20 cm^3
         stlBox(7, 0, 1, 8, 8, 6) +                             // wall x = 8, 40 cm^3
         stlBox(1, 0, 1, 7, 1, 6) + stlBox(1, 7, 1, 7, 8, 6) +  // walls y = 0, 8, 2 x 30 cm^3
         "endsolid cup\n";
}

double partsVolume(const std::vector<std::vector<Eigen::Vector3d>>& parts) {
  double v = 0.0;
  for (const auto& p : parts) v += convexVolume(convexHull(p));
  return v;
}

}  // namespace

// The cup's boxes are its closed surfaces. They hold 64 + 2 * 40 + 2 * 30 = 204 cm^3 of the
// 384 cm^3 solid hull (53 % < 60 %), so the cup is split. The two halves of the x = 0 wall merge
// at no added volume; any other merge adds at least a 6 x 7 / 2 x 5 = 105 cm^3 prism (27 % of the
// hull, over the 2 % allowed), so five parts remain and the cup stays hollow.
TEST(SimConvexParts, AHollowDecompositionKeepsItsPartsApart) {
  const std::string dir = tempDir("sim_convex_parts");
  writeText(dir + "/cup.stl", stlCup());
  const TriangleMesh mesh = loadMesh(dir + "/cup.stl");
  ASSERT_EQ(connectedComponents(mesh).size(), 1u);
  // The six boxes, and the four triangles of the face the wall halves share: each of its edges
  // has four users, so those triangles join nothing. They span no volume and their corners are
  // the halves' corners, so they are left out of the parts.
  EXPECT_EQ(closedShells(mesh).size(), 10u);
  const auto parts = convexParts(mesh);
  EXPECT_EQ(parts.size(), 5u);
  EXPECT_NEAR(partsVolume(parts), 204e-6, 1e-9);
  const ObjectModel m = loadMeshModel(dir + "/cup.stl", 0.1);
  EXPECT_EQ(m.convex_parts.size(), 5u);
  // Solid below the fill threshold: never split, it is its hull (the old judge).
  const auto solid = convexParts(mesh, {0.0, 0.02});
  ASSERT_EQ(solid.size(), 1u);
  EXPECT_NEAR(partsVolume(solid), 384e-6, 1e-9);
  // Every merge allowed: the hull again. The halves of the x = 0 wall merge at any threshold.
  EXPECT_EQ(convexParts(mesh, {0.6, 1.0}).size(), 1u);
  EXPECT_EQ(convexParts(mesh, {0.6, 1e-3}).size(), 5u);
  // A 105 cm^3 merge (27.3 % of the hull) is allowed at 30 %: walls join, fewer parts.
  EXPECT_LT(convexParts(mesh, {0.6, 0.30}).size(), 5u);
}

// Two touching boxes that fill their hull (a solid object stored as two parts) stay one part.
TEST(SimConvexParts, ASolidDecompositionIsItsHull) {
  const std::string dir = tempDir("sim_convex_parts_solid");
  writeText(dir + "/two.stl",
            "solid two\n" + stlBox(0, 0, 0, 2, 3, 2) + stlBox(0, 0, 2, 2, 3, 4) + "endsolid two\n");
  const TriangleMesh mesh = loadMesh(dir + "/two.stl");
  EXPECT_EQ(closedShells(mesh).size(), 6u);  // two boxes and the four triangles of their face
  const auto parts = convexParts(mesh);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_NEAR(partsVolume(parts), 24e-6, 1e-9);
  // One closed box is one part; two boxes apart are two.
  writeText(dir + "/apart.stl",
            "solid a\n" + stlBox(0, 0, 0, 2, 3, 2) + stlBox(5, 0, 0, 7, 3, 2) + "endsolid a\n");
  EXPECT_EQ(convexParts(loadMesh(dir + "/apart.stl")).size(), 2u);
}

TEST(SimObjects, FolderNeedsEveryMass) {
  const std::string dir = tempDir("sim_folder_mass");
  writeText(dir + "/a.stl", kAsciiTetra);
  writeText(dir + "/b.stl", kAsciiTetra);
  writeText(dir + "/masses.tsv", "name\tmass_kg\na\t0.1\n");
  try {
    loadObjectFolder(dir);
    FAIL() << "missing mass accepted";
  } catch (const SimError& e) {
    EXPECT_EQ(e.code(), SimErrorCode::kMissingMass);
    EXPECT_NE(std::string(e.what()).find("'b'"), std::string::npos) << e.what();
  }
  writeText(dir + "/masses.tsv", "name\tmass_kg\na\t0.1\nb\t0.2\n");
  const auto models = loadObjectFolder(dir);
  ASSERT_EQ(models.size(), 2u);
  EXPECT_EQ(models[1].name, "b");
  EXPECT_DOUBLE_EQ(models[1].mass, 0.2);
  // Recentred on the bounding box.
  EXPECT_NEAR(models[0].render_mesh.minCorner().x(), -0.025, 1e-9);
  EXPECT_NEAR(models[0].render_mesh.maxCorner().x(), 0.025, 1e-9);
}

TEST(SimObjects, SharedYcbLoads) {
  ASSERT_TRUE(haveShared()) << "missing " << sharedYcb() << "/masses.tsv"
                            << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
  const auto models = loadObjectFolder(sharedYcb());
  EXPECT_EQ(models.size(), 58u);
  for (const auto& m : models) {
    EXPECT_GT(m.mass, 0.0) << m.name;
    EXPECT_FALSE(m.convex_parts.empty()) << m.name;
    EXPECT_LT(m.halfExtents().maxCoeff(), 0.25) << m.name;
  }
}

TEST(SimObjects, ProceduralIsSeededAndSolid) {
  for (ProceduralKind kind : allProceduralKinds()) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const ObjectModel a = makeProcedural(kind, seed);
      const ObjectModel b = makeProcedural(kind, seed);
      ASSERT_EQ(a.render_mesh.vertices.size(), b.render_mesh.vertices.size()) << a.name;
      for (std::size_t i = 0; i < a.render_mesh.vertices.size(); ++i)
        ASSERT_EQ(a.render_mesh.vertices[i], b.render_mesh.vertices[i]) << a.name;
      EXPECT_GT(a.mass, 0.0) << a.name;
      EXPECT_FALSE(a.convex_parts.empty()) << a.name;
      EXPECT_GT(a.halfExtents().minCoeff(), 0.001) << a.name;
      EXPECT_LT(a.halfExtents().maxCoeff(), 0.16) << a.name;
    }
    EXPECT_NE(makeProcedural(kind, 1).render_mesh.vertices[0],
              makeProcedural(kind, 2).render_mesh.vertices[0])
        << toString(kind);
  }
  // Concave kinds keep their concavity: a bowl is many parts, not one hull.
  EXPECT_GT(makeProcedural(ProceduralKind::kBowl, 1).convex_parts.size(), 8u);
  EXPECT_GT(makeProcedural(ProceduralKind::kTorus, 1).convex_parts.size(), 8u);
}

// A box of half size (0.02, 0.03, 0.04), 0.3 kg, stretched by (2, 0.5, 1.5): half size
// (0.04, 0.015, 0.06), mass x 1.5 = 0.45 kg; the source rebuilds the same model.
TEST(SimObjects, ScaledModelStretchesMeshPartsAndMassAndRebuildsFromItsSource) {
  const ObjectModel box = makeBoxModel("b", Eigen::Vector3d(0.02, 0.03, 0.04), 0.3);
  const ObjectModel s = scaledModel(box, Eigen::Vector3d(2.0, 0.5, 1.5));
  EXPECT_TRUE(s.halfExtents().isApprox(Eigen::Vector3d(0.04, 0.015, 0.06), 1e-12));
  EXPECT_DOUBLE_EQ(s.mass, 0.45);
  ASSERT_EQ(s.convex_parts.size(), box.convex_parts.size());
  EXPECT_TRUE(s.convex_parts[0][0].isApprox(
      box.convex_parts[0][0].cwiseProduct(Eigen::Vector3d(2.0, 0.5, 1.5)), 1e-12));
  EXPECT_EQ(s.source.rfind("scaled:2,0.5,1.5:", 0), 0u) << s.source;

  const ObjectModel p = makeProcedural(ProceduralKind::kMug, 4);
  const ObjectModel sp = scaledModel(p, Eigen::Vector3d(1.1, 0.9, 1.2));
  const ObjectModel back = modelFromSource(sp.source, "m", sp.mass);
  ASSERT_EQ(back.render_mesh.vertices.size(), sp.render_mesh.vertices.size());
  for (std::size_t i = 0; i < sp.render_mesh.vertices.size(); ++i)
    ASSERT_TRUE(back.render_mesh.vertices[i].isApprox(sp.render_mesh.vertices[i], 1e-12)) << i;
  EXPECT_DOUBLE_EQ(back.mass, sp.mass);

  for (const Eigen::Vector3d& bad :
       {Eigen::Vector3d(0, 1, 1), Eigen::Vector3d(1, -1, 1), Eigen::Vector3d(1, 1, NAN)})
    EXPECT_THROW(scaledModel(box, bad), SimError);
  EXPECT_THROW(modelFromSource("scaled:1,2:procedural:box:1", "x", 0), SimError);
}

TEST(SimScene, SameSeedSameScene) {
  SceneParameters p;
  p.type = SceneType::kPile;
  p.num_objects = 4;
  const ObjectSet set = ObjectSet::fromSpec("procedural");
  const Scene a = generateScene(set, p, 7);
  const Scene b = generateScene(set, p, 7);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  ASSERT_GE(a.objects.size(), 3u);
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].model->source, b.objects[i].model->source);
    EXPECT_TRUE(a.objects[i].pose.matrix() == b.objects[i].pose.matrix()) << i;
  }
  EXPECT_EQ(sceneToJson(a), sceneToJson(b));
  const Scene c = generateScene(set, p, 8);
  EXPECT_NE(sceneToJson(a), sceneToJson(c));
}

TEST(SimScene, EveryTypeSettlesOnTheTable) {
  const ObjectSet set = ObjectSet::fromSpec("procedural");
  for (SceneType type : {SceneType::kSingle, SceneType::kPile, SceneType::kPacked,
                         SceneType::kBasket, SceneType::kStacked}) {
    SceneParameters p;
    p.type = type;
    p.num_objects = 4;
    const Scene s = generateScene(set, p, 3);
    ASSERT_FALSE(s.objects.empty()) << toString(type);
    for (const auto& o : s.objects) {
      // Resting: the lowest vertex is on (or just above) the table, not inside it.
      double zmin = 1e9;
      for (const auto& v : o.model->render_mesh.vertices) zmin = std::min(zmin, (o.pose * v).z());
      EXPECT_GT(zmin, -0.004) << toString(type) << " " << o.model->name;
      EXPECT_LT(zmin, 0.25) << toString(type) << " " << o.model->name;
    }
    EXPECT_EQ(s.obstacles.empty(), type != SceneType::kBasket) << toString(type);
    if (type == SceneType::kStacked) {
      // The small object rests on the base box.
      ASSERT_GE(s.objects.size(), 2u);
      EXPECT_EQ(s.objects[0].model->name, "base_box");
      EXPECT_GT(s.objects[1].pose.translation().z(),
                2 * s.objects[0].model->halfExtents().z() - 0.01);
    }
  }
}

TEST(SimScene, JsonRoundTripKeepsPoses) {
  SceneParameters p;
  p.type = SceneType::kStacked;
  p.num_objects = 3;
  const Scene a = generateScene(ObjectSet::fromSpec("procedural"), p, 11);
  const Scene b = sceneFromJson(sceneToJson(a));
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_TRUE(a.objects[i].pose.isApprox(b.objects[i].pose, 1e-12));
    EXPECT_EQ(a.objects[i].model->render_mesh.vertices.size(),
              b.objects[i].model->render_mesh.vertices.size());
    EXPECT_EQ(a.objects[i].model->render_mesh.vertices.front(),
              b.objects[i].model->render_mesh.vertices.front());
  }
}

TEST(SimScene, ZeroObjectsIsAnError) {
  SceneParameters p;
  p.num_objects = 0;
  try {
    generateScene(ObjectSet::fromSpec("procedural"), p, 1);
    FAIL();
  } catch (const SimError& e) {
    EXPECT_EQ(e.code(), SimErrorCode::kNoObjects);
    EXPECT_NE(std::string(e.what()).find("at least one object"), std::string::npos);
  }
}

TEST(SimScene, TooManyPackedObjectsFailsInsteadOfLooping) {
  SceneParameters p;
  p.type = SceneType::kPacked;
  p.num_objects = 60;
  try {
    generateScene(ObjectSet::fromSpec("procedural:flat"), p, 1);
    FAIL();
  } catch (const SimError& e) {
    EXPECT_EQ(e.code(), SimErrorCode::kUnsettleable);
    EXPECT_NE(std::string(e.what()).find("cannot place"), std::string::npos) << e.what();
  }
}

TEST(SimScene, SceneThatCannotComeToRestIsANamedError) {
  // A box 1 m above the table is still falling after 0.3 s of simulated time.
  Scene scene;
  scene.seed = 42;
  SceneObject o;
  o.model = std::make_shared<const ObjectModel>(
      makeBoxModel("falling", Eigen::Vector3d::Constant(0.02), 0.1));
  o.pose.translation() = Eigen::Vector3d(0, 0, 1.0);
  scene.objects.push_back(o);
  SceneParameters p;
  p.max_settle_time = 0.3;
  try {
    settleScene(scene, p);
    FAIL() << "a falling object counted as settled";
  } catch (const SimError& e) {
    EXPECT_EQ(e.code(), SimErrorCode::kUnsettleable);
    EXPECT_NE(std::string(e.what()).find("seed 42"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did not come to rest"), std::string::npos) << e.what();
  }
  // With time enough it lands on the table (object frame = bounding-box centre).
  p.max_settle_time = 5.0;
  settleScene(scene, p);
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_NEAR(scene.objects[0].pose.translation().z(), 0.02, 0.001);
}

TEST(SimScene, SharedYcbPileSettles) {
  ASSERT_TRUE(haveShared()) << "missing " << sharedYcb() << "/masses.tsv"
                            << ": the shared data (HAF_SHARED_DIR, set by cmake) is needed";
  SceneParameters p;
  p.type = SceneType::kPile;
  p.num_objects = 5;
  const Scene s = generateScene(ObjectSet::fromSpec(sharedYcb()), p, 5);
  EXPECT_GE(s.objects.size(), 4u);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
