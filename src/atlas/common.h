#pragma once

// The atlas's common part, for every other part and the CLI: the paper's published values, number and date text, the
// output conventions (degrees, progress, wall times) and the machine's CPU and memory.
#include "atlas/common/machine.h"
#include "atlas/common/outputs.h"
#include "atlas/common/paper_values.h"
#include "atlas/common/text_format.h"
#include "io/atomic_file.h"
