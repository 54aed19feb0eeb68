#pragma once

// What every command of the CLI uses: its arguments, its messages and its progress. The CLI is a client of the atlas
// layer.
#include "app/arguments.h"
#include "app/flag_messages.h"
#include "app/progress.h"

namespace cmgatlas::app {

using namespace cmgatlas::atlas;

}  // namespace cmgatlas::app
