#pragma once

// The atlas's agility model for planners: computing the model over a scenario's grid and angles, the direct
// computation beside it, the envelope and the eigen-axis ratios; and the model itself, its file and its batch
// (src/agility), which the CLI reaches through this part.
#include "agility/agility_file.h"
#include "agility/agility_model.h"
#include "agility/slew_batch.h"
#include "atlas/agility/agility_compute.h"
