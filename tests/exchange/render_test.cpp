// SPDX-License-Identifier: MIT
// Tests of render() and the PNG files: pictures of shapes with known projections (a sphere is a
// disc of area π r², a box seen from the front a rectangle of its width and height), colours,
// lines, option checks and PNG round trips.
#include "frep/exchange/render.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "frep/error.hpp"
#include "frep/exchange/png.hpp"
#include "frep/mesh/mesher.hpp"
#include "frep/model.hpp"
#include "util/meshes.hpp"

namespace frep::exchange {
namespace {

namespace fs = std::filesystem;

RenderMesh meshed(const model::Shape& shape, double resolution, bool with_field = false) {
  mesh::MeshOptions mo;
  mo.resolution = resolution;
  RenderMesh rm;
  rm.mesh = mesh::mesh_shape(shape, mo);
  if (with_field) rm.shape = shape;
  return rm;
}

// Covered area in pixels: the sum of alpha over a picture with a transparent background.
double covered_area(const Image& img) {
  double sum = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) sum += img.pixel(x, y)[3] / 255.0;
  return sum;
}

std::size_t non_white(const Image& img) {
  std::size_t n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.pixel(x, y);
      n += !(p[0] == 255 && p[1] == 255 && p[2] == 255);
    }
  }
  return n;
}

TEST(render, sphere_is_a_disc_of_area_pi_r_squared) {
  const double r = 10;
  const RenderMesh ball = meshed(model::sphere(r), 0.2);
  for (View view : {View::Iso, View::Top, View::Front}) {
    RenderOptions o;
    o.view = view;
    o.background = Background::Transparent;
    const Rendering out = render(std::span(&ball, 1), o);
    const double radius_px = r * out.camera.scale;
    const double expected = M_PI * radius_px * radius_px;
    // The disc fills the height inside the margins (the picture is wider than high).
    EXPECT_NEAR(2 * radius_px, 300 * (1 - 2 * o.margin), 1.0) << view_name(view);
    EXPECT_NEAR(covered_area(out.image) / expected, 1.0, 0.02) << view_name(view);
    // Centred: the alpha-weighted centroid is the picture's centre.
    double sx = 0, sy = 0, sw = 0;
    for (int y = 0; y < out.image.height; ++y) {
      for (int x = 0; x < out.image.width; ++x) {
        const double a = out.image.pixel(x, y)[3];
        sx += a * (x + 0.5), sy += a * (y + 0.5), sw += a;
      }
    }
    EXPECT_NEAR(sx / sw, 200, 0.5);
    EXPECT_NEAR(sy / sw, 150, 0.5);
  }
}

