#include <filesystem>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/maps.h"
#include "atlas/runner.h"
#include "errors/input_error.h"

namespace cmgatlas::app {

int merge_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas merge", "Join the outputs of `cmgatlas map --shard K/N` into one map");
  options.add_options()("out", "output folder", cxxopts::value<std::string>())(
      "shards", "shard folders", cxxopts::value<std::vector<std::string>>())("json", "print the summary as JSON")(
      "h,help", "this help");
  options.parse_positional({"shards"});
  const auto r = parse_options(options, "cmgatlas merge", args);
  if (r.count("help")) return out << options.help(), 0;
  if (!r.count("out")) throw InputError("--out: required");
  if (!r.count("shards")) throw InputError("merge: name the shard folders");
  std::vector<std::filesystem::path> dirs;
  for (const std::string& d : r["shards"].as<std::vector<std::string>>()) dirs.push_back(d);
  const atlas::ImportedMap merged = atlas::read_map_folders(dirs, "merge: ");
  const std::filesystem::path dir = r["out"].as<std::string>();
  atlas::OutputFolder folder = with_flag("--out", [&] { return atlas::OutputFolder(dir, "map"); });
  const nlohmann::json summary = write_map_folder(merged.run, folder.dir());
  folder.commit();
  if (r.count("json"))
    out << summary.dump(2) << "\n";
  else {
    print_map_table(merged.run.map, merged.run.optimal ? &*merged.run.optimal : nullptr, out);
    out << "merged " << count_text(static_cast<long long>(merged.shards), "shard") << " into " << dir.string() << "\n";
  }
  return 0;
}

}  // namespace cmgatlas::app
