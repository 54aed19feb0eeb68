#pragma once

// The atlas's stage runner: stages with declared inputs and outputs, their cache, worker processes, output folders that
// never lose a user's files, interrupts, and the codec of a stage's results.
#include "atlas/runner/finite_json.h"
#include "atlas/runner/interrupt.h"
#include "atlas/runner/output_folder.h"
#include "atlas/runner/result_codec.h"
#include "atlas/runner/stage_cache.h"
#include "atlas/runner/stage_runner.h"
