// Thread-pool defaults of the cosim executable (see cli/thread_defaults.h).
#include "cli/thread_defaults.h"

#include <unistd.h>

#include <cstdlib>

namespace cosim::cli {

void ApplyThreadDefaults(char** argv) {
  if (std::getenv("COSIM_THREAD_DEFAULTS")) return;  // already applied (or turned off)
  bool changed = false;
  if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT")) {
    setenv("GOMP_SPINCOUNT", "10000", 0);
    changed = true;
  }
  if (!std::getenv("OPENBLAS_THREAD_TIMEOUT") && !std::getenv("GOTO_THREAD_TIMEOUT")) {
    setenv("OPENBLAS_THREAD_TIMEOUT", "16", 0);
    changed = true;
  }
  setenv("COSIM_THREAD_DEFAULTS", "1", 1);
  // The libraries have read the environment already: start again with it.
  // If the exec fails, carry on with the libraries' own defaults.
  if (changed) execv("/proc/self/exe", argv);
}

}  // namespace cosim::cli
