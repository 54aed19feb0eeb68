#include <cstdio>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/bench.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

cxxopts::Options robust_options() {
  cxxopts::Options options("cmgatlas bench robust",
                           "Time-optimal solves over seeded random valid scenarios and maneuvers (J with off-diagonal "
                           "terms, hw, bounds, theta0, axes anywhere, angles in (0, 180]): the share that verifies");
  options.add_options()("count", "scenarios", cxxopts::value<int>()->default_value("200"))(
      "seed", "random seed", cxxopts::value<unsigned long long>()->default_value("1"))(
      "case", "solve only this case of the set (with every start's outcome)", cxxopts::value<int>())(
      "json", "print JSON")("h,help", "this help");
  add_optimal_options(options);
  return options;
}

// Progress on stderr: the solves so far, redrawn, and each failure's reason on its own lines.
void report_case(const RobustBenchCase& c, size_t total, int verified) {
  std::fprintf(stderr, "\rbench robust: %zu/%zu solved, %d verified", c.index + 1, total, verified);
  if (c.status != OptimalStatus::kOk)
    std::fprintf(stderr, "\ncase %zu %s: %s\n  %s\n", c.index, std::string(to_string(c.status)).c_str(),
                 c.reason.c_str(), c.scenario.c_str());
}

}  // namespace

// `cmgatlas bench robust`: the share of verified solves over seeded random scenarios, with each failure's reason.
int bench_robust(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = robust_options();
  const auto r = parse_options(options, "cmgatlas bench robust", args);
  if (r.count("help")) return out << options.help(), 0;
  RobustBenchRequest q;
  q.count = r["count"].as<int>();
  q.seed = r["seed"].as<unsigned long long>();
  if (r.count("case")) q.only_case = r["case"].as<int>();
  q.options = optimal_options_from(r);  // the optimal command's flags and checks
  q.on_case = report_case;
  const std::string bad_case = "robust_bench.only_case = " + std::to_string(q.only_case) + ": must be below ";
  const std::vector<std::pair<std::string, std::string>> flags = {
      {"robust_bench.count", "--count"},
      {bad_case + "robust_bench.count", "--case = " + std::to_string(q.only_case) + ": must be below --count"}};
  const RobustBenchResult result = with_flags(flags, [&] { return run_robust_bench(q); });
  std::fprintf(stderr, "\n");
  out << (r.count("json") ? bench_json(result).dump(2) + "\n" : bench_text(result));
  return 0;
}

}  // namespace cmgatlas::app
