#pragma once

#include <filesystem>

namespace cmgatlas::atlas {

/// Temporaries that an interrupted run must not leave behind (a report's temporary folder, a cache entry being
/// staged): registered while they exist, removed by the interrupt handler.
void register_temporary(const std::filesystem::path& path);
void unregister_temporary(const std::filesystem::path& path);

/// Installs handlers of SIGINT and SIGTERM (the CLI's main calls it once): on either, every registered temporary is
/// removed and the process exits with status 128 + the signal's number. Child processes (forked stages and solver
/// workers) take the default action again through die_with_parent(). Safe to call more than once.
void install_interrupt_cleanup();

}  // namespace cmgatlas::atlas
