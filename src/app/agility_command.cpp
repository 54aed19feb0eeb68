#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/agility.h"
#include "errors/input_error.h"

namespace cmgatlas::app {

namespace {

using Flags = std::vector<std::pair<std::string, std::string>>;

cxxopts::Options agility_options() {
  cxxopts::Options options("cmgatlas agility",
                           "The agility model for planners: the minimum slew time over rotation axes x angles, "
                           "with the final gimbals at theta0, in an HDF5 file and its CSV twin");
  options.add_options()("config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())(
      "kind", "approx (the approximate estimate) | optimal (the time-optimal solve of every cell)",
      cxxopts::value<std::string>()->default_value("approx"))(
      "grid", "latlong:STEP_DEG (default: latlong:3 for approx, latlong:15 for optimal)",
      cxxopts::value<std::string>())(
      "angles-deg",
      "angles: numbers and START:STOP:STEP ranges, comma-separated (default 0:5:1,10:180:5; optimal "
      "0,5,10,20,30,45,60,90,120,150,180)",
      cxxopts::value<std::string>())("eigen-axis",
                                     "also solve every cell on the eigen-axis path (--kind optimal): the ratio map")(
      "starts", "optimal: multi-start count in [1, 50]", cxxopts::value<std::string>()->default_value("3"))(
      "jobs", "optimal: worker processes", cxxopts::value<int>()->default_value("1"))(
      "threads", "approximate map: threads, 0 for all cores", cxxopts::value<int>()->default_value("0"))(
      "out", "the HDF5 file (its CSV twin is written beside it, .csv)",
      cxxopts::value<std::string>()->default_value("out/agility.h5"))("json", "print the summary as JSON")(
      "quiet", "no progress output")("h,help", "this help");
  return options;
}

// The agility envelope at `times_s`: the worst, area-weighted mean and best reach over the model's axes.
void print_envelope(const AgilityModel& model, const std::vector<double>& times_s, std::ostream& out) {
  out << "Agility envelope (every slew about an axis up to its reach takes at most T):\n";
  out << "       T   worst reach   mean reach   best reach\n       [s]        [deg]        [deg]        [deg]\n";
  for (const EnvelopeRow& r : agility_envelope(model, times_s)) {
    char line[96];
    std::snprintf(line, sizeof line, "%8s %13.1f %12.1f %12.1f\n", shortest(r.T_s).c_str(), r.worst_deg, r.mean_deg,
                  r.best_deg);
    out << line;
  }
}

void print_agility(const AgilityData& m, const AgilityModel& model, const std::string& path, std::ostream& out) {
  const nlohmann::json s = agility_summary(m);
  out << "agility model (" << to_string(m.kind) << "), grid " << s["grid"].get<std::string>() << ": "
      << m.directions.size() << " directions x " << m.angles_deg.size() << " angles (0 to "
      << shortest(m.angles_deg.back()) << " deg)\n";
  out << "   angle     min T    mean T     max T" << (m.T_optimal_s.empty() ? "" : "  unverified") << "\n";
  out << "   [deg]       [s]       [s]       [s]\n";
  const char* key = m.kind == AgilityKind::kOptimal ? "optimal" : "approx";
  for (const nlohmann::json& a : s["per_angle"]) {
    const nlohmann::json& t = a[key];
    char line[128];
    std::snprintf(line, sizeof line, "%8s %9.3f %9.3f %9.3f", shortest(a["angle_deg"].get<double>()).c_str(),
                  t["min_T_s"].get<double>(), t["area_weighted_mean_T_s"].get<double>(), t["max_T_s"].get<double>());
    out << line;
    if (t.contains("unverified")) out << "  " << std::setw(10) << t["unverified"].get<long>();
    out << "\n";
  }
  out << "mean: weighted by each direction's share of the sphere.\n";
  print_envelope(model, default_envelope_times_s(model), out);
  for (const EigenAxisRatioRow& r : eigen_axis_ratios(m)) {
    char line[128];
    std::snprintf(line, sizeof line, "eigen-axis ratio at %s deg: T / T_eigen-axis mean %.4f, min %.4f (%d cells)\n",
                  shortest(r.angle_deg).c_str(), r.mean_ratio, r.min_ratio, r.cells);
    out << line;
  }
  out << "wrote " << path << " and " << agility_csv_path(path) << "\n";
}

}  // namespace

int agility_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = agility_options();
  const auto r = parse_options(options, "cmgatlas agility", args);
  if (r.count("help")) return out << options.help(), 0;
  AgilityRequest q;
  q.scenario = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table2");
  q.kind = parse_agility_kind(r["kind"].as<std::string>(), "--kind");
  if (r.count("grid")) q.grid = r["grid"].as<std::string>();
  if (r.count("angles-deg")) q.angles_deg = parse_number_ranges(r["angles-deg"].as<std::string>(), "--angles-deg");
  q.eigen_axis = r.count("eigen-axis") > 0;
  q.optimal.starts = with_flag(
      "--starts", [&] { return static_cast<int>(parse_number_list(r["starts"].as<std::string>(), "--starts")[0]); });
  q.jobs = r["jobs"].as<int>();
  q.threads = r["threads"].as<int>();
  const std::string path = r["out"].as<std::string>();
  if (path.empty()) throw InputError("--out: must name a file");
  ProgressBars bars(r.count("quiet") > 0);
  q.progress = bars.callback();
  const Flags flags = {{"agility.grid", "--grid"},
                       {"agility.angles_deg", "--angles-deg"},
                       {"agility.eigen_axis", "--eigen-axis"},
                       {"map.threads", "--threads"},
                       {"map.jobs", "--jobs"},
                       {"starts", "--starts"}};
  with_flags(flags, [&] { validate(q); });
  // Refuse a folder or a user's file before the work (write_agility_file checks again when it writes).
  if (std::filesystem::is_directory(path)) throw InputError("--out = " + path + ": is a folder; give a file name");
  const AgilityData m = with_flags(flags, [&] { return compute_agility(q); });
  bars.finish();
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  write_agility_file(m, path, "--out");
  const AgilityModel model(m, path);
  if (r.count("json"))
    out << agility_summary(m).dump(2) << "\n";
  else
    print_agility(m, model, path, out);
  return 0;
}

