#pragma once

// The atlas's report: the pipeline of stages that makes the self-contained HTML report, its metrics and its baseline
// comparison. report/report_internal.h is the part's own header.
#include "atlas/report/report_history.h"
#include "atlas/report/report_metrics.h"
#include "atlas/report/report_pipeline.h"
#include "atlas/report/report_run.h"
