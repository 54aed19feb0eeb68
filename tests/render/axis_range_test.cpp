// Ranges that a plot can draw: the degenerate data of issue 30 (every ratio 0.2 ± 4e-17) hung PLplot's tick loop.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <thread>

#include <doctest/doctest.h>

#include "errors/input_error.h"
#include "render/axis_range.h"
#include "render/camera.h"
#include "render/plot2d.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::render;

namespace {

std::string out_path(const std::string& name) {
  std::filesystem::create_directories(CMGATLAS_TEST_TMP);
  return std::string(CMGATLAS_TEST_TMP) + "/axis_range_" + name;
}

// Whether `f` returns within `limit_s` in a forked child (killed when it does not): a hang fails the test instead of
// stopping the run.
bool finishes_within(double limit_s, const std::function<void()>& f) {
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    try {
      f();
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > limit_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// `n` ulps above v.
double ulps_above(double v, int n) {
  for (int i = 0; i < n; ++i) v = std::nextafter(v, INFINITY);
  return v;
}

}  // namespace

TEST_CASE("drawable_range keeps a span of data and fixes one at rounding level around its value") {
  // A span of data is kept as it is, in order.
  CHECK(drawable_range(1.0, 2.0).lo == 1.0);
  CHECK(drawable_range(1.0, 2.0).hi == 2.0);
  CHECK(drawable_range(2.0, 1.0).lo == 1.0);
  CHECK(drawable_range(-3.0, 1e-3).hi == 1e-3);
  // 0.2 ± 4e-17 (issue 30) and a single value: v ± 0.1% of v.
  for (const auto& [lo, hi] : {std::pair{0.2 - 4e-17, 0.2 + 4e-17}, std::pair{0.2, 0.2}}) {
    const AxisRange r = drawable_range(lo, hi);
    CHECK(r.lo == doctest::Approx(0.1998).epsilon(1e-12));
    CHECK(r.hi == doctest::Approx(0.2002).epsilon(1e-12));
  }
  CHECK(drawable_range(-5.0, -5.0).lo == doctest::Approx(-5.005));
  CHECK(drawable_range(-5.0, -5.0).hi == doctest::Approx(-4.995));
  CHECK(drawable_range(1e300, 1e300).lo == doctest::Approx(0.999e300));
  // The threshold: 64 ulps of the value is rounding, 65 is data.
  const double ulp = std::nextafter(1.0, 2.0) - 1.0;
  CHECK(drawable_range(1.0, 1.0 + 64 * ulp).hi == doctest::Approx(1.001));
  CHECK(drawable_range(1.0, 1.0 + 65 * ulp).hi == 1.0 + 65 * ulp);
  // 0, values too small to scale by, and no data at all: -1 to 1.
  for (const auto& [lo, hi] : {std::pair{0.0, 0.0}, std::pair{-1e-300, 1e-300},
                               std::pair<double, double>{INFINITY, -INFINITY}, std::pair<double, double>{NAN, NAN}}) {
    CHECK(drawable_range(lo, hi).lo == -1.0);
    CHECK(drawable_range(lo, hi).hi == 1.0);
  }
  // One end not finite: the other's value.
  CHECK(drawable_range(NAN, 3.0).lo == doctest::Approx(2.997));
  CHECK(drawable_range(-INFINITY, 3.0).hi == doctest::Approx(3.003));
  // Ends beyond 1e300 are clamped, so that hi - lo is finite.
  const AxisRange wide = drawable_range(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  CHECK(wide.lo == -1e300);
  CHECK(std::isfinite(wide.hi - wide.lo));
  // The extent of the finite values only.
  CHECK(finite_extent({3.0, NAN, -2.0, INFINITY}).lo == -2.0);
  CHECK(finite_extent({3.0, NAN, -2.0, INFINITY}).hi == 3.0);
  CHECK(finite_extent({NAN}).lo > finite_extent({NAN}).hi);
}

TEST_CASE("nice_ticks ends on a span of a few ulps, and keeps its ticks on a span of data") {
  // Before, a step of a few ulps added to a tick did not move it: the loop never ended. In a child, so that a hang
  // fails the test; there, a tick other than the one at lo fails it too.
  for (int n : {1, 2, 3, 4, 10, 64}) {
    CAPTURE(n);
    CHECK(finishes_within(10.0, [n] {
      if (nice_ticks(0.2, ulps_above(0.2, n), 5) != std::vector<double>{0.2}) throw std::runtime_error("ticks");
    }));
  }
  // 0.25 gives 5 ticks over [0, 1], the target; 0.2 would give 6.
  const std::vector<double> t = nice_ticks(0.0, 1.0, 5);
  REQUIRE(t.size() == 5);
  for (size_t k = 0; k < t.size(); ++k) CHECK(t[k] == 0.25 * static_cast<double>(k));
  // A span of 65 ulps is data: ticks of its own, increasing, inside it.
  const double hi = ulps_above(1.0, 65);
  const std::vector<double> narrow = nice_ticks(1.0, hi, 5);
  CHECK(narrow.size() >= 2);
  for (size_t k = 0; k < narrow.size(); ++k) {
    CHECK(narrow[k] >= 1.0);
    CHECK(narrow[k] <= hi);
    if (k > 0) CHECK(narrow[k] > narrow[k - 1]);
  }
}

TEST_CASE("Histograms, heat maps and line plots of values equal but for rounding finish and are written") {
  PlotPage page{4.0, 3.0, 100.0, 8.0};
  const std::vector<double> ratios = {0.2 - 4e-17, 0.2, 0.2 + 4e-17, 0.2};
  // The counts over the fixed span: every value in the middle two bins of 20.
  const std::vector<double> counts = histogram_counts(ratios, 0.2 - 4e-17, 0.2 + 4e-17, 20);
  CHECK(counts[9] + counts[10] == 4.0);
  for (const std::string ext : {".png", ".svg"}) {
    CAPTURE(ext);
    const std::string hist = out_path("hist" + ext), heat = out_path("heat" + ext), lines = out_path("lines" + ext);
    std::filesystem::remove(hist), std::filesystem::remove(heat), std::filesystem::remove(lines);
    CHECK(
        finishes_within(20.0, [&] { plot_histogram(hist, page, "h", "ratio", ratios, 0.2 - 4e-17, 0.2 + 4e-17, 20); }));
    CHECK(std::filesystem::exists(hist));
    const std::vector<std::vector<double>> grid = {{0.2, 0.2 + 4e-17}, {0.2 - 4e-17, 0.2}};
    CHECK(finishes_within(20.0, [&] {
      plot_heatmap(heat, page, "h", {-45, 45}, {0, 180}, grid, Colormap::by_name("viridis"),
                   ColorRange{0.2 - 4e-17, 0.2 + 4e-17}, "ratio");
    }));
    CHECK(std::filesystem::exists(heat));
    const PlotSeries flat{"flat", {0.0, 1.0, 2.0}, {0.2 - 4e-17, 0.2, 0.2 + 4e-17}};
    CHECK(finishes_within(20.0, [&] { plot_lines(lines, page, "l", "t", "y", {flat}); }));
    CHECK(std::filesystem::exists(lines));
  }
  // A value that is not finite is named, before anything is written.
  const std::string bad = out_path("bad.png");
  std::filesystem::remove(bad);
  CHECK_THROWS_WITH_AS(plot_histogram(bad, page, "h", "ratio", {0.2, NAN}, 0.2, 0.2, 20),
                       "histogram: value 1 = nan: not finite", InputError);
  CHECK_THROWS_AS(plot_lines(bad, page, "l", "t", "y", {PlotSeries{"s", {0.0, 1.0}, {0.0, INFINITY}}}), InputError);
  CHECK_FALSE(std::filesystem::exists(bad));
}
