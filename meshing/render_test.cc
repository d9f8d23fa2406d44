// The field picture of a deformed mesh (the trial report's snapshots): the colours are the
// colour map's at the element values, the displacement moves the picture, the colour bar
// runs from lo (bottom) to hi (top), bad sizes and view names are errors; and the model
// picture (cosim model build) still writes a PNG.
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "fem/mesh_gen.h"
#include "meshing/render.h"
#include "tests/cli_test_util.h"

namespace cosim::meshing {
namespace {

Eigen::Vector3d Pixel(const Image& im, int x, int y) {
  const size_t i = 3 * (static_cast<size_t>(y) * im.width + x);
  return Eigen::Vector3d(im.rgb[i], im.rgb[i + 1], im.rgb[i + 2]) / 255.0;
}

// Viewed from the front (anterior) with the identity R_GF, FE = ground: screen x = -z,
// screen y = y; the box [0,10]^3 fills the middle of the single view.
TEST(RenderField, ColoursFollowTheValuesAndTheColourBar) {
  const fem::Mesh mesh = fem::MakeBox(2, 2, 2, 10, 10, 10);
  const std::vector<double> v(mesh.NumElements(), 2.0);  // all at hi
  FieldImageOptions o;
  o.width = 400;
  o.height = 300;
  o.views = {"anterior"};
  o.lo = 1;
  o.hi = 2;
  const Image im = RenderFieldImage({}, mesh, {}, v, Eigen::Matrix3d::Identity(), o);
  ASSERT_EQ(im.width, 400);
  ASSERT_EQ(im.height, 300);
  // The view is the left 400 - 130 px; its centre shows the box face: the colour of hi
  // (yellow), shaded by at most the ambient factor 0.6.
  const Eigen::Vector3d c = Pixel(im, 135, 150), yellow = FieldColour(1);
  const double shade = c.norm() / yellow.norm();
  EXPECT_GT(shade, 0.59);
  EXPECT_LT((c - shade * yellow).norm(), 0.02) << c.transpose();
  // Corners are background.
  EXPECT_EQ(Pixel(im, 2, 2), Eigen::Vector3d::Ones());
  // The colour bar: lo at the bottom, hi at the top.
  const int bx = 400 - 130 + 16 + 12;
  EXPECT_LT((Pixel(im, bx, 300 / 10 + 1) - FieldColour(1)).norm(), 0.03);
  EXPECT_LT((Pixel(im, bx, 300 - 300 / 10 - 1) - FieldColour(0)).norm(), 0.03);
}

TEST(RenderField, TheDisplacementMovesThePicture) {
  const fem::Mesh mesh = fem::MakeBox(1, 1, 1, 10, 10, 10);
  const std::vector<double> v(mesh.NumElements(), 1.0);
  FieldImageOptions o;
  o.width = 430;
  o.height = 300;
  o.views = {"anterior"};
  o.colour_bar = false;
  // A common box so that both pictures share scale and centre.
  o.box_lo = Eigen::Vector3d(-20, -20, -20);
  o.box_hi = Eigen::Vector3d(30, 30, 30);
  Eigen::MatrixXd up = Eigen::MatrixXd::Zero(mesh.NumNodes(), 3);
  up.col(1).setConstant(15);  // +15 mm in y: up on the screen
  const Image a = RenderFieldImage({}, mesh, {}, v, Eigen::Matrix3d::Identity(), o);
  const Image b = RenderFieldImage({}, mesh, up, v, Eigen::Matrix3d::Identity(), o);
  auto top_row = [](const Image& im) {
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        if (Pixel(im, x, y) != Eigen::Vector3d::Ones()) return y;
    return -1;
  };
  const double px_per_mm = 0.92 * 300 / 50.0;
  ASSERT_GE(top_row(a), 0);
  EXPECT_NEAR(top_row(a) - top_row(b), 15 * px_per_mm, 2);
}

TEST(RenderField, BadSizesAndViewsAreErrors) {
  const fem::Mesh mesh = fem::MakeBox(1, 1, 1, 1, 1, 1);
  const std::vector<double> v(mesh.NumElements(), 1.0);
  EXPECT_THROW(RenderFieldImage({}, mesh, {}, std::vector<double>(2, 1.0), Eigen::Matrix3d::Identity()),
               std::invalid_argument);
  EXPECT_THROW(RenderFieldImage({}, mesh, Eigen::MatrixXd::Zero(3, 3), v, Eigen::Matrix3d::Identity()),
               std::invalid_argument);
  FieldImageOptions o;
  o.views = {"inferior"};
  try {
    RenderFieldImage({}, mesh, {}, v, Eigen::Matrix3d::Identity(), o);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown view 'inferior'"), std::string::npos) << e.what();
  }
}

TEST(RenderModel, StillWritesAPng) {
  const test::ScratchDir d;
  fem::Mesh mesh = fem::MakeBox(2, 1, 1, 20, 10, 10);
  mesh.element_fiber.assign(mesh.NumElements(), Eigen::Vector3d::UnitX());
  RenderModelPng(d / "m.png", {}, mesh, {{0, mesh.NumElements()}}, Eigen::Matrix3d::Identity(), 300, 120);
  const std::string png = test::Slurp(d / "m.png");
  ASSERT_GT(png.size(), 100u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

}  // namespace
}  // namespace cosim::meshing
