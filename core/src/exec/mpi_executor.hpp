#pragma once
// Trials on MPI ranks. Under `mpirun -np K simtune run|bench ...` every rank runs the same
// command line: rank 0 runs the normal Study or bench with an MpiExecutor, which sends each trial
// (factory index, controller set as describe_set JSON, episode seed) to an idle worker rank and
// reads the result back (result_to_json); ranks >= 1 load the same spec or suite, build the same
// trial factories and serve trials until rank 0 shuts them down. Rank 0 also evaluates trials on a
// thread of its own unless SIMTUNE_MPI_ROOT_TRIALS=0, so K ranks give K evaluators.
//
// A worker that dies or stops answering during a trial does not hang the run: workers send a
// heartbeat while they evaluate, rank 0 marks the trial failed (plant_error when the heartbeats
// stop, timeout when the trial exceeds its wall-time budget), stops using that rank and goes on
// with the others (or alone). The trial is not re-queued: a trial that kills its process would
// kill every worker it was handed to. See docs/scaling.md.
//
// Settings (environment of rank 0; all in seconds):
//   SIMTUNE_MPI_TRIAL_BUDGET      wall-time budget per trial (default: 2 x episode.trial_timeout
//                                 + 30 s when the spec sets one, else 900 s)
//   SIMTUNE_MPI_HEARTBEAT_TIMEOUT silence from a busy worker that counts as death (default 15)
//   SIMTUNE_MPI_STARTUP_TIMEOUT   time a worker may take to load the spec (default 300)
//   SIMTUNE_MPI_ROOT_TRIALS       0: rank 0 only dispatches (default 1: it evaluates as well)
//
// This file is compiled only with SIMTUNE_HAVE_MPI (cmake/SimtuneMpi.cmake).
#include <functional>
#include <memory>
#include <string>

#include "exec/executor.hpp"
#include "plugin/registry.hpp"
#include "simtune/export.hpp"
#include "trial/trial_factories.hpp"

namespace simtune::mpi {

// True when this process was started by Open MPI's mpirun (OMPI_COMM_WORLD_SIZE is set). A plain
// `simtune run` never initialises MPI.
SIMTUNE_API bool launched_by_mpirun();

struct SIMTUNE_API Settings {
  double trial_budget = 0;  // 0: derived from the spec's episode.trial_timeout
  double heartbeat_interval = 1.0;
  double heartbeat_timeout = 15.0;
  double startup_timeout = 300.0;
  bool root_runs_trials = true;
  // Reads the SIMTUNE_MPI_* variables; throws InputError naming the variable for a bad value.
  static Settings from_environment();
};

// The MPI lifetime of one simtune process: MPI_Init_thread on construction when launched by
// mpirun (inert otherwise). On rank 0 the destructor shuts the workers down and finalises; if a
// worker was lost (dead or still busy with a timed-out trial) it ends the job with MPI_Abort
// instead, because MPI_Finalize would wait for that rank forever.
// What a worker rank evaluates trials with: a registry and the trial factories built from it.
struct WorkerLoad {
  std::unique_ptr<Registry> registry;
  std::unique_ptr<TrialFactories> factories;
};
// Throws InputError or RuntimeFailure when the input cannot be loaded (rank 0 is told why).
using WorkerLoader = std::function<WorkerLoad()>;

class SIMTUNE_API Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  [[nodiscard]] bool active() const;
  [[nodiscard]] int rank() const;
  [[nodiscard]] int size() const;
  [[nodiscard]] bool is_worker() const { return active() && rank() > 0; }

  // Worker loop (ranks >= 1): `load` builds what rank 0 builds (the command's registry and
  // trial factories, numbered alike: the app layer knows whether that is a run's spec or a
  // bench's suite), then trials are evaluated until shut down. Returns the process exit code.
  int serve(const WorkerLoader& load);

  // Rank 0: makes MpiExecutors that use this session's workers.
  [[nodiscard]] ExecutorFactory executor_factory();

  struct State;

 private:
  std::unique_ptr<State> state_;
};

// The executor factory of the active session on rank 0; empty (local threads) when there is none.
SIMTUNE_API ExecutorFactory executor_factory();

}  // namespace simtune::mpi