namespace {

cxxopts::Options slew_time_options() {
  cxxopts::Options options("cmgatlas slew-time",
                           "The minimum slew time between two attitudes from an agility model (cmgatlas agility)");
  options.add_options()("model", "the agility file (HDF5, or its CSV twin)", cxxopts::value<std::string>())(
      "from", "the attitude before: quaternion X,Y,Z,W (scalar last, as trajectory.csv)",
      cxxopts::value<std::string>())("to", "the attitude after: quaternion X,Y,Z,W", cxxopts::value<std::string>())(
      "axis", "or the rotation axis X,Y,Z in the body frame", cxxopts::value<std::string>())(
      "angle-deg", "and its angle [deg]", cxxopts::value<std::string>())(
      "batch",
      "a CSV of pairs (FILE, or - for standard input) with the header "
      "q_from_x,q_from_y,q_from_z,q_from_w,q_to_x,q_to_y,q_to_z,q_to_w; writes T_s,axis_x,axis_y,axis_z,angle_deg "
      "(with --check also T_direct_s,direct_status)",
      cxxopts::value<std::string>())("out", "--batch: write the CSV there (default: standard output)",
                                     cxxopts::value<std::string>())(
      "check", "also compute each slew directly (the model's kind: approximate estimate or optimal solve)")(
      "envelope-s", "print the agility envelope at these times [s] (comma-separated): worst, mean and best reach",
      cxxopts::value<std::string>())("json", "print JSON (one slew, or the envelope)")("h,help", "this help");
  return options;
}

Quaternion parse_quaternion(const std::string& text, const std::string& field) {
  const std::vector<double> v = parse_number_list(text, field);
  if (v.size() != 4) throw InputError(field + " = " + text + ": expected four numbers X,Y,Z,W (scalar last)");
  return Quaternion(v[0], v[1], v[2], v[3]);
}

// A file descriptor's bytes in blocks (standard input's through its descriptor: std::cin is synchronised with stdio
// and reads a character at a time), retried on EINTR.
ReadFn fd_reader(int fd, const std::string& source) {
  return [fd, source](char* buffer, size_t size) -> size_t {
    for (;;) {
      const ssize_t n = ::read(fd, buffer, size);
      if (n >= 0) return static_cast<size_t>(n);
      if (errno != EINTR) throw InputError("--batch = " + source + ": cannot read it (" + std::strerror(errno) + ")");
    }
  };
}

// The batch streamed from --batch to standard output or to --out (through a temporary file and a rename, so that a
// reader never sees half a table), a block at a time: memory stays bounded for any number of pairs.
int batch_slew_times(const AgilityModel& model, const cxxopts::ParseResult& r, std::ostream& out) {
  const std::string source = r["batch"].as<std::string>(), name = source == "-" ? "stdin" : source;
  const int in = source == "-" ? 0 : ::open(source.c_str(), O_RDONLY);
  if (in < 0) throw InputError("--batch = " + source + ": cannot read it (" + std::strerror(errno) + ")");
  DirectSlewFn direct;
  if (r.count("check"))
    direct = [&](const Eigen::Vector3d& axis, double angle_deg) {
      const DirectSlew d = direct_slew_time(model.data(), axis, angle_deg);
      return std::pair{d.T_s, d.status};
    };
  std::ofstream file;
  std::string path, tmp;
  if (r.count("out")) {
    path = r["out"].as<std::string>(), tmp = path + ".tmp." + std::to_string(::getpid());
    file.open(tmp, std::ios::binary);
    if (!file) throw InputError("--out = " + path + ": cannot write it");
  }
  std::ostream& sink = r.count("out") ? static_cast<std::ostream&>(file) : out;
  try {
    stream_slew_times(
        model, fd_reader(in, source), [&](std::string_view t) { sink.write(t.data(), t.size()); }, name, direct);
  } catch (...) {
    if (in != 0) ::close(in);
    if (!tmp.empty()) file.close(), std::filesystem::remove(tmp);
    throw;
  }
  if (in != 0) ::close(in);
  if (!tmp.empty()) {
    file.close();
    if (!file) throw InputError("--out = " + path + ": cannot write it");
    std::filesystem::rename(tmp, path);
  }
  return 0;
}

}  // namespace

