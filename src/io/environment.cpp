#include "io/environment.h"

#include <cstdlib>
#include <utility>

namespace cmgatlas::io {
namespace {

std::optional<std::string> variable(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::optional<std::string>(v) : std::nullopt;
}

Environment& process_environment() {
  static Environment e;
  return e;
}

}  // namespace

Environment read_environment() {
  Environment e;
  e.osmesa_library = variable("CMGATLAS_OSMESA_LIBRARY");
  e.source_date_epoch = variable("SOURCE_DATE_EPOCH");
  e.commit = variable("CMGATLAS_COMMIT");
  e.xdg_cache_home = variable("XDG_CACHE_HOME").value_or("");
  e.home = variable("HOME").value_or("");
  e.fault_stage = variable("CMGATLAS_FAULT_STAGE").value_or("");
  e.perturb_metric = variable("CMGATLAS_PERTURB_METRIC").value_or("");
  e.model_viewer_js = variable("CMGATLAS_MODEL_VIEWER_JS");
  return e;
}

const Environment& environment() { return process_environment(); }

void set_environment(Environment environment) { process_environment() = std::move(environment); }

}  // namespace cmgatlas::io
