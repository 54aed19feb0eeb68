#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/common.h"
#include "atlas/stages.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

using FlagNames = std::vector<std::pair<std::string, std::string>>;

cxxopts::Options simulate_options() {
  cxxopts::Options options("cmgatlas simulate",
                           "Closed-loop attitude control along the reference (Section 5, Fig. 10)");
  options.add_options()("config", "scenario TOML (default: built-in Table 5)", cxxopts::value<std::string>())(
      "reference", "modified | approximate (default: the config's control.reference)", cxxopts::value<std::string>())(
      "epsilon", "floor of det(AAᵀ) in A#, in [1e-9, 100] (default: the config's control.epsilon)",
      cxxopts::value<std::string>())(
      "settle-s",
      "seconds simulated after the reference ends, in [0, 3600] (default: the config's control.settle_time_s)",
      cxxopts::value<std::string>())(
      "sample-s",
      "output sample interval [s] in [0.001, 10000], in whole 1 ms steps (default: 0.01, coarser for runs over 200 s "
      "so that simulation.csv has at most 20001 rows, about 12 MB); a run (reference + settle) covers at most 10000 s",
      cxxopts::value<std::string>())(
      "out", "output folder", cxxopts::value<std::string>()->default_value("out/simulate"))("json", "print JSON")(
      "h,help", "this help");
  return options;
}

// The text summary: times to 1 ms, angles to 4 significant digits (the JSON keeps every digit).
void print_simulation(const atlas::SimulationOutput& o, const std::string& csv, std::ostream& out) {
  const ControlResult& res = o.run.result;
  const ControlOptions& co = o.run.options;
  auto g = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return std::string(b);
  };
  out << "simulation: reference " << o.run.reference_note << " (" << time_text(o.run.reference_duration_s) << " s) + "
      << shortest(co.settle_s) << " s, J_r = J + Eq. 58, kp " << shortest(co.kp_Nm) << ", kd "
      << shortest(co.kd_Nms_rad) << ", epsilon " << shortest(co.epsilon) << "\n"
      << "  final attitude error " << g(o.json["final_attitude_error_deg"].get<double>()) << " deg, max tracking error "
      << g(o.json["max_tracking_error_deg"].get<double>()) << " deg\n"
      << "  within 0.01 deg of the target from t = "
      << (res.settled_at_s ? time_text(*res.settled_at_s) + " s" : "never") << "\n"
      << "  min det(AA\u1d40) " << g(res.min_det_AAT) << " at t = " << time_text(res.t_min_det_s) << " s; below "
      << shortest(co.singular_threshold) << ":";
  if (res.singular_intervals_s.empty()) out << " never";
  for (const auto& [a, b] : res.singular_intervals_s) out << " [" << time_text(a) << ", " << time_text(b) << "] s";
  out << "\n  max gimbal rate " << g(res.max_gimbal_rate_rad_s) << " rad/s; wrote " << csv << " ("
      << count_text(static_cast<long long>(res.samples.size()), "sample") << ", every "
      << shortest(o.json["sample_interval_s"].get<double>()) << " s)\n";
}

// The request of the flags, and the library's names of what they set: a value from the config keeps its key.
atlas::SimulationRequest simulate_request(const cxxopts::ParseResult& r, FlagNames& flags) {
  atlas::SimulationRequest q;
  q.scenario = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table5");
  ControlConfig& c = q.scenario.control;
  flags = {{"out", "--out"}};
  if (r.count("reference"))
    c.reference = r["reference"].as<std::string>(), flags.push_back({"control.reference", "--reference"});
  // Numbers as text, parsed here so that a message names the flag ("1e400", "nan").
  auto number = [&](const std::string& flag) {
    return parse_number_list(r[flag].as<std::string>(), "--" + flag).at(0);
  };
  if (r.count("epsilon")) c.epsilon = number("epsilon"), flags.push_back({"control.epsilon", "--epsilon"});
  if (r.count("settle-s"))
    c.settle_time_s = number("settle-s"), flags.push_back({"control.settle_time_s", "--settle-s"});
  if (r.count("sample-s")) q.sample_s = number("sample-s"), flags.push_back({"sample_s", "--sample-s"});
  q.out = r["out"].as<std::string>();
  return q;
}

}  // namespace

int simulate_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = simulate_options();
  const auto r = parse_options(options, "cmgatlas simulate", args);
  if (r.count("help")) return out << options.help(), 0;
  FlagNames flags;
  const atlas::SimulationRequest q = simulate_request(r, flags);
  const atlas::SimulationOutput o = with_flags(flags, [&] { return atlas::run_simulation(q); });
  for (const atlas::SingularStateWarning& w : o.run.warnings) std::cerr << w.message << "\n";
  if (r.count("json"))
    out << o.json.dump(2) << "\n";
  else
    print_simulation(o, (q.out / "simulation.csv").string(), out);
  return o.failure.empty() ? 0 : failure_status("simulate: " + o.failure);
}

}  // namespace cmgatlas::app
