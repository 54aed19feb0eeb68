// The report's sentences say what their numbers say.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "atlas/report/report_text.h"
#include "config/scenario.h"
#include "maneuver/direction_set.h"

using cmgatlas::atlas::is_paper_map_scenario;
using cmgatlas::atlas::ratio_sentence;

TEST_CASE("The ratio sentence says below or above as the ratios do, and which formulation the paper is closest to") {
  const std::vector<double> angles = {5, 10, 30, 60};
  const std::vector<double> paper = {1.01, 1.01, 0.97, 0.97};
  // Every free/free mean below 1: a range below the approximate estimate, no minus sign.
  const std::string below = ratio_sentence(angles, {0.90, 0.92, 0.94, 0.95}, {0.99, 1.0, 0.96, 0.97}, paper);
  CHECK(below.find("lies 5.0-10.0% below the approximate estimate") != std::string::npos);
  CHECK(below.find("-%") == std::string::npos);
  CHECK(below.find("closest to the problem with the gimbals returning to theta0") != std::string::npos);
  // Every mean above 1: above, with positive numbers.
  const std::string above = ratio_sentence(angles, {1.02, 1.05, 1.03, 1.01}, {1.2, 1.2, 1.2, 1.2}, paper);
  CHECK(above.find("lies 1.0-5.0% above the approximate estimate") != std::string::npos);
  CHECK(above.find("closest to the free/free problem") != std::string::npos);
  // Both sides.
  const std::string both = ratio_sentence(angles, {0.9, 1.1, NAN, 1.0}, {NAN, NAN, NAN, NAN}, paper);
  CHECK(both.find("between 10.0% below and 10.0% above") != std::string::npos);
  CHECK(both.find("paper's ratio means") == std::string::npos);  // no angle has both formulations
  // The mean differences are the ones stated.
  const std::string d = ratio_sentence({5}, {0.93}, {1.0}, {0.97});
  CHECK(d.find("differ from ours by 0.040 on average for free/free and 0.030 with the gimbals") != std::string::npos);
  // Nothing to say without a free/free mean.
  CHECK(ratio_sentence(angles, {NAN, NAN, NAN, NAN}, paper, paper).empty());
}

TEST_CASE("The paper's values apply to Table 2's spacecraft in paper mode only") {
  cmgatlas::Scenario s = cmgatlas::builtin_scenario("table2");
  CHECK(is_paper_map_scenario(s));
  s.spacecraft.hw_Nms = 0.06;
  CHECK_FALSE(is_paper_map_scenario(s));
  s = cmgatlas::builtin_scenario("table2");
  s.spacecraft.J_kgm2(0, 1) = s.spacecraft.J_kgm2(1, 0) = 0.01;
  CHECK_FALSE(is_paper_map_scenario(s));
  s = cmgatlas::builtin_scenario("table2");
  s.maneuver.mode = cmgatlas::Mode::kExact;
  CHECK_FALSE(is_paper_map_scenario(s));
  CHECK_FALSE(is_paper_map_scenario(cmgatlas::builtin_scenario("table5")));
}

TEST_CASE("The eigen-axis cost compares the directions both maps solved, and counts solves below the free path") {
  using cmgatlas::OptimalStatus;
  using cmgatlas::atlas::MapRun;
  auto map_of = [](const std::string& grid, std::vector<double> angles) {
    MapRun m;
    m.map.directions = cmgatlas::make_direction_set(grid);
    m.map.angles_deg = std::move(angles);
    m.optimal.emplace();
    m.optimal->cells.resize(m.map.angles_deg.size() * m.map.directions.directions.size());
    return m;
  };
  // The free path on latlong:20 at 5° and 30°, the eigen-axis path on latlong:60 (its 14 directions are among
  // latlong:20's 146) at 30° and 60°.
  auto verified = [](double T) {
    cmgatlas::atlas::OptimalCell c;
    c.status = OptimalStatus::kOk;
    c.T_s = T;
    return c;
  };
  MapRun free_path = map_of("latlong:20", {5, 30}), eigen = map_of("latlong:60", {30, 60});
  const auto& fd = free_path.map.directions.directions;
  const auto& ed = eigen.map.directions.directions;
  for (size_t d = 0; d < fd.size(); ++d)
    for (int a = 0; a < 2; ++a) free_path.optimal->cells[a * fd.size() + d] = verified(10.0 + d);
  std::vector<double> eigen_T(ed.size());
  for (size_t d = 0; d < ed.size(); ++d) {
    const size_t df =
        std::find_if(fd.begin(), fd.end(), [&](const auto& v) { return (v - ed[d]).norm() < 1e-9; }) - fd.begin();
    REQUIRE(df < fd.size());
    eigen_T[d] = (10.0 + df) * (d == 0 ? 0.99 : 1.0 + 0.01 * d);  // direction 0: below the free path by 1%
    eigen.optimal->cells[d] = verified(eigen_T[d]);
  }
  eigen.optimal->cells[1]->status = OptimalStatus::kUnverified;  // not compared
  const nlohmann::json c = cmgatlas::atlas::eigen_path_costs(free_path, eigen);
  REQUIRE(c.size() == 1);  // 60° has no free-path map
  CHECK(c[0]["angle_deg"] == 30.0);
  CHECK(c[0]["directions"] == static_cast<int>(ed.size()) - 1);
  CHECK(c[0]["shorter"] == 1);
  CHECK(c[0]["min_pct"].get<double>() == doctest::Approx(-1.0));
  CHECK(c[0]["max_pct"].get<double>() == doctest::Approx(1.0 * (ed.size() - 1)));
  double mean = -1.0;
  for (size_t d = 2; d < ed.size(); ++d) mean += 1.0 * d;
  CHECK(c[0]["mean_pct"].get<double>() == doctest::Approx(mean / (ed.size() - 1)));
  CHECK(cmgatlas::atlas::eigen_path_costs(free_path, std::nullopt).is_null());
}
