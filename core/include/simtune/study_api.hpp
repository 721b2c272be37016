#pragma once
// The study API: load and validate a spec, run its study, make a problem of one of its tune
// stages, run one episode of one of its controller sets, list and describe plugins. What the
// `simtune` CLI does, as a small set of classes for programs that drive simtune themselves (the
// Python module, bench programs, plugins that wrap a study).
//
// Every class keeps its state behind a pointer to an implementation, so this header shows no
// yaml-cpp type and nothing of libsimtune's internals (core/src); results come back as plain
// structs or as the JSON the CLI writes (summary.json, `simtune plugins --json`).
//
//   simtune::api::Plugins plugins;                        // discovered as the CLI does
//   auto spec = simtune::api::StudySpec::load("spec.yaml", plugins);   // throws InputError
//   simtune::api::RunRequest request;
//   request.out_dir = "out/spec";
//   const simtune::api::RunResult result = spec.run(request);          // summary.json's content
#include <cstddef>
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

#include "simtune/error.hpp"
#include "simtune/export.hpp"
#include "simtune/optimizer.hpp"
#include "simtune/trace.hpp"

namespace simtune::api {

// Where plugins are looked for: `paths` first (as --plugin-path), then SIMTUNE_PLUGIN_PATH, then
// the plugin folder next to libsimtune itself (<libdir>/simtune/plugins: the build tree's or the
// install prefix's, whichever this libsimtune is part of).
struct PluginSearch {
  std::vector<std::string> paths;
  bool use_environment = true;
  bool allow_unsafe = false;  // accept world-writable or foreign-owned plugin files
};

// The discovered plugins. Copies share one registry; libraries stay loaded while any copy, or
// anything made from it (a StudySpec, a StageProblem), lives.
class SIMTUNE_API Plugins {
 public:
  explicit Plugins(const PluginSearch& search = {});
  ~Plugins();
  Plugins(const Plugins&);
  Plugins& operator=(const Plugins&);

  // What `simtune plugins --json` prints: [{name, kind, version, summary, library}, ...].
  [[nodiscard]] nlohmann::json list() const;
  // What `simtune describe NAME --json` prints; `name` may carry a Problem's parameters
  // ("synthetic:function=levy10"). Throws InputError for an unknown name or bad parameters.
  [[nodiscard]] nlohmann::json describe(const std::string& name) const;
  // The folders searched, in order, with where each came from ({path, origin}).
  [[nodiscard]] nlohmann::json search_dirs() const;
  // Libraries that could not be loaded ({file, reason}).
  [[nodiscard]] nlohmann::json problems() const;

  // An optimiser or a Problem named as a command line names it: "NAME" or
  // "NAME:key=value,key=value" (list values separate their items with ';'). The settings are read
  // with the types the plugin's schema declares, defaults filled and bounds checked as a spec's
  // parameters are. Throws InputError naming `origin`, the key, the value found and what is
  // allowed; also for an unknown name (with the names available) or a plugin of another kind.
  // The object keeps these plugins' libraries loaded while it lives.
  [[nodiscard]] std::shared_ptr<Optimizer> make_optimizer(
      const std::string& argument, const std::string& origin = "optimizer") const;
  [[nodiscard]] std::shared_ptr<Problem> make_problem(const std::string& argument,
                                                      const std::string& origin = "problem") const;

