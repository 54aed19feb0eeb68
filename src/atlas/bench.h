#pragma once

// The atlas's benchmarks: the approximate method and the time-optimal solves against the paper's Table 4 and
// same-run baselines, the optimal solves' robustness over random scenarios, and the figures' wall times. Each takes a
// request (validate() names its quantities), returns a result, and gives it as JSON (bench_json) and as text
// (bench_text). bench/bench_support.h is the part's own header.
#include "atlas/bench/approx_bench.h"
#include "atlas/bench/closed_loop_bench.h"
#include "atlas/bench/optimal_bench.h"
#include "atlas/bench/render_bench.h"
#include "atlas/bench/robust_bench.h"
#include "atlas/bench/slew_time_bench.h"
#include "atlas/bench/timemap_figure_bench.h"
