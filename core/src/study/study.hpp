#pragma once
// Studies: the stages of a spec (calibrate, tune, tune_sequential, compare) run in order, every
// trial journaled, results in DIR/summary.json and DIR/traces/.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "exec/executor.hpp"
#include "plugin/registry.hpp"
#include "spec/spec.hpp"
#include "store/journal.hpp"
#include "study/stages.hpp"
#include "trial/trial.hpp"

namespace simtune {

struct RunOptions {
  std::filesystem::path out_dir;
  bool resume = false;
  std::size_t jobs = 0;  // 0: all cores
  bool progress = true;  // progress line on stderr
  bool write_traces = true;
  // A tune stage with `batch: 1` evaluates at once the asks its optimiser says need no tell
  // (Optimizer::independent_asks: the initial guesses and a space-filling design), which
  // changes no number; false evaluates them one at a time (the tests compare the two).
  bool independent_asks_together = true;
  // A new run into an existing folder that holds anything (results without a journal, files
  // simtune did not write) is refused unless this is set.
  bool force = false;
  ExecutorFactory make_executor;  // empty: local threads
  // Called with every progress line (whether or not `progress` prints it), on the thread that
  // runs the study, after the trial it reports is journaled.
  std::function<void(const std::string&)> on_progress;
  // Asked after every progress line; true stops the run there with api::RunStopped (a
  // RuntimeFailure): what is journaled stays, and `resume` continues to the same result.
  std::function<bool()> stop_requested;
};

// Refuses (RuntimeFailure) a new run or bench into `dir` when it exists and holds anything but a
// journal (which the journal's own check refuses with its message) or simtune's lock file,
// unless `force`: a new run would overwrite results (summary.json, traces) it did not write.
SIMTUNE_API void check_new_run_folder(const std::filesystem::path& dir, bool force,
                                      const char* command);

// The seed of every evaluation episode of a run.
SIMTUNE_API std::uint64_t episode_seed(const Spec& spec);
// The seed of episode `seed_index` of a stage case: by the case's name, so that every candidate
// and every controller set meets the same noise on a case, in whichever stage it runs.
SIMTUNE_API std::uint64_t case_episode_seed(const Spec& spec, const std::string& case_name,
                                            std::int64_t seed_index);
// The seed of member `member` of set `set_name` calibrated by stage `stage_index`.
SIMTUNE_API std::uint64_t calibration_seed(const Spec& spec, std::size_t stage_index,
                                           const std::string& set_name, std::size_t member);
// Calibrates one controller on fresh plants of the factory, its experiments one after another
// (a calibrate stage runs them through its executor, with the same results); throws the first
// failed experiment's message or what the conclusion throws. `episodes`, if given, receives the
// number of experiment episodes run (also when it throws).
SIMTUNE_API Calibration calibrate_controller(const TrialFactory& factory,
                                             const ResolvedController& member, std::uint64_t seed,
                                             std::int64_t* episodes = nullptr);

// One joint group of a tune stage as the study evaluates it: the candidate's parameters seeded
// from the controller it replaces (its seeded_by parameters from that controller's linear gains),
// the search space with the candidate's own values as the first guess. A tune_coupled stage's
// candidate is one such candidate per joint (`parts`, in the stage's order); its space is theirs
// concatenated, dimensions named "<joint>.<parameter>", and `seeded` maps each joint to its gains.
struct TuningCandidate {
  std::string label;  // "shoulder_lift", or joints joined by '+'
  std::vector<std::string> joints;
  std::vector<std::size_t> channels;
  Parameters base_params;
  nlohmann::json seeded;  // the gains seeded, {} when none
  std::vector<Dimension> dims;
  SearchSpace space;
  std::vector<TuningCandidate> parts;  // tune_coupled: one per joint; empty otherwise
};
SIMTUNE_API TuningCandidate prepare_candidate(const TrialFactory& factory,
                                              const TuneStageSpec& tune, const ResolvedSet& current,
                                              const std::vector<std::string>& group);
// The candidate controller at a physical point of its space. With `invalid`, values its schema
// rejects are listed there ("name: why; ").
SIMTUNE_API ResolvedController candidate_controller(const TuningCandidate& candidate,
                                                    const TuneStageSpec& tune,
                                                    std::span<const double> physical,
                                                    std::string* invalid);
// The controllers a candidate places at a physical point: the candidate itself, or for a
// tune_coupled candidate one per joint, each given its own slice of the point.
SIMTUNE_API std::vector<ResolvedController> candidate_controllers(const TuningCandidate& candidate,
                                                                  const TuneStageSpec& tune,
                                                                  std::span<const double> physical,
                                                                  std::string* invalid);
// Check time: builds the stage's optimizer and begins it on a space of the stage's dimensions
// (a tune_coupled stage's: every search parameter once per joint) and budget, so that an
// optimizer that cannot search that space (a Sobol' design beyond its dimensions, an initial
// design above the budget) is an error with the optimizer's line before anything runs.
SIMTUNE_API void check_optimizer_fits(const Registry& registry, const ValidatedSpec& spec,
                                      std::size_t stage_index, std::vector<Diagnostic>& problems);

class SIMTUNE_API Study {
 public:
  Study(const ValidatedSpec& spec, const Registry& registry, RunOptions options);
  ~Study();
  // Runs every stage; returns the summary (also written to DIR/summary.json). Throws InputError
  // for bad input discovered late (e.g. an unknown joint) and RuntimeFailure for failures that
  // stop the study (e.g. calibration found no oscillation).
  RunSummary run();
  // True when something failed (a compare set failed, a tuning stage found no feasible point).
  [[nodiscard]] bool had_failures() const { return state_.had_failures; }

 private:
  void open_run_directory();
  RunSummary run_stages();
  void discard_if_nothing_recorded() noexcept;
  [[nodiscard]] RunSummary summary_header() const;
  [[nodiscard]] SetsSummary sets_summary() const;
  StageResult run_stage(std::size_t index);

  const ValidatedSpec& spec_;
  const Registry& registry_;
  RunOptions options_;
  TrialFactories factories_;
  const TrialFactory& factory_;             // factories_.front(): the spec's own plant
  bool created_out_dir_ = false;            // this run made DIR (so it may remove it again)
  std::size_t summary_stages_on_disk_ = 0;  // --resume: stages of the summary.json found
  std::unique_ptr<RunFolderLock> lock_;     // held while the run writes; released after the journal
  std::unique_ptr<Journal> journal_;
  std::unique_ptr<TrialExecutor> executor_;
  StudyState state_;
};

}  // namespace simtune
