#include <malloc.h>

#include <iostream>

#include <cxxopts.hpp>

#include "app/commands.h"
#include "atlas/runner.h"
#include "errors/input_error.h"
#include "io/environment.h"

namespace {

// The optimal solves (IPOPT with MUMPS) allocate and free large arrays at every iteration. With glibc's defaults the
// large ones are mapped and unmapped, or the heap trimmed, and their pages fault in again: 25-26 s of the paper
// preset's 233 s of CPU time were the kernel's. Keeping freed memory for reuse (2026-12-21, 2 cores, runs in turn):
// the preset took 99.0 s with this, and 123.7 s and 112.0 s without; kernel time 16 s; peak memory 201 MB against
// 194 MB; the same data.
void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // the largest glibc accepts [bytes]
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory();
  // The one reading of the environment (io/environment.h): the libraries take it from here.
  cmgatlas::io::set_environment(cmgatlas::io::read_environment());
  // SIGINT, SIGTERM: the temporaries of the run removed, exit 128 + the signal.
  cmgatlas::atlas::install_interrupt_cleanup();
  try {
    return cmgatlas::app::run(argc, argv, std::cout);
  } catch (const cmgatlas::InputError& e) {
    std::cerr << "cmgatlas: " << e.what() << "\n";
    return 2;
  } catch (const cxxopts::exceptions::exception& e) {
    std::cerr << "cmgatlas: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cmgatlas: error: " << e.what() << "\n";
    return 1;
  }
}