TEST(render, box_from_the_front_is_a_rectangle_of_its_width_and_height) {
  // 20 wide (x), 10 deep (y), 6 high (z): the front view shows 20 x 6.
  RenderMesh box;
  box.mesh = test::box_mesh(Vec3(-10, -5, -3), Vec3(10, 5, 3));
  RenderOptions o;
  o.view = View::Front;
  o.background = Background::Transparent;
  const Rendering out = render(std::span(&box, 1), o);
  int x0 = out.image.width, x1 = -1, y0 = out.image.height, y1 = -1;
  for (int y = 0; y < out.image.height; ++y) {
    for (int x = 0; x < out.image.width; ++x) {
      if (out.image.pixel(x, y)[3] < 128) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  const double w = x1 - x0 + 1, h = y1 - y0 + 1;
  EXPECT_NEAR(w, 20 * out.camera.scale, 1.0);
  EXPECT_NEAR(h, 6 * out.camera.scale, 1.0);
  EXPECT_NEAR(w / h, 20.0 / 6.0, 0.05);
  // A full rectangle: every pixel inside its border is opaque, and the area is w * h.
  for (int y = y0 + 1; y < y1; ++y)
    for (int x = x0 + 1; x < x1; ++x) ASSERT_EQ(out.image.pixel(x, y)[3], 255) << x << "," << y;
  EXPECT_NEAR(covered_area(out.image) / (20 * 6 * out.camera.scale * out.camera.scale), 1.0, 0.01);
}

TEST(render, no_view_is_blank) {
  const model::Shape rivet = model::round_union(
      model::cylinder(2, 12), model::translate(model::truncated_cone(4, 2, 3), 0, 0, 12), 0.5);
  const RenderMesh m = meshed(rivet, 0.1, true);
  for (View view :
       {View::Iso, View::Front, View::Back, View::Top, View::Bottom, View::Left, View::Right}) {
    RenderOptions o;
    o.view = view;
    o.edges = true;
    const Rendering out = render(std::span(&m, 1), o);
    // At least 5% of the picture shows the part, and the shading is not one flat tone.
    EXPECT_GT(non_white(out.image), std::size_t(0.05 * 400 * 300)) << view_name(view);
    int lo = 255, hi = 0;
    for (int y = 0; y < out.image.height; ++y) {
      for (int x = 0; x < out.image.width; ++x) {
        const auto* p = out.image.pixel(x, y);
        if (p[0] == 255 && p[1] == 255 && p[2] == 255) continue;
        lo = std::min<int>(lo, p[1]), hi = std::max<int>(hi, p[1]);
      }
    }
    EXPECT_GT(hi - lo, 60) << view_name(view);
  }
}

TEST(render, views_look_along_their_axes) {
  // A box long in x, then y, then z: front shows x across, right shows y across, top x and y.
  RenderMesh box;
  box.mesh = test::box_mesh(Vec3(0, 0, 0), Vec3(30, 12, 5));
  const struct {
    View view;
    double across, high;
  } cases[] = {{View::Front, 30, 5}, {View::Back, 30, 5}, {View::Right, 12, 5},
               {View::Left, 12, 5},  {View::Top, 30, 12}, {View::Bottom, 30, 12}};
  for (const auto& c : cases) {
    RenderOptions o;
    o.view = c.view;
    o.background = Background::Transparent;
    const Rendering out = render(std::span(&box, 1), o);
    EXPECT_NEAR(covered_area(out.image) / (c.across * c.high * std::pow(out.camera.scale, 2)), 1,
                0.01)
        << view_name(c.view);
    EXPECT_NEAR(
        std::min(o.width * (1 - 2 * o.margin) / c.across, o.height * (1 - 2 * o.margin) / c.high),
        out.camera.scale, 1e-9)
        << view_name(c.view);
  }
}

TEST(render, direction_and_zoom_move_the_camera) {
  RenderMesh box;
  box.mesh = test::box_mesh(Vec3(-4, -3, -2), Vec3(4, 3, 2));
  // Azimuth -45, elevation atan(1 / sqrt 2) is the iso view itself.
  RenderOptions iso, by_angles;
  by_angles.direction = std::array<double, 2>{-45, std::atan(1 / std::sqrt(2.0)) * 180 / M_PI};
  const Rendering a = render(std::span(&box, 1), iso), b = render(std::span(&box, 1), by_angles);
  EXPECT_NEAR(a.camera.forward.dot(b.camera.forward), 1, 1e-12);
  EXPECT_NEAR(a.camera.up.dot(b.camera.up), 1, 1e-12);
  EXPECT_NEAR(a.camera.scale, b.camera.scale, 1e-9 * a.camera.scale);
  // Straight from above, z points at the camera; from below, away.
  by_angles.direction = std::array<double, 2>{30, 90};
  EXPECT_NEAR(render(std::span(&box, 1), by_angles).camera.forward.z(), -1, 1e-12);
  by_angles.direction = std::array<double, 2>{30, -90};
  EXPECT_NEAR(render(std::span(&box, 1), by_angles).camera.forward.z(), 1, 1e-12);
  // Zoom 2 doubles the scale: the front face's area grows 4 times (it still fits).
  RenderOptions front{.view = View::Front, .background = Background::Transparent};
  const Rendering one = render(std::span(&box, 1), front);
  front.zoom = 2;
  front.margin = 0.3;  // with a wide margin, so the zoomed box stays inside the picture
  const Rendering shrunk = render(
      std::span(&box, 1),
      RenderOptions{.view = View::Front, .background = Background::Transparent, .margin = 0.3});
  const Rendering two = render(std::span(&box, 1), front);
  EXPECT_NEAR(two.camera.scale, 2 * shrunk.camera.scale, 1e-9);
  EXPECT_NEAR(covered_area(two.image) / covered_area(shrunk.image), 4, 0.05);
  EXPECT_GT(one.camera.scale, shrunk.camera.scale);
}

TEST(mesh_bodies, smoothing_moves_vertices_of_the_intersection_curve_only) {
  const model::Shape shape =
      model::unite({model::cylinder(2, 6), model::translate(model::cylinder(4, 2), 0, 0, 6)});
  const std::vector<Body> bodies = {{"rivet", shape, std::nullopt, {}}};
  BodyMeshOptions plain{.resolution = 0.25, .sharp_features = false};
  BodyMeshOptions smoothed = plain;
  smoothed.smooth_boundaries = true;
  const auto a = mesh_bodies(bodies, plain), b = mesh_bodies(bodies, smoothed);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(a[0].mesh.triangles, b[0].mesh.triangles);
  std::size_t moved = 0;
  for (std::size_t v = 0; v < a[0].mesh.vertices.size(); ++v) {
    const Vec3 &p = a[0].mesh.vertices[v], &q = b[0].mesh.vertices[v];
    if ((p - q).norm() < 1e-12) continue;
    ++moved;
    // Only near the joint circle (radius 2 at z = 6), within a cell or two.
    EXPECT_NEAR(p.z(), 6, 0.6);
  }
  EXPECT_GT(moved, 10u);
  // A body that is not a boolean is left as meshed.
  const std::vector<Body> ball = {{"ball", model::sphere(3), std::nullopt, {}}};
  EXPECT_EQ(mesh_bodies(ball, plain)[0].mesh.vertices,
            mesh_bodies(ball, smoothed)[0].mesh.vertices);
}

TEST(render, bodies_keep_their_material_colours) {
  parts::Material red, blue;
  red.name = "red";
  red.color = {0.9, 0.1, 0.1};
  blue.name = "blue";
  blue.color = {0.1, 0.2, 0.9};
  const std::vector<Body> bodies = {
      {"left", model::translate(model::sphere(4), -6, 0, 0), red, {}},
      {"right", model::translate(model::sphere(4), 6, 0, 0), blue, {}}};
  BodyMeshOptions mo;
  mo.resolution = 0.25;
  const std::vector<RenderMesh> meshes = mesh_bodies(bodies, mo);
  ASSERT_EQ(meshes.size(), 2u);
  RenderOptions o;
  o.view = View::Front;
  const Rendering out = render(meshes, o);
  // Left half red, right half blue: count strongly coloured pixels on each side.
  std::size_t red_left = 0, blue_right = 0, wrong = 0;
  for (int y = 0; y < out.image.height; ++y) {
    for (int x = 0; x < out.image.width; ++x) {
      const auto* p = out.image.pixel(x, y);
      const bool is_red = p[0] > p[2] + 60, is_blue = p[2] > p[0] + 60;
      if (x < 200) red_left += is_red, wrong += is_blue;
      if (x >= 200) blue_right += is_blue, wrong += is_red;
    }
  }
  EXPECT_GT(red_left, 3000u);
  EXPECT_GT(blue_right, 3000u);
  EXPECT_EQ(wrong, 0u);
}

TEST(render, edges_draw_dark_outlines) {
  const RenderMesh ball = meshed(model::sphere(5), 0.2, true);
  RenderOptions plain, lined;
  lined.edges = true;
  const Image a = render(std::span(&ball, 1), plain).image;
  const Image b = render(std::span(&ball, 1), lined).image;
  auto dark = [](const Image& img) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < img.rgba.size(); i += 4) n += img.rgba[i + 1] < 60;
    return n;
  };
  // The outline of a disc of radius ~132 px, about 1.5 px wide: some 800 dark pixels or more.
  EXPECT_GT(dark(b), dark(a) + 500);
}

