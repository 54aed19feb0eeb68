#pragma once

#include <optional>
#include <string>

namespace cmgatlas::io {

/// Every environment variable that changes what cmgatlas does (docs/architecture.md#the-environment lists them).
/// read_environment() is the one place cmgatlas calls getenv: the CLI reads them once at start, passes the test hooks
/// to the report as options (ReportHooks) and sets the rest as the process's environment (set_environment) for the
/// libraries that need a platform setting (the OSMesa library, the PDFs' date, the default cache folder).
struct Environment {
  // Platform and reproducibility.
  std::optional<std::string> osmesa_library;     ///< CMGATLAS_OSMESA_LIBRARY: the OSMesa shared library to load
  std::optional<std::string> source_date_epoch;  ///< SOURCE_DATE_EPOCH: [s since 1970] the report's and PDFs' date
  std::optional<std::string> commit;             ///< CMGATLAS_COMMIT: the commit a run history records
  std::string xdg_cache_home;                    ///< XDG_CACHE_HOME: the default cache folder's parent, when absolute
  std::string home;                              ///< HOME: else ~/.cache
  // Test hooks (tests/app): faults and regressions injected into a report run.
  std::string fault_stage;                     ///< CMGATLAS_FAULT_STAGE: the report stage that crashes as a fault would
  std::string perturb_metric;                  ///< CMGATLAS_PERTURB_METRIC: NAME*FACTOR, a metric of the run multiplied
  std::optional<std::string> model_viewer_js;  ///< CMGATLAS_MODEL_VIEWER_JS: the model-viewer script to embed
};

/// The process's environment variables, read now.
Environment read_environment();

/// The environment the libraries use: empty (every default) until set_environment; the CLI sets it at start.
const Environment& environment();
void set_environment(Environment environment);

}  // namespace cmgatlas::io
