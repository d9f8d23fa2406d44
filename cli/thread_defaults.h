// Thread-pool defaults of the cosim executable.
//
// cosim runs two thread pools: OpenMP (libgomp) for element assembly and
// OpenBLAS's own threads inside the sparse factorisation. Both spin when
// idle: libgomp's workers for about 300,000 pause loops after each parallel
// region (OMP_WAIT_POLICY unset), OpenBLAS's for 2^28 cycles with
// sched_yield after each BLAS call. On 2 cores the idle pool's spinning
// steals the core the busy pool needs, and on a loaded machine a spinning
// barrier waits for a descheduled partner: measured on the 28k-dof block
// with a compiler running beside it, the BFGS run's assembly took 4-8 s with
// the defaults and 1.5 s with GOMP_SPINCOUNT=10000.
//
// Both libraries read their settings from the environment when they are
// loaded, before main() (a setenv in .preinit_array is too late: glibc
// resets environ before main). ApplyThreadDefaults therefore sets short
// spins (GOMP_SPINCOUNT=10000, OPENBLAS_THREAD_TIMEOUT=16, i.e. 2^16 cycles)
// unless the user set OMP_WAIT_POLICY, GOMP_SPINCOUNT or
// OPENBLAS_THREAD_TIMEOUT, and re-executes the program once with them
// (COSIM_THREAD_DEFAULTS=1 marks the second start; set it yourself to keep
// the libraries' defaults). Programs that embed the library can set the
// same variables (README, "Threads").
#pragma once

namespace cosim::cli {

// Call first in main(). Returns only if nothing needed changing or the
// re-exec failed.
void ApplyThreadDefaults(char** argv);

}  // namespace cosim::cli