  struct Impl;
  [[nodiscard]] const std::shared_ptr<Impl>& impl() const { return impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

// How to run a study (the options of `simtune run`).
struct RunRequest {
  std::filesystem::path out_dir;      // empty: out/<spec name>
  bool resume = false;                // --resume
  std::size_t jobs = 0;               // --jobs; 0: all cores
  std::optional<std::uint64_t> seed;  // --seed: replaces the spec's seed
  bool write_traces = true;           // traces/*.csv
  bool print_progress = false;        // the CLI's progress lines on stderr
  // Called with every progress line on the thread that called run(), after the trial it reports
  // is journaled.
  std::function<void(const std::string&)> on_progress;
  // Asked after every progress line; true stops the run there: run() throws RunStopped, the
  // journal keeps every trial recorded, and a run with `resume` continues to the same result.
  std::function<bool()> stop_requested;
};

// The run was stopped by RunRequest::stop_requested.
class SIMTUNE_API RunStopped : public RuntimeFailure {
 public:
  explicit RunStopped(const std::string& message);
  ~RunStopped() override;
};

struct RunResult {
  nlohmann::json summary;     // what DIR/summary.json holds
  bool had_failures = false;  // what makes `simtune run` exit with 1
  std::filesystem::path out_dir;
};

// What one evaluation gave: the cost when ok, otherwise the failure's reason and message; the
// objective's metrics; the trial's number in its journal (-1 when not journaled).
struct Evaluation {
  bool ok = false;
  double cost = 0;
  std::string reason;  // "none" when ok
  std::string message;
  std::map<std::string, double> metrics;
  std::int64_t trial = -1;
  double wall_seconds = 0;
};

// A recorded episode: its outcome and its trace (the columns of a traces/*.csv file).
struct EpisodeRecord {
  Evaluation outcome;
  Trace trace;
};

// Where a problem's evaluations go: DIR/journal.sqlite, one trial each, in the records a tune
// stage writes (stage index, stage kind, joint, set, trial, parameters, outcome, metrics), in a
// journal of kind "problem". Empty: not journaled.
struct ProblemOptions {
  std::filesystem::path out_dir;
  bool resume = false;  // continue an existing problem journal (same spec, seed, stage, joint)
  std::optional<std::uint64_t> seed;  // replaces the spec's seed
};

class StageProblem;

// A loaded and validated spec (`simtune check` passed).
class SIMTUNE_API StudySpec {
 public:
  // Loads `file` and validates it against `plugins` as `simtune check` does; throws InputError
  // carrying every problem (file:line:column, key path, what was found and what is allowed).
  static StudySpec load(const std::filesystem::path& file, const Plugins& plugins);
  // The same for a spec given as text, read as if it were `file` (messages name it, and paths
  // inside the spec are relative to its folder; the file need not exist).
  static StudySpec parse(const std::string& text, const std::filesystem::path& file,
                         const Plugins& plugins);
  ~StudySpec();
  StudySpec(const StudySpec&);
  StudySpec& operator=(const StudySpec&);

  [[nodiscard]] const std::string& name() const;
  [[nodiscard]] std::uint64_t seed() const;
  [[nodiscard]] const std::string& hash() const;
  [[nodiscard]] const std::filesystem::path& file() const;
  // The controller sets the spec declares, in order.
  [[nodiscard]] std::vector<std::string> sets() const;
  // The plant's channel (joint) names.
  [[nodiscard]] std::vector<std::string> joints() const;
  // The stages: [{index, stage, joints, from, as, sets, evaluations, candidate, optimizer}].
  [[nodiscard]] nlohmann::json stages() const;

  // Runs the study as `simtune run` does. Throws InputError for bad input found late,
  // RuntimeFailure when the study stops (a calibration without oscillation, a refused resume),
  // RunStopped when stop_requested said so.
  RunResult run(const RunRequest& request) const;

  // The tune stage `stage` (index in the study list; none: the first tune stage) as a problem
  // over `joint` (empty: the stage's first joint; a tune_coupled stage: every joint at once).
  // Built as the run builds the stage: the set the stage starts from (a set the spec declares),
  // calibrated by the calibrate stages before it; the candidate seeded from the controller it
  // replaces; every other joint keeps that set's controller. On a stage with cases, each
  // evaluation runs every case episode and aggregates them by the stage's rule. Throws
  // InputError naming what is wrong (no such stage, not a tune stage, an unknown joint, a
  // stage that starts from a set an earlier stage makes).
  [[nodiscard]] StageProblem problem(std::optional<std::size_t> stage, const std::string& joint,
                                     const ProblemOptions& options = {}) const;

  // One episode of the declared set `set` on the run's episode seed (or `seed`), calibrated
  // first by the spec's calibrate stages that calibrate it when `calibrate` is true.
  [[nodiscard]] EpisodeRecord episode(const std::string& set, std::optional<std::uint64_t> seed,
                                      bool calibrate) const;

  struct Impl;

 private:
  explicit StudySpec(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

// A tune stage as a problem for an outside optimiser: its search space and an evaluate function
// that runs the trial the stage would run at that point.
class SIMTUNE_API StageProblem {
 public:
  ~StageProblem();
  StageProblem(StageProblem&&) noexcept;
  StageProblem& operator=(StageProblem&&) noexcept;

  // The search space in physical units (simtune::Dimension: name, lower, upper, log).
  [[nodiscard]] const std::vector<Dimension>& dimensions() const;
  // The stage's first point: the candidate's own (e.g. ZN-equivalent) values, clamped.
  [[nodiscard]] std::vector<double> initial_point() const;
  [[nodiscard]] std::size_t stage_index() const;
  [[nodiscard]] const std::string& joint() const;           // the group's label ("a", "a+b")
  [[nodiscard]] const std::string& controller_set() const;  // the stage's output set
  // The gains the candidate was seeded with ({} when none).
  [[nodiscard]] nlohmann::json seeded_from() const;
  [[nodiscard]] std::int64_t evaluations() const;  // evaluations so far (journaled ones too)

  // One trial at physical point `x`; journaled when the problem has a journal (on a stage with
  // cases, each case episode too, then the aggregate). A point of the wrong size throws
  // std::invalid_argument; a point the candidate's schema rejects is a failed evaluation
  // (reason "invalid_parameters"), as in a stage.
  Evaluation evaluate(std::span<const double> x);
  // Several points at once on `jobs` threads (0: all cores); the same numbers whatever `jobs`.
  std::vector<Evaluation> evaluate_batch(const std::vector<std::vector<double>>& xs,
                                         std::size_t jobs);

  struct Impl;

 private:
  friend class StudySpec;
  explicit StageProblem(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace simtune::api