TEST(render, field_normals_shade_a_coarse_sphere_smoothly) {
  // A very coarse mesh: mesh normals shade it in facets, the field's gradient does not. The
  // sphere lit the same way by exact normals is compared with both.
  const model::Shape s = model::sphere(10);
  const RenderMesh coarse = meshed(s, 2.5, true), fine = meshed(s, 0.1, false);
  RenderOptions o;
  o.view = View::Front;
  o.crease_angle = 0;  // flat facets when the mesh's normals are used
  const Image exact = render(std::span(&fine, 1), RenderOptions{.view = View::Front}).image;
  const Image by_field = render(std::span(&coarse, 1), o).image;
  o.field_normals = false;
  const Image by_mesh = render(std::span(&coarse, 1), o).image;
  auto difference = [&](const Image& img) {
    double sum = 0;
    std::size_t n = 0;
    // Inside a disc of 0.8 of the radius, away from the coarse silhouette.
    for (int y = 0; y < 300; ++y) {
      for (int x = 0; x < 400; ++x) {
        if (std::hypot(x - 200, y - 150) > 0.8 * 132) continue;
        sum += std::abs(int(img.pixel(x, y)[1]) - int(exact.pixel(x, y)[1]));
        ++n;
      }
    }
    return sum / double(n);
  };
  EXPECT_LT(difference(by_field), 3.0);
  EXPECT_GT(difference(by_mesh), 2 * difference(by_field));
}

