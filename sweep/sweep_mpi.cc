// The sweep under an MPI launcher (`mpirun -np N cosim sweep ...`): rank 0 hands out
// the cases that are not done, one at a time, to whichever rank asks (itself included:
// it runs its own case as a child process and answers requests while that runs), so
// that long and short cases balance out; when every case has ended, rank 0 writes the
// summary. Compiled with MPI only when the build found it (COSIM_SWEEP_HAVE_MPI).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include "sweep/sweep_run.h"

#ifdef COSIM_SWEEP_HAVE_MPI
#include <mpi.h>
#endif

namespace cosim::sweep {

bool LaunchedWithSeveralMpiProcesses() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"})
    if (const char* s = std::getenv(v))
      if (std::atoi(s) > 1) return true;
  return false;
}

#ifdef COSIM_SWEEP_HAVE_MPI

bool BuiltWithMpi() { return true; }

namespace {
constexpr int kTagRequest = 1, kTagAssign = 2;
// A request carries the case the rank just finished: {index, exit code, wall time in ms}
// (index -1 on the first request).
}  // namespace

int RunSweepMpi(const SweepSpec& spec, const RunOptions& options_in, int* argc, char*** argv) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) MPI_Init(argc, argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  RunOptions options = options_in;
  options.rank = rank;
  const int n = static_cast<int>(spec.cases.size());
  int status = 0;
  if (rank == 0) {
    std::vector<int> todo;
    std::string error;
    try {
      std::error_code ec;
      std::filesystem::create_directories(options.out_dir, ec);
      for (int i = 0; i < n; ++i) {
        CaseResult r;
        if (!CaseDone(spec, options.out_dir, i, options.retry_failed, &r)) todo.push_back(i);
        else if (!options.quiet)
          std::printf("cosim sweep: %s: done earlier (exit %d), skipped\n", CaseName(i).c_str(), r.exit_code);
      }
    } catch (const std::exception& e) {
      error = e.what();
      todo.clear();
    }
    if (!options.quiet)
      std::printf("cosim sweep: %d cases, %zu to run on %d MPI processes\n", n, todo.size(), size);
    std::fflush(stdout);
    size_t next = 0;
    int workers = size - 1;
    std::unique_ptr<CaseProcess> own;
    auto report = [&](int idx, int code, double wall, int who) {
      if (options.quiet) return;
      std::printf("cosim sweep: %s: exit %d, %.2f s (rank %d)\n", CaseName(idx).c_str(), code, wall, who);
      std::fflush(stdout);
    };
    while (workers > 0 || own || (next < todo.size() && error.empty())) {
      bool any = false;
      if (!own && next < todo.size() && error.empty()) {
        try {
          own = std::make_unique<CaseProcess>(spec, options, todo[next++]);
        } catch (const std::exception& e) {
          error = e.what();
        }
        any = true;
      }
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        long msg[3];
        MPI_Recv(msg, 3, MPI_LONG, st.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (msg[0] >= 0) report(static_cast<int>(msg[0]), static_cast<int>(msg[1]), msg[2] / 1000.0, st.MPI_SOURCE);
        int assign = -1;
        if (next < todo.size() && error.empty()) assign = todo[next++];
        MPI_Send(&assign, 1, MPI_INT, st.MPI_SOURCE, kTagAssign, MPI_COMM_WORLD);
        if (assign < 0) --workers;
        any = true;
      }
      if (own && own->Poll()) {
        report(own->result().index, own->result().exit_code, own->result().wall_s, 0);
        own.reset();
        any = true;
      }
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!error.empty()) {
      std::fprintf(stderr, "cosim sweep: error: %s\n", error.c_str());
      status = 1;
    } else {
      try {
        std::vector<std::string> warnings;
        const MergeReport m = MergeSummary(spec, options.out_dir, &warnings);
        for (const std::string& w : warnings) std::fprintf(stderr, "cosim sweep: warning: %s\n", w.c_str());
        std::printf("cosim sweep: %d cases, %d finished, %d failed, %d missing: %s\n", m.cases, m.finished,
                    m.failed, m.missing, m.path.c_str());
        status = (m.failed || m.missing) ? 3 : 0;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "cosim sweep: error: %s\n", e.what());
        status = 1;
      }
    }
    std::fflush(stdout);
  } else {
    long msg[3] = {-1, 0, 0};
    for (;;) {
      MPI_Send(msg, 3, MPI_LONG, 0, kTagRequest, MPI_COMM_WORLD);
      int assign = -1;
      MPI_Recv(&assign, 1, MPI_INT, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (assign < 0) break;
      int code = 1;
      double wall = 0;
      try {
        CaseProcess p(spec, options, assign);
        p.Wait();
        code = p.result().exit_code;
        wall = p.result().wall_s;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "cosim sweep (rank %d): error: %s: %s\n", rank, CaseName(assign).c_str(), e.what());
      }
      msg[0] = assign;
      msg[1] = code;
      msg[2] = static_cast<long>(wall * 1000);
    }
  }
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  return status;
}

#else

bool BuiltWithMpi() { return false; }

int RunSweepMpi(const SweepSpec&, const RunOptions&, int*, char***) {
  throw SweepError(
      "started by an MPI launcher with several processes, but this cosim was built without MPI: "
      "install libopenmpi-dev (scripts/setup.sh) and rebuild, or run the sweep in one process "
      "(--jobs N for several cases at once)");
}

#endif

}  // namespace cosim::sweep
