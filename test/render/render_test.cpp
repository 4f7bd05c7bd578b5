// Renderer tests: two quads seen head-on by a known pinhole camera, so every pixel's hit is known in closed form.
#include "render/render.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "../io/test_dir.h"
#include "core/error.h"
#include "render/png_writer.h"

namespace radmesh {
namespace {

// Scene: the square [-1,1]² in the plane z = 0, facing +z, split at x = kEdge into a left quad
// (face 0) and a right quad (face 1) with separate vertices. The camera sits at (0,0,5) looking
// down −z with up +y, so image x grows with world x and image y with −world y.
constexpr double kEdge = -0.2;
constexpr double kDistance = 5;
constexpr double kFov = 40;
constexpr int kSize = 101;  // odd: the centre pixel's ray is the optical axis
const std::array<std::uint8_t, 3> kLeftColour{200, 40, 30};
const std::array<std::uint8_t, 3> kRightColour{30, 180, 60};

// Left quad radiosity varies linearly in x (Gouraud test); right quad is uniform.
Rgb leftRadiosity(double x) { return Rgb(1.0 + x, 0.5, 2.0 - x); }
const Rgb kRightRadiosity(0.8, 1.6, 0.4);

RenderMesh twoQuads() {
  RenderMesh m;
  ExportMesh& e = m.mesh;
  auto quad = [&](double x0, double x1, auto radiosity) {
    const auto first = static_cast<std::uint32_t>(e.positions.size());
    for (const Vec3& p : {Vec3(x0, -1, 0), Vec3(x1, -1, 0), Vec3(x1, 1, 0), Vec3(x0, 1, 0)}) {  // counter-clockwise from +z
      e.positions.push_back(p);
      e.vertexRadiosity.push_back(radiosity(p.x()));
    }
    for (std::uint32_t k = 0; k < 4; ++k) e.faceVertices.push_back(first + k);
    e.faceStart.push_back(static_cast<std::uint32_t>(e.faceVertices.size()));
    e.faceRadiosity.push_back(radiosity(0.5 * (x0 + x1)));
  };
  quad(-1, kEdge, leftRadiosity);
  quad(kEdge, 1, [](double) { return kRightRadiosity; });
  m.faceColour = {kLeftColour, kRightColour};
  m.display.exposure = 1.5;
  return m;
}

Camera frontCamera() {
  Camera c;
  c.position = Vec3(0, 0, kDistance);
  c.direction = Vec3(0, 0, -1);
  c.up = Vec3(0, 1, 0);
  c.verticalFovDegrees = kFov;
  return c;
}

RenderOptions options(RenderMode mode, int supersample) {
  RenderOptions o;
  o.width = o.height = kSize;
  o.mode = mode;
  o.supersample = supersample;
  o.threads = 2;
  return o;
}

// World x on the plane z = 0 seen through image column position px (pixel units, 0 = left border):
// the ray is ∝ (u, v, −1) with u = (2·px/W − 1)·tan(fov/2), so it meets z = 0 at x = 5·u.
double worldX(double px) { return kDistance * (2.0 * px / kSize - 1.0) * std::tan(kFov * std::numbers::pi / 360.0); }
const double kPixelSize = worldX(1) - worldX(0);  // ≈ 0.036 world units

TEST(Render, CentrePixelShowsTheFacesColourAndBackgroundIsBlack) {
  const RenderMesh mesh = twoQuads();
  const Image flat = render(mesh, frontCamera(), options(RenderMode::Wireframe, 2));
  ASSERT_EQ(flat.width, kSize);
  ASSERT_EQ(flat.height, kSize);
  // The centre ray hits (0, 0, 0): the right quad, 0.2 from its nearest edge (≈ 5.5 pixels).
  EXPECT_EQ(flat.at(50, 50), kRightColour);
  EXPECT_EQ(flat.at(30, 50), kLeftColour);  // x ≈ −0.73: inside the left quad, 0.27 from its edges
  // Corner pixels look past the square (|x| ≈ 1.8 > 1): the ray escapes.
  const std::array<std::uint8_t, 3> black{0, 0, 0};
  EXPECT_EQ(flat.at(2, 2), black);
  EXPECT_EQ(flat.at(kSize - 3, kSize - 3), black);

  const Image gouraud = render(mesh, frontCamera(), options(RenderMode::Gouraud, 2));
  EXPECT_EQ(gouraud.at(50, 50), mesh.display.toSrgb8(kRightRadiosity));  // uniform face: exact
  EXPECT_EQ(gouraud.at(2, 2), black);
}

TEST(Render, GouraudInterpolatesLinearVertexRadiosityExactly) {
  // A linear function on a rectangle is reproduced exactly by the centre fan (the vertex mean is
  // the value at the area centroid), so each pixel is toSrgb8 of the radiosity at its hit point. One
  // ray per pixel: the hit is at worldX(px + 0.5). Tolerance 1 byte for rounding at .5 boundaries
  // (float hit points and double radiosity differ by ~1e-7, far below one 8-bit step).
  const RenderMesh mesh = twoQuads();
  const Image image = render(mesh, frontCamera(), options(RenderMode::Gouraud, 1));
  for (int px = 26; px <= 40; ++px) {
    const auto expected = mesh.display.toSrgb8(leftRadiosity(worldX(px + 0.5)));
    const auto got = image.at(px, 50);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expected[c], 1) << "column " << px << " channel " << c;
  }
  // The left quad's red channel grows with x: the interpolation is not flat.
  EXPECT_LT(image.at(26, 50)[0], image.at(40, 50)[0]);
}

TEST(Render, WireframeLineAtTheSharedEdgeOnlyNotInFaceInteriors) {
  const RenderMesh mesh = twoQuads();
  const Image image = render(mesh, frontCamera(), options(RenderMode::Wireframe, 2));
  // Row 50 between the outer borders (x = ±1 at columns ≈ 22.7 and 78.3): only columns within
  // 1.5 pixels of the shared edge x = −0.2 may differ from their face's colour (line half width
  // 0.625 pixel + half a pixel of supersample footprint < 1.5), and the column nearest the edge
  // must show the line.
  int nearest = 0;
  for (int px = 28; px <= 72; ++px) {
    const double x = worldX(px + 0.5);
    if (std::fabs(x - kEdge) < std::fabs(worldX(nearest + 0.5) - kEdge)) nearest = px;
    const bool nearEdge = std::fabs(x - kEdge) < 1.5 * kPixelSize;
    if (!nearEdge) {
      EXPECT_EQ(image.at(px, 50), x < kEdge ? kLeftColour : kRightColour) << "column " << px;
    }
  }
  const auto onEdge = image.at(nearest, 50);
  // At least half its rays hit the line (the column straddles the edge): each channel is at most
  // the mean of the face colour and the line colour, +1 for rounding.
  const auto face = worldX(nearest + 0.5) < kEdge ? kLeftColour : kRightColour;
  const RenderOptions o = options(RenderMode::Wireframe, 2);
  for (int c = 0; c < 3; ++c) EXPECT_LE(onEdge[c], (face[c] + o.lineColour[c]) / 2 + 1) << "channel " << c;
  // The outer border is an edge too: the column at x ≈ 1 (≈ 78) is darker than the face.
  const auto border = image.at(static_cast<int>(std::lround((1.0 / worldX(kSize) + 1.0) * kSize / 2.0 - 0.5)), 50);
  EXPECT_LT(border[1], kRightColour[1]);
}

TEST(Render, BackFacesAreBlack) {
  // From behind (z = −5, looking +z) the camera sees the unlit back of both quads.
  Camera behind = frontCamera();
  behind.position = Vec3(0, 0, -kDistance);
  behind.direction = Vec3(0, 0, 1);
  const Image image = render(twoQuads(), behind, options(RenderMode::Wireframe, 1));
  EXPECT_EQ(image.at(50, 50), (std::array<std::uint8_t, 3>{0, 0, 0}));
}

TEST(Render, RejectsInconsistentMeshAndOptions) {
  RenderMesh mesh = twoQuads();
  RenderOptions o = options(RenderMode::Wireframe, 1);
  o.width = 0;
  EXPECT_THROW(render(mesh, frontCamera(), o), InputError);
  mesh.faceColour.pop_back();
  EXPECT_THROW(render(mesh, frontCamera(), options(RenderMode::Wireframe, 1)), InputError);
}

TEST(Png, ReadsBackWithLibpngAtTheRightSize) {
  const test::ScratchDirectory dir;
  const Image image = render(twoQuads(), frontCamera(), options(RenderMode::Wireframe, 1));
  Image wide(7, 3);  // non-square, to catch swapped width and height
  for (std::size_t i = 0; i < wide.rgb.size(); ++i) wide.rgb[i] = static_cast<std::uint8_t>(i * 37);
  for (const Image* written : std::vector<const Image*>{&image, &wide}) {
    const auto path = dir.path() / "image.png";
    writePng(path, *written);
    // libpng's simplified reader (not the writer's code path), asked for 8-bit RGB.
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    ASSERT_TRUE(png_image_begin_read_from_file(&png, path.string().c_str())) << png.message;
    EXPECT_EQ(png.width, static_cast<png_uint_32>(written->width));
    EXPECT_EQ(png.height, static_cast<png_uint_32>(written->height));
    png.format = PNG_FORMAT_RGB;
    std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(png));
    ASSERT_TRUE(png_image_finish_read(&png, nullptr, pixels.data(), 0, nullptr)) << png.message;
    EXPECT_EQ(pixels, written->rgb);
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"image.png"});  // no temporary left behind
  EXPECT_THROW(writePng(dir.path() / "missing" / "x.png", wide), InputError);
}

}  // namespace
}  // namespace radmesh
