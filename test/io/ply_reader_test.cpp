// PLY reader tests: round trip of writePly's output, and clear refusals of anything else.
#include "io/ply_reader.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "io/writers.h"
#include "test_dir.h"

namespace radmesh {
namespace {

// A quad with a T-vertex (5 vertices) and a triangle; radiosity values not exact in float.
ExportMesh sample() {
  ExportMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(2, 0.3, -0.1)};
  for (std::size_t v = 0; v < m.positions.size(); ++v) m.vertexRadiosity.push_back(Rgb(0.1 * v + 1.0 / 3, 2.0 / 7, 0.05 * v));
  m.faceVertices = {0, 1, 2, 3, 4, 2, 5, 3};
  m.faceStart = {0, 5, 8};
  m.faceRadiosity = {Rgb(1.0 / 3, 0.7, 0.2), Rgb(3.25, 0.0, 1e-3)};
  return m;
}

void writeBytes(const std::filesystem::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

// The InputError message of reading path (empty if it did not throw).
std::string readError(const std::filesystem::path& path) {
  try {
    readPly(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(PlyReader, RoundTripsWritePly) {
  const test::ScratchDirectory dir;
  const ExportMesh mesh = sample();
  const DisplayMapping display{2.5};
  const auto path = dir.path() / "mesh.ply";
  writePly(path, mesh, display);
  const PlyMesh read = readPly(path);
  ASSERT_EQ(read.mesh.positions.size(), mesh.positions.size());
  // The file holds floats: values come back as their float rounding, exactly.
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(read.mesh.positions[v][k], static_cast<float>(mesh.positions[v][k]));
    EXPECT_EQ(read.mesh.vertexRadiosity[v].r, static_cast<float>(mesh.vertexRadiosity[v].r));
    EXPECT_EQ(read.mesh.vertexRadiosity[v].g, static_cast<float>(mesh.vertexRadiosity[v].g));
    EXPECT_EQ(read.mesh.vertexRadiosity[v].b, static_cast<float>(mesh.vertexRadiosity[v].b));
    EXPECT_EQ(read.vertexColour[v], display.toSrgb8(mesh.vertexRadiosity[v]));
  }
  EXPECT_EQ(read.mesh.faceStart, mesh.faceStart);
  EXPECT_EQ(read.mesh.faceVertices, mesh.faceVertices);
  ASSERT_EQ(read.faceColour.size(), 2u);
  for (std::size_t f = 0; f < 2; ++f) {
    EXPECT_EQ(read.faceColour[f], display.toSrgb8(mesh.faceRadiosity[f]));
    EXPECT_EQ(read.mesh.faceRadiosity[f].r, static_cast<float>(mesh.faceRadiosity[f].r));
    EXPECT_EQ(read.mesh.faceRadiosity[f].b, static_cast<float>(mesh.faceRadiosity[f].b));
  }
  ASSERT_TRUE(read.exposure.has_value());
  EXPECT_EQ(*read.exposure, 2.5);
  EXPECT_EQ(read.tonemap, display.curve);
  writePly(path, mesh, DisplayMapping{2.5, ToneCurve::Clip});
  EXPECT_EQ(readPly(path).tonemap, ToneCurve::Clip);
}

TEST(PlyReader, APlyWithoutAToneCurveCommentHasNone) {
  // PLYs from before the tone curve say only "exposure X on radiance B/pi; ...".
  const test::ScratchDirectory dir;
  const auto path = dir.path() / "mesh.ply";
  writePly(path, sample(), DisplayMapping{2.5});
  std::string bytes = test::readFile(path);
  const std::string curve = ", tonemap shoulder";
  const std::size_t at = bytes.find(curve);
  ASSERT_NE(at, std::string::npos);
  bytes.erase(at, curve.size());
  std::ofstream(path, std::ios::binary) << bytes;
  const PlyMesh read = readPly(path);
  EXPECT_EQ(read.exposure, 2.5);
  EXPECT_FALSE(read.tonemap.has_value());
}

TEST(PlyReader, RejectsTruncatedAndOtherLayoutsClearly) {
  const test::ScratchDirectory dir;
  const auto good = dir.path() / "good.ply";
  writePly(good, sample(), DisplayMapping{1});
  const std::string bytes = test::readFile(good);
  const auto bad = dir.path() / "bad.ply";

  writeBytes(bad, bytes.substr(0, bytes.size() - 5));  // cut inside the last face
  std::string message = readError(bad);
  EXPECT_NE(message.find(bad.string()), std::string::npos) << message;
  EXPECT_NE(message.find("truncated: the file ends inside face 1"), std::string::npos) << message;

  const std::size_t header = bytes.find("end_header\n") + 11;
  writeBytes(bad, bytes.substr(0, header + 40));  // the header promises 6 vertices; 40 bytes hold 1
  message = readError(bad);
  EXPECT_NE(message.find("announces 6 vertices"), std::string::npos) << message;

  writeBytes(bad, bytes + "x");
  EXPECT_NE(readError(bad).find("1 bytes after the last face"), std::string::npos);

  // An ASCII PLY: the second header line is named, with what is expected.
  std::string ascii = bytes.substr(0, header);
  ascii.replace(ascii.find("binary_little_endian"), 20, "ascii");
  writeBytes(bad, ascii);
  message = readError(bad);
  EXPECT_NE(message.find(bad.string() + ":2: expected 'format binary_little_endian 1.0'"), std::string::npos) << message;

  // A different property (double coordinates): refused at its header line.
  std::string other = bytes;
  other.replace(other.find("property float y"), 16, "property double y");
  writeBytes(bad, other);
  EXPECT_NE(readError(bad).find("expected 'property float y', got 'property double y'"), std::string::npos);

  // An out-of-range index: the first face's first index (after the count byte) becomes 99.
  std::string index = bytes;
  const std::size_t firstFace = header + 6 * 27;
  index[firstFace + 1] = 99;
  writeBytes(bad, index);
  EXPECT_NE(readError(bad).find("face 0 uses vertex 99; the file has 6 vertices"), std::string::npos);

  writeBytes(bad, "not a ply at all\n");
  EXPECT_NE(readError(bad).find(":1: expected 'ply'"), std::string::npos);
  EXPECT_NE(readError(dir.path() / "missing.ply").find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace radmesh
