// The assimp-testmodels corpus: `radmesh refine` over every OBJ, glTF 2.0 and PLY file Debian's
// assimp-testmodels ships (files real exporters wrote), each against its expected outcome in a table.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

// Where Debian's assimp-testmodels puts its models (tools/bootstrap.sh installs it).
const fs::path kModels = "/usr/share/assimp/models";

/// One model and what radmesh must do with it. None of the models with faces has an emitting
/// material, so such a model (`lit`: it can be lit) is checked twice: as shipped it must be
/// refused for that alone ("scene has no emitter", naming --emission and --sky), and under a
/// uniform sky (`--sky 1,1,1`) it must refine into `patches` input patches with the warnings
/// in `stderrHas`, the sky lighting it (power.sky > 0). Any other model is refused (exit 1)
/// with every string of `stderrHas` in the message.
struct Model {
  std::string file;  ///< below kModels
  bool lit = false;
  std::size_t patches = 0;  ///< the model's input patches (report counts.patches)
  std::vector<std::string> stderrHas;
  /// The model has an emitting material of its own: it must refine as shipped (no --sky).
  bool emits = false;
};

void PrintTo(const Model& m, std::ostream* os) { *os << m.file; }

// Patch counts: triangles and planar convex quads count 1 each, other polygons their triangles
// (concave_polygon.obj: a 66-corner keyhole polygon, 64 triangles); skipped faces 0.
// clang-format off
const std::vector<Model> kTable = {
  {"OBJ/WusonOBJ.obj", true, 3732, {"3732 face(s) have no usemtl"}},
  {"OBJ/box.obj", true, 6, {"'Default' (first at"}},
  {"OBJ/box_longline.obj", true, 5, {"'Defauli' (first at", "1 polygon(s) skipped because they could not be triangulated"}},
  {"OBJ/box_mat_with_spaces.obj", true, 6, {}},
  {"OBJ/box_without_lineending.obj", true, 6, {"'Default' (first at"}},
  {"OBJ/concave_polygon.obj", true, 64, {"1 polygon(s) split into triangles"}},
  {"OBJ/cube_mtllib_after_g.obj", true, 12, {"material library 'cube_mtllib_after_g.mat' not found", "'MyMaterial' (", "cube_mtllib_after_g.mtl:1)"}},
  {"OBJ/cube_usemtl.obj", true, 12, {"'mtl3' (first at", "2 material(s) have a reflectance channel >= 1"}},
  {"OBJ/cube_with_vertexcolors.obj", true, 12, {"12 face(s) have no usemtl"}},
  {"OBJ/cube_with_vertexcolors_uni.obj", true, 12, {"12 face(s) have no usemtl"}},
  {"OBJ/empty_mat.obj", true, 256, {}},
  {"OBJ/multiple_spaces.obj", true, 1, {"1 face(s) have no usemtl"}},
  {"OBJ/regr01.obj", true, 2706, {"4 degenerate face(s) skipped"}},
  {"OBJ/regr_3429812.obj", true, 4, {"'Trim' (", "regr_3429812.mtl:1)"}},
  {"OBJ/space_in_material_name.obj", true, 64, {"1 polygon(s) split into triangles"}},
  {"OBJ/spider.obj", true, 1312, {"56 polygon(s) name a corner twice in a row"}},
  {"OBJ/testmixed.obj", true, 6, {"'Default' (first at", "l x6", "p x6"}},
  // Refused for what is really wrong with them.
  {"OBJ/box_UTF16BE.obj", false, 0, {"box_UTF16BE.obj:1: the file is UTF-16 encoded text"}},
  {"OBJ/number_formats.obj", false, 0, {"number_formats.obj:11: cannot read '3.1+e2' as a number"}},
  {"OBJ/point_cloud.obj", false, 0, {"point_cloud.obj: scene has no faces"}},
  {"OBJ/testline.obj", false, 0, {"testline.obj: scene has no faces (it holds only points 'p' or lines 'l'"}},
  {"OBJ/testpoints.obj", false, 0, {"testpoints.obj: scene has no faces (it holds only points 'p' or lines 'l'"}},
  {"invalid/empty.obj", false, 0, {"empty.obj: scene has no faces"}},
  {"invalid/malformed.obj", false, 0, {"malformed.obj:23: vertex index 12 is out of range: 8 v statements so far"}},
  {"invalid/malformed2.obj", false, 0, {"malformed2.obj:23: face has 0 vertices"}},

  // glTF 2.0 and PLY through Assimp. Every patch is a triangle; degenerate ones are skipped.
  {"PLY/Wuson.ply", true, 3732, {"1 mesh(es) have no material: they get the default diffuse material 'radmesh-default'"}},
  {"PLY/cube.ply", true, 12, {"1 mesh(es) have no material"}},
  {"PLY/cube_binary.ply", true, 12, {"1 mesh(es) have no material"}},
  {"PLY/cube_uv.ply", true, 12, {"1 mesh(es) have no material"}},
  // Every vertex is float blue (0, 0, 1): the mean's blue channel is 1 and is clamped.
  {"PLY/float-color.ply", true, 1, {"clamped to 0.95 so light is absorbed: 'vertex-colours'"}},
  {"PLY/issue623.ply", false, 0, {"issue623.ply: scene has no faces (its meshes have vertices but no faces: a point cloud)"}},
  {"PLY/points.ply", false, 0, {"points.ply: scene has no faces (its meshes have vertices but no faces: a point cloud)"}},
  {"PLY/pond.0.ply", false, 0, {"pond.0.ply: scene has no faces (its meshes have vertices but no faces: a point cloud)"}},
  {"invalid/empty.ply", false, 0, {"empty.ply: cannot read it as PLY:", "is empty"}},
  {"glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb", true, 110336, {"11160 degenerate triangle(s) skipped"}},
  {"glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb", true, 12, {}},
  {"glTF2/BoxTexcoords-glTF/boxTexcoords.gltf", true, 12, {}},
  {"glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", true, 12, {}},
  {"glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf", true, 12, {}},
  {"glTF2/BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", true, 12, {}},
  {"glTF2/BoxTextured-glTF-techniqueWebGL/BoxTextured.gltf", true, 12, {"clamped to 0.95 so light is absorbed: 'materials[0]'"}},
  {"glTF2/BoxTextured-glTF/BoxTextured.gltf", true, 12, {}},
  {"glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", false, 0, {"BoxWithInfinites.glb: mesh 0 'Mesh' vertex 0 has a non-finite coordinate (-inf"}},
  // Its label meshes have an emissive colour: it is lit as shipped.
  {"glTF2/ClearCoat-glTF/ClearCoatTest.gltf", true, 37116, {}, true},
  {"glTF2/IncorrectVertexArrays/Cube.gltf", true, 46, {"ignored 70 line(s): they have no area", "4 mesh(es) have no material"}},
  // Assimp 5.2 drops a triangle whose index is out of range, telling only its logger (here it
  // would read 11 of 12 triangles, or none, "Mesh has no faces"); radmesh's own check of the
  // index data refuses both files first, naming the first bad index (gltf_index_check.h).
  {"glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", false, 0, {"AllIndicesOutOfRange.gltf: mesh 0 'Mesh' primitive 0: index 65535 at position 0 is out of range (the primitive has 24 vertices)"}},
  {"glTF2/IndexOutOfRange/IndexOutOfRange.gltf", false, 0, {"IndexOutOfRange.gltf: mesh 0 'Mesh' primitive 0: index 255 at position 0 is out of range (the primitive has 24 vertices)"}},
  {"glTF2/MissingBin/BoxTextured.gltf", false, 0, {"BoxTextured.gltf: cannot read it as glTF 2.0: GLTF: could not open referenced file \"BoxTextured0.bin\""}},
  {"glTF2/RecursiveNodes/RecursiveNodes.gltf", false, 0, {"RecursiveNodes.gltf: cannot read it as glTF 2.0:", "recursive reference to itself"}},
  {"glTF2/SchemaFailures/sceneWrongType.gltf", false, 0, {"sceneWrongType.gltf: cannot read it as glTF 2.0: Member \"scene\" was not of type \"uint\""}},
  {"glTF2/TestNoRootNode/NoScene.gltf", false, 0, {"NoScene.gltf: cannot read it as glTF 2.0: GLTF: No scene"}},
  {"glTF2/TestNoRootNode/SceneWithoutNodes.gltf", false, 0, {"SceneWithoutNodes.gltf: scene has no faces (no node of its scene holds a mesh)"}},
  {"glTF2/cameras/Cameras.gltf", true, 2, {"1 camera(s) skipped, render --view cannot use them: first 'nodes[2]' (orthographic)"}},
  {"glTF2/draco/2CylinderEngine.gltf", true, 110319, {"17 degenerate triangle(s) skipped"}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf", false, 0, {"scene has no faces (it holds only points or lines, which have no area)"}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf", false, 0, {"scene has no faces (it holds only points or lines, which have no area)"}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_02.gltf", false, 0, {"scene has no faces (it holds only points or lines, which have no area)"}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_03.gltf", false, 0, {"scene has no faces (it holds only points or lines, which have no area)"}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_04.gltf", true, 2, {}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_05.gltf", true, 2, {}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_06.gltf", true, 2, {}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_07.gltf", false, 0, {"scene has no faces (it holds only points or lines, which have no area)"}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_08.gltf", false, 0, {"scene has no faces (it holds only points or lines, which have no area)"}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_09.gltf", false, 0, {"scene has no faces (it holds only points or lines, which have no area)"}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_10.gltf", false, 0, {"scene has no faces (it holds only points or lines, which have no area)"}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_11.gltf", true, 2, {}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_12.gltf", true, 2, {}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf", true, 2, {}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_14.gltf", true, 2, {}},
  {"glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_15.gltf", true, 2, {}},
  {"glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", true, 12, {}},
  {"glTF2/issue_3269/texcoord_crash.gltf", false, 0, {"texcoord_crash.gltf: cannot read it as glTF 2.0:", "TEXCOORD_1"}},
  {"glTF2/simple_skin/simple_skin.gltf", true, 8, {}},
  {"glTF2/textureTransform/TextureTransformTest.gltf", true, 24, {}},
  {"glTF2/wrongTypes/badArray.gltf", false, 0, {"badArray.gltf: cannot read it as glTF 2.0: Member \"primitives\" was not of type \"array\""}},
  {"glTF2/wrongTypes/badExtension.gltf", false, 0, {"badExtension.gltf: cannot read it as glTF 2.0: Member \"KHR_texture_transform\" was not of type \"object\""}},
  {"glTF2/wrongTypes/badNumber.gltf", false, 0, {"badNumber.gltf: cannot read it as glTF 2.0: Member \"scale\" was not of type \"number\""}},
  {"glTF2/wrongTypes/badObject.gltf", false, 0, {"badObject.gltf: cannot read it as glTF 2.0: Member \"pbrMetallicRoughness\" was not of type \"object\""}},
  {"glTF2/wrongTypes/badString.gltf", false, 0, {"badString.gltf: cannot read it as glTF 2.0: Member \"name\" was not of type \"string\""}},
  {"glTF2/wrongTypes/badUint.gltf", false, 0, {"badUint.gltf: cannot read it as glTF 2.0: Member \"index\" was not of type \"uint\""}},
};
// clang-format on

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct RunResult {
  int exitCode = 0;
  std::string stderrText, described;
  std::size_t patches = 0;  ///< counts.patches of the report, after a successful run
  double skyPower = 0;      ///< power.sky of the report (0 without a sky)
};

/// The solver settings of a run: the OBJ models are small (at most 3732 patches) and get 20000
/// rays and the vertex gather without its near-hit gathers and with 4 fit points per face (the
/// defaults take 3-6x its rays), a few seconds at most. The glTF models reach 110 000 patches, where the per-element
/// costs dominate (sky estimate, averaging, vertex gather); this checks reading and a solve
/// that runs, not accuracy, so one iteration of 5000 rays, 4 sky rays per element, no averaging,
/// no vertex gather and one level of refinement keep the biggest model at a few seconds.
std::string solverSettings(const fs::path& scene) {
  if (scene.extension() == ".obj") return " --rays 20000 --near-hit-radius 0 --vertex-precision 0 --vertex-fit 4";
  return " --rays 5000 --iterations 1 --average 0 --sky-rays 4 --vertex-rays 0 --max-depth 1";
}

/// Runs `radmesh refine scene` with its outputs in dir, and `extra` options; timeout(1) turns a
/// hang into exit 124.
RunResult refine(const fs::path& scene, const fs::path& dir, const std::string& extra = "") {
  const std::string command = "env -u RADMESH_DATA_DIR timeout -k 10 300 " + quote(RADMESH_EXE) + " refine " +
                              quote(scene.string()) + " -o " + quote((dir / "a.ply").string()) + " --report " +
                              quote((dir / "r.json").string()) + solverSettings(scene) + extra;
  const fs::path err = dir / "stderr";
  const int status = std::system((command + " >/dev/null 2>" + quote(err.string()) + " </dev/null").c_str());
  RunResult run;
  run.exitCode = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.stderrText = readFile(err);
  run.described = "command: " + command + "\nexit code: " + std::to_string(run.exitCode) + "\n--- stderr ---\n" + run.stderrText;
  if (run.exitCode == 0) {
    const nlohmann::json report = nlohmann::json::parse(readFile(dir / "r.json"));
    run.patches = report.at("counts").at("patches").get<std::size_t>();
    run.skyPower = report.at("power").value("sky", 0.0);
  }
  return run;
}

class AssimpCorpus : public ::testing::TestWithParam<Model> {};

TEST_P(AssimpCorpus, RefinesOrIsRefusedAsExpected) {
  const Model& m = GetParam();
  const fs::path model = kModels / m.file;
  if (!fs::exists(model)) GTEST_SKIP() << model << " is missing: install assimp-testmodels (tools/bootstrap.sh does)";
  const fs::path dir = fs::temp_directory_path() / ("radmesh-corpus-" + std::to_string(::getpid()) + "-" + model.stem().string());
  fs::remove_all(dir);
  fs::create_directories(dir);
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } cleanup{dir};

  const RunResult plain = refine(model, dir);
  ASSERT_NE(plain.exitCode, 124) << "timed out (a hang)\n" << plain.described;
  ASSERT_TRUE(plain.exitCode >= 0 && plain.exitCode < 128) << "crashed\n" << plain.described;
  if (m.emits) {
    ASSERT_EQ(plain.exitCode, 0) << plain.described;
    EXPECT_EQ(plain.patches, m.patches) << plain.described;
    for (const auto& part : m.stderrHas)
      EXPECT_NE(plain.stderrText.find(part), std::string::npos) << "stderr should contain '" << part << "'\n" << plain.described;
    return;
  }
  EXPECT_EQ(plain.exitCode, 1) << plain.described;
  if (!m.lit) {
    for (const auto& part : m.stderrHas)
      EXPECT_NE(plain.stderrText.find(part), std::string::npos) << "stderr should contain '" << part << "'\n" << plain.described;
    return;
  }
  EXPECT_NE(plain.stderrText.find(model.filename().string() + ": scene has no emitter"), std::string::npos) << plain.described;
  EXPECT_NE(plain.stderrText.find("--emission NAME=R,G,B"), std::string::npos) << plain.described;
  EXPECT_NE(plain.stderrText.find("--sky R,G,B"), std::string::npos) << plain.described;

  const RunResult lit = refine(model, dir, " --sky 1,1,1");
  ASSERT_NE(lit.exitCode, 124) << "timed out (a hang)\n" << lit.described;
  ASSERT_EQ(lit.exitCode, 0) << lit.described;
  EXPECT_EQ(lit.patches, m.patches) << lit.described;
  EXPECT_GT(lit.skyPower, 0) << "the sky lights the model\n" << lit.described;
  EXPECT_EQ(lit.stderrText.find("the sky lights nothing"), std::string::npos) << lit.described;
  for (const auto& part : m.stderrHas)
    EXPECT_NE(lit.stderrText.find(part), std::string::npos) << "stderr should contain '" << part << "'\n" << lit.described;
}