namespace {

// --envelope-s: the envelope at the times given, as a table or JSON.
int envelope_query(const AgilityModel& model, const cxxopts::ParseResult& r, std::ostream& out) {
  const std::vector<double> times = parse_number_list(r["envelope-s"].as<std::string>(), "--envelope-s");
  for (const double t : times)
    if (!(t > 0.0)) throw InputError("--envelope-s = " + shortest(t) + ": every time must be > 0");
  if (!r.count("json")) return print_envelope(model, times, out), 0;
  nlohmann::json j = nlohmann::json::array();
  for (const EnvelopeRow& e : agility_envelope(model, times))
    j.push_back({{"T_s", e.T_s}, {"worst_deg", e.worst_deg}, {"mean_deg", e.mean_deg}, {"best_deg", e.best_deg}});
  return out << j.dump(2) << "\n", 0;
}

// The one slew of --from/--to or --axis/--angle-deg, its T from the model.
SlewAnswer single_slew(const AgilityModel& model, const cxxopts::ParseResult& r) {
  SlewAnswer a;
  if (r.count("from") || r.count("to")) {
    if (!r.count("from") || !r.count("to")) throw InputError("--from and --to: both are needed");
    if (r.count("axis") || r.count("angle-deg"))
      throw InputError("--axis: give --from and --to, or --axis and --angle-deg");
    const Quaternion q1 = parse_quaternion(r["from"].as<std::string>(), "--from");
    const Quaternion q2 = parse_quaternion(r["to"].as<std::string>(), "--to");
    a = body_rotation(q1, q2, "--from/--to");
  } else if (r.count("axis") && r.count("angle-deg")) {
    const Eigen::Vector3d axis = parse_vector3(r["axis"].as<std::string>(), "--axis");
    with_flag("--axis", [&] { validate_axis(axis, "axis"); });
    a.axis = axis.normalized();
    a.angle_deg = parse_number_list(r["angle-deg"].as<std::string>(), "--angle-deg").at(0);
  } else {
    throw InputError("slew-time: give --from Q --to Q, --axis X,Y,Z --angle-deg A, or --batch FILE|-");
  }
  a.T_s = with_flags({{"angle_deg", "--angle-deg"}}, [&] { return model.time_for(a.axis, a.angle_deg); });
  return a;
}

nlohmann::json slew_json(const SlewAnswer& a, AgilityKind kind, const std::optional<DirectSlew>& direct) {
  nlohmann::json j = {{"T_s", a.T_s},
                      {"axis", {a.axis.x(), a.axis.y(), a.axis.z()}},
                      {"angle_deg", a.angle_deg},
                      {"kind", to_string(kind)}};
  if (direct) {
    j["T_direct_s"] = direct->T_s ? nlohmann::json(*direct->T_s) : nlohmann::json();
    j["direct_status"] = direct->status;
  }
  return j;
}

void print_slew(const SlewAnswer& a, AgilityKind kind, const std::optional<DirectSlew>& direct, std::ostream& out) {
  char line[160];
  std::snprintf(line, sizeof line, "T = %.4f s (%s model) for %.4f deg about [%.6f, %.6f, %.6f] (body frame)\n", a.T_s,
                std::string(to_string(kind)).c_str(), a.angle_deg, a.axis.x(), a.axis.y(), a.axis.z());
  out << line;
  if (!direct) return;
  if (direct->T_s)
    std::snprintf(line, sizeof line, "direct T = %.4f s: the model is %+.3f%% off\n", *direct->T_s,
                  100.0 * (a.T_s / *direct->T_s - 1.0));
  else
    std::snprintf(line, sizeof line, "direct computation: %s\n", direct->status.c_str());
  out << line;
}

}  // namespace

int slew_time_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = slew_time_options();
  const auto r = parse_options(options, "cmgatlas slew-time", args);
  if (r.count("help")) return out << options.help(), 0;
  if (!r.count("model")) throw InputError("--model: required (an agility file made by cmgatlas agility)");
  const AgilityModel model = AgilityModel::load(r["model"].as<std::string>());
  if (r.count("envelope-s")) return envelope_query(model, r, out);
  if (r.count("batch")) {
    if (r.count("from") || r.count("to") || r.count("axis") || r.count("angle-deg"))
      throw InputError("--batch: takes its pairs from the file; drop --from, --to, --axis and --angle-deg");
    return batch_slew_times(model, r, out);
  }
  const SlewAnswer a = single_slew(model, r);
  std::optional<DirectSlew> direct;
  if (r.count("check")) direct = direct_slew_time(model.data(), a.axis, a.angle_deg);
  if (r.count("json"))
    out << slew_json(a, model.kind(), direct).dump(2) << "\n";
  else
    print_slew(a, model.kind(), direct, out);
  return 0;
}

}  // namespace cmgatlas::app
