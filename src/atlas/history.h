#pragma once

// The atlas's run history: every report's metrics in one SQLite database, for trends and baselines.
#include "atlas/history/run_history.h"
