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