TEST(render, rejects_bad_options_naming_them) {
  RenderMesh box;
  box.mesh = test::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  auto message = [&](const RenderOptions& o) -> std::string {
    try {
      render(std::span(&box, 1), o);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidParameter);
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message({.width = 0}).find("width = 0"), std::string::npos);
  EXPECT_NE(message({.width = 0}).find("4096"), std::string::npos);
  EXPECT_NE(message({.height = 5000}).find("height = 5000"), std::string::npos);
  EXPECT_NE(message({.supersample = 0}).find("supersample"), std::string::npos);
  EXPECT_NE(message({.margin = 0.5}).find("margin"), std::string::npos);
  // Nothing to draw.
  try {
    render(std::span<const RenderMesh>{}, {});
    ADD_FAILURE() << "no error for an empty scene";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no triangle"), std::string::npos);
  }
}

TEST(view_from_name, knows_every_view_and_lists_them_when_wrong) {
  for (View v :
       {View::Iso, View::Front, View::Back, View::Top, View::Bottom, View::Left, View::Right})
    EXPECT_EQ(view_from_name(view_name(v)), v);
  try {
    view_from_name("sideways");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'sideways'"), std::string::npos) << m;
    EXPECT_NE(m.find(std::string(view_names())), std::string::npos) << m;
  }
}

class png_files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("frep_png_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(png_files, read_back_gives_the_same_size_and_pixels) {
  RenderMesh box;
  box.mesh = test::box_mesh(Vec3(0, 0, 0), Vec3(3, 2, 1));
  for (Background bg : {Background::White, Background::Transparent}) {
    RenderOptions o;
    o.width = 123;
    o.height = 77;
    o.background = bg;
    const Image img = render(std::span(&box, 1), o).image;
    const std::string path = (dir_ / "box.png").string();
    write_png(path, img);
    const Image back = read_png(path);
    EXPECT_EQ(back.width, 123);
    EXPECT_EQ(back.height, 77);
    EXPECT_EQ(back.rgba, img.rgba);
    // Only the picture is left in the folder (the temporary file was renamed).
    EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  }
}

TEST_F(png_files, a_failed_write_leaves_no_file) {
  Image img;
  img.width = 2;
  img.height = 2;
  img.rgba.assign(16, 255);
  const std::string path = (dir_ / "missing" / "x.png").string();
  try {
    write_png(path, img);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::Io);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(path));
  // A picture whose size does not match its pixels is refused before any file is made.
  img.rgba.resize(12);
  EXPECT_THROW(write_png((dir_ / "bad.png").string(), img), Error);
  EXPECT_FALSE(fs::exists(dir_ / "bad.png"));
  EXPECT_TRUE(fs::is_empty(dir_));
  // A file that is not a PNG.
  std::FILE* f = std::fopen((dir_ / "fake.png").c_str(), "w");
  std::fputs("not a picture", f);
  std::fclose(f);
  EXPECT_THROW(read_png((dir_ / "fake.png").string()), Error);
}

}  // namespace
}  // namespace frep::exchange
