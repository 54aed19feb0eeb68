#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/envelope.h"
#include "cmg/roof_array.h"
#include "cmg/singular_surfaces.h"
#include "test_support.h"

using namespace cmgatlas;

TEST_CASE("Ten singular parts: four Eq. 14 sheets and six Eq. 15–16 disks, tagged external or internal") {
  const auto parts = singular_parts(0.05);
  REQUIRE(parts.size() == 10);
  int sheets = 0, disks = 0, external = 0;
  for (const auto& p : parts) {
    (p.kind == SingularPart::Kind::kSheet ? sheets : disks)++;
    external += p.is_external;
  }
  CHECK(sheets == 4);
  CHECK(disks == 6);
  CHECK(external == 6);  // two 4H sheets and four 2H disks
}

TEST_CASE("Sheet points are momenta of singular gimbal states, and external sheets lie on the envelope") {
  const double hw = 0.05, pi = std::numbers::pi;
  for (int k = 0; k < 300; ++k) {
    // A 4H-type singular state (Eq. 25) and its momentum (Eq. 14).
    const double t1 = test::uniform(-pi, pi), t2 = test::uniform(-pi, pi);
    const Vector4d th = singular_sheet_gimbals(t1, t2);
    REQUIRE(std::abs(singularity_measure(th)) < 1e-12);
    const Eigen::Vector3d h = cmg_momentum(th, hw);
    // It lies on one of the four sheets.
    bool on_sheet = false;
    for (const auto& p : singular_parts(hw)) {
      if (p.kind != SingularPart::Kind::kSheet) continue;
      if (std::abs(singular_sheet_height(p, h[0], h[1], hw) - h[2]) < 1e-12) {
        on_sheet = true;
        if (p.is_external) REQUIRE(h.norm() == doctest::Approx(envelope_radius(h, hw).h_env_Nms).epsilon(1e-9));
      }
    }
    REQUIRE(on_sheet);
  }
}

TEST_CASE("singular_part_gimbals: a singular state with the momentum of any point of any part") {
  const double hw = 0.07;
  for (const SingularPart& p : singular_parts(hw)) {
    CAPTURE(p.name);
    for (double a = -0.95; a <= 0.96; a += 0.19) {
      for (double b = -0.95; b <= 0.96; b += 0.19) {
        Eigen::Vector3d h;
        if (p.kind == SingularPart::Kind::kSheet) {
          h = Eigen::Vector3d(2 * hw * a, 2 * hw * b, 0.0);
          h[2] = singular_sheet_height(p, h[0], h[1], hw);
        } else {  // a point of the disk: radius fraction |a|, angle from b
          const Eigen::Vector3d e1 = p.normal.unitOrthogonal(), e2 = p.normal.cross(e1);
          h = p.centre_Nms + p.radius_Nms * std::abs(a) * (std::cos(3.1 * b) * e1 + std::sin(3.1 * b) * e2);
        }
        const Vector4d th = singular_part_gimbals(p, h, hw);
        REQUIRE((cmg_momentum(th, hw) - h).norm() < 1e-12);
        REQUIRE(std::abs(singularity_measure(th)) < 1e-12);
      }
    }
  }
}
