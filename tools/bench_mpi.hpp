#pragma once
// `carrt bench --mpi` (docs/cluster.md): the sweep of bench_runner.hpp spread over
// MPI ranks. Rank 0 is the master: it owns the journal and the outputs (it calls
// run_suite with a JobLoop), hands out one job at a time to every free job slot
// of every rank (its own included) and journals each finished job as its JSON
// arrives. Every rank runs `--jobs` concurrent jobs through oneTBB. The outputs
// are built from the journal in key order, so they do not depend on the number
// of ranks or the order in which jobs finished.
//
//   mpirun -np 4 carrt bench SUITE.json --out out --jobs 8 --mpi
//
// Built without MPI (find_package(MPI) failed), --mpi is an InputError.
#include <string>
#include <vector>

#include "bench_runner.hpp"

namespace CLI {
class App;
}

namespace carrt::bench {

/// The MPI options of `carrt bench`.
struct MpiOptions {
  bool mpi = false;
  /// Job slots of rank 0; -1: --jobs; 0: rank 0 only hands out jobs and journals.
  int master_jobs = -1;
  /// A rank that holds a job this long without answering is declared lost and the
  /// sweep aborts (seconds). -1: 2 x the largest deadline + 60 s; 0: never.
  double timeout_s = -1;
  /// Tests only (hidden option): "exit" or "hang" makes rank 1 _exit(9) or stop
  /// answering when it is handed a job after it sent its first result.
  std::string test_fail;
};

/// Adds --mpi, --mpi-master-jobs, --mpi-timeout (and the hidden test option).
void add_mpi_cli_options(CLI::App& sub, MpiOptions& o);

/// True when this carrt was built with MPI.
bool mpi_built();

/// The number of processes a launcher (mpirun: OMPI_COMM_WORLD_SIZE; PMI:
/// PMI_SIZE; srun: SLURM_STEP_NUM_TASKS) says this one belongs to; 1 when none.
int launcher_world_size();

/// `carrt bench` with or without --mpi. Without it, refuses to run as one of
/// several launched processes (each would run the whole sweep into one --out);
/// with it on a build without MPI, an InputError. Exit codes as run_cli, and 4 for
/// a lost rank (--mpi-timeout). Call once per process (MPI is initialised here).
int run_bench_cli(const CliOptions& o, const MpiOptions& m, const std::vector<Backend>& backends);

}  // namespace carrt::bench
