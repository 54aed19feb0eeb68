#include <iomanip>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/stages.h"
#include "config/scenario.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

cxxopts::Options envelope_options() {
  cxxopts::Options options("cmgatlas envelope",
                           "CMG momentum envelope in one direction (Table 1 for the roof; any array of --config's "
                           "[array] by its support function)");
  options.add_options()("dir", "direction X,Y,Z (any non-zero length)", cxxopts::value<std::string>())(
      "config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())("json", "print JSON")(
      "h,help", "this help");
  return options;
}

}  // namespace

int envelope_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = envelope_options();
  const auto r = parse_options(options, "cmgatlas envelope", args);
  if (r.count("help")) return out << options.help(), 0;
  if (!r.count("dir")) throw InputError("--dir: required (X,Y,Z)");
  atlas::EnvelopeRequest q;
  q.dir = parse_vector3(r["dir"].as<std::string>(), "--dir");
  q.scenario = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table2");
  const atlas::EnvelopePoint p = with_flags({{"envelope.dir", "--dir"}}, [&] { return atlas::envelope_point(q); });
  if (r.count("json")) {
    out << p.json.dump(2) << "\n";
  } else {
    out << std::setprecision(10) << "h_env_Nms " << p.h_env_Nms << "\n";
    if (p.type)
      out << "type " << to_string(*p.type) << "\n";
    else
      out << "array " << p.array_kind << "\n";
  }
  return 0;
}

}  // namespace cmgatlas::app
