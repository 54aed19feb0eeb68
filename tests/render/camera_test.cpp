#include <cmath>

#include <doctest/doctest.h>

#include "errors/input_error.h"
#include "render/camera.h"
#include "render/figure.h"
#include "render/overlay.h"

using namespace cmgatlas;
using namespace cmgatlas::render;

TEST_CASE("Camera presets are rotations, +z looks down, and the target projects to the centre") {
  for (const char* v : {"iso", "+x", "-x", "+y", "-y", "+z", "-z", "30,20", "-120,-45"}) {
    CAPTURE(v);
    const Camera c = make_camera(v, Eigen::Vector3d(1, 2, 3), 2.0, 400, 300);
    CHECK((c.world_to_view * c.world_to_view.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    CHECK(c.world_to_view.determinant() == doctest::Approx(1.0));
    const Eigen::Vector2d px = c.project_px(Eigen::Vector3d(1, 2, 3));
    CHECK(px.x() == doctest::Approx(200.0));
    CHECK(px.y() == doctest::Approx(150.0));
  }
  CHECK((make_camera("+z", Eigen::Vector3d::Zero(), 1, 10, 10).eye_direction() - Eigen::Vector3d::UnitZ()).norm() <
        1e-12);
  CHECK((make_camera("-x", Eigen::Vector3d::Zero(), 1, 10, 10).eye_direction() + Eigen::Vector3d::UnitX()).norm() <
        1e-12);
  // +z up on screen for side views: a point above the target projects above the centre (smaller pixel y).
  const Camera side = make_camera("+x", Eigen::Vector3d::Zero(), 1, 100, 100);
  CHECK(side.project_px(Eigen::Vector3d(0, 0, 0.5)).y() < 50.0);
  CHECK_THROWS_AS(make_camera("diagonal", Eigen::Vector3d::Zero(), 1, 10, 10), InputError);
  CHECK_THROWS_AS(make_camera("10,95", Eigen::Vector3d::Zero(), 1, 10, 10), InputError);
}

TEST_CASE("Fit to bounds keeps the aspect: a sphere projects to a circle inside the frame, for any canvas shape") {
  for (const auto& [w, h] : {std::pair{400, 300}, std::pair{300, 400}, std::pair{256, 256}}) {
    for (bool persp : {false, true}) {
      Camera c = make_camera("iso", Eigen::Vector3d::Zero(), 1.0, w, h);
      c.perspective = persp;
      double rx = 0, ry = 0;
      for (int i = 0; i < 360; ++i) {
        // Points on the sphere's silhouette circle (in the view plane through the target).
        const double a = i * 3.14159265358979 / 180;
        const Eigen::Vector3d p = c.world_to_view.transpose() * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
        const Eigen::Vector2d px = c.project_px(p);
        CHECK(px.x() >= 0);
        CHECK(px.x() <= w);
        CHECK(px.y() >= 0);
        CHECK(px.y() <= h);
        rx = std::max(rx, std::abs(px.x() - w / 2.0));
        ry = std::max(ry, std::abs(px.y() - h / 2.0));
      }
      CHECK(rx == doctest::Approx(ry).epsilon(1e-3));
    }
  }
}

TEST_CASE("Colorbar ticks are nice numbers inside the data range, with labels to match") {
  const std::vector<double> t = nice_ticks(6.237, 9.247, 5);
  REQUIRE(t.size() >= 3);
  CHECK(t.front() >= 6.237);
  CHECK(t.back() <= 9.247);
  CHECK(t[1] - t[0] == doctest::Approx(0.5));
  CHECK(tick_label(7.5, 0.5) == "7.5");
  CHECK(tick_label(8.0, 1.0) == "8");
  CHECK(tick_label(0.925, 0.025) == "0.925");
  const std::vector<double> r = nice_ticks(0.851, 1.007, 5);
  CHECK(r.front() >= 0.851);
  CHECK(r.back() <= 1.007);
}

TEST_CASE("Overlay layout: the colorbar sits right of the scene, inside the canvas, and text scales with dpi") {
  FigureSpec s;
  s.width_px = 1600;
  s.height_px = 1200;
  s.dpi = 300;
  s.title = "t";
  s.colorbar = ColorbarSpec{};
  const OverlayLayout l = overlay_layout(s);
  CHECK(l.font_px == doctest::Approx(8.0 * 300 / 72));  // 8 pt at 300 dpi
  CHECK(l.bar_x > l.scene_w - 1);
  CHECK(l.bar_x + l.bar_w < s.width_px);
  CHECK(l.bar_y + l.bar_h <= s.height_px);
  CHECK(l.scene_y > 0);
  CHECK(l.triad_y < l.scene_y + l.scene_h);
  s.colorbar.reset();
  CHECK(overlay_layout(s).scene_w == s.width_px);
}