INSTANTIATE_TEST_SUITE_P(Models, AssimpCorpus, ::testing::ValuesIn(kTable), [](const auto& info) {
  std::string name = info.param.file;
  std::replace_if(name.begin(), name.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
  return name;
});

// A model added to the package (or the table going stale) must not go unnoticed.
TEST(AssimpCorpusTable, CoversEveryObjFileOfThePackage) {
  if (!fs::exists(kModels)) GTEST_SKIP() << kModels << " is missing: install assimp-testmodels (tools/bootstrap.sh does)";
  std::set<std::string> inTable, onDisk;
  for (const Model& m : kTable) inTable.insert(m.file);
  for (const char* sub : {"OBJ", "invalid"})
    for (const auto& entry : fs::directory_iterator(kModels / sub))
      if (entry.path().extension() == ".obj") onDisk.insert(std::string(sub) + "/" + entry.path().filename().string());
  std::set<std::string> objInTable;
  for (const std::string& f : inTable)
    if (fs::path(f).extension() == ".obj") objInTable.insert(f);
  EXPECT_EQ(objInTable, onDisk);
  EXPECT_EQ(onDisk.size(), 25u);  // 22 under OBJ/, 3 under invalid/ in assimp-testmodels 5.2.5
}

TEST(AssimpCorpusTable, CoversEveryGltf2AndPlyFileOfThePackage) {
  if (!fs::exists(kModels)) GTEST_SKIP() << kModels << " is missing: install assimp-testmodels (tools/bootstrap.sh does)";
  std::set<std::string> inTable, onDisk;
  for (const Model& m : kTable)
    if (fs::path(m.file).extension() != ".obj") inTable.insert(m.file);
  for (const auto& entry : fs::recursive_directory_iterator(kModels / "glTF2"))
    if (entry.path().extension() == ".gltf" || entry.path().extension() == ".glb")
      onDisk.insert(fs::relative(entry.path(), kModels).string());
  for (const char* sub : {"PLY", "invalid"})
    for (const auto& entry : fs::directory_iterator(kModels / sub))
      if (entry.path().extension() == ".ply") onDisk.insert(std::string(sub) + "/" + entry.path().filename().string());
  EXPECT_EQ(inTable, onDisk);
  EXPECT_EQ(onDisk.size(), 55u);  // 46 glTF 2.0 under glTF2/, 8 PLY under PLY/, 1 under invalid/ in 5.2.5
}

}  // namespace
