// The study API (simtune/study_api.hpp) on the core's internals: the spec loader, the registry,
// Study, the trial factory, the journal and the tune stage's candidate functions.
#include "simtune/study_api.hpp"

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <cmath>
#include <stdexcept>

#include "api/plugin_json.hpp"
#include "exec/executor.hpp"
#include "exec/parallel.hpp"
#include "params/params_json.hpp"
#include "plugin/plugin_argument.hpp"
#include "spec/spec.hpp"
#include "store/journal.hpp"
#include "store/summary.hpp"
#include "study/stages.hpp"
#include "study/study.hpp"
#include "trial/trial_record.hpp"

namespace simtune::api {

namespace fs = std::filesystem;

RunStopped::RunStopped(const std::string& message) : RuntimeFailure(message) {}
RunStopped::~RunStopped() = default;

// ---------------------------------------------------------------------------------------------
// Plugins

struct Plugins::Impl {
  std::unique_ptr<Registry> registry;
};

namespace {
// <libdir>/simtune/plugins for the libsimtune this code is part of: the build tree's plugin
// folder in a build, the install prefix's when installed.
fs::path plugin_dir_beside_library() {
  const fs::path lib = boost::dll::this_line_location().string();
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(lib.parent_path(), ec);
  return (ec ? lib.parent_path() : dir) / "simtune" / "plugins";
}
}  // namespace

Plugins::Plugins(const PluginSearch& search) : impl_(std::make_shared<Impl>()) {
  RegistryOptions options;
  options.plugin_paths = search.paths;
  options.use_environment = search.use_environment;
  options.allow_unsafe = search.allow_unsafe;
  options.own_plugin_dir = plugin_dir_beside_library().string();
  impl_->registry = std::make_unique<Registry>(options);
  impl_->registry->discover();
}
Plugins::~Plugins() = default;
Plugins::Plugins(const Plugins&) = default;
Plugins& Plugins::operator=(const Plugins&) = default;

nlohmann::json Plugins::list() const { return plugins_json(*impl_->registry); }

nlohmann::json Plugins::describe(const std::string& name) const {
  return describe_json(*impl_->registry, name);
}

nlohmann::json Plugins::search_dirs() const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& d : impl_->registry->search_dirs())
    out.push_back({{"path", d.path.string()}, {"origin", d.origin}});
  return out;
}

nlohmann::json Plugins::problems() const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : impl_->registry->problems())
    out.push_back({{"file", p.file}, {"reason", p.reason}});
  return out;
}

namespace {
// A plugin object shared with its registry: the deleter (inside the plugin's library) runs while
// the registry, and so the library, is still alive.
template <class Kind>
std::shared_ptr<Kind> make_shared_plugin(const std::shared_ptr<Plugins::Impl>& plugins,
                                         const std::string& argument, const std::string& origin) {
  const PluginArgument arg = parse_plugin_argument(argument, origin);
  const Registry& registry = *plugins->registry;
  const PluginRecord* record = nullptr;
  try {
    record = &registry.find(plugin_detail::kind_of<Kind>(), arg.plugin);
  } catch (const PluginLoadError& e) {
    throw InputError({{{}, origin, e.what()}});
  }
  const Parameters params = parameters_from_settings(record->schema, arg.settings, origin);
  try {
    Instance<Kind> object = registry.create<Kind>(*record, params);
    Kind* raw = object.get();
    return std::shared_ptr<Kind>(
        raw, [plugins, owned = std::make_shared<Instance<Kind>>(std::move(object))](Kind*) mutable {
          owned->reset();
        });
  } catch (const ParameterError& e) {
    throw InputError({{{}, origin + "." + e.key(), "'" + argument + "': " + e.what()}});
  }
}
}  // namespace

std::shared_ptr<Optimizer> Plugins::make_optimizer(const std::string& argument,
                                                   const std::string& origin) const {
  return make_shared_plugin<Optimizer>(impl_, argument, origin);
}

std::shared_ptr<Problem> Plugins::make_problem(const std::string& argument,
                                               const std::string& origin) const {
  return make_shared_plugin<Problem>(impl_, argument, origin);
}

// ---------------------------------------------------------------------------------------------
// StudySpec

struct StudySpec::Impl {
  std::shared_ptr<Plugins::Impl> plugins;
  ValidatedSpec spec;
  [[nodiscard]] const Registry& registry() const { return *plugins->registry; }
};

namespace {

// What `simtune check` checks after loading: every component against its schema, then what the
// study finds when it is built (the plant's joints, each set's controllers, the optimisers).
ValidatedSpec checked_spec(Spec spec, const Registry& registry) {
  ValidatedSpec validated = validate_spec(std::move(spec), registry);
  RunOptions options;
  options.jobs = 1;
  Study study(validated, registry, options);
  return validated;
}

const ControllerSetSpec* declared_set(const Spec& spec, const std::string& name) {
  for (const auto& set : spec.controllers)
    if (set.name == name) return &set;
  return nullptr;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The declared set `name`, calibrated by the calibrate stages before `before` that calibrate it,
// with the seeds and experiments `simtune run` uses.
ResolvedSet calibrated_set(const Spec& spec, const TrialFactory& factory, const std::string& name,
                           std::size_t before) {
  const ControllerSetSpec* declared = declared_set(spec, name);
  ResolvedSet set = factory.resolve(*declared);
  for (std::size_t i = 0; i < before && i < spec.study.size(); ++i) {
    const auto* calibrate = std::any_cast<CalibrateStageSpec>(&spec.study[i].body);
    if (!calibrate ||
        std::find(calibrate->sets.begin(), calibrate->sets.end(), name) == calibrate->sets.end())
      continue;
    for (std::size_t m = 0; m < set.members.size(); ++m) {
      ResolvedController& member = set.members[m];
      auto controller = factory.registry().create<Controller>(*member.record, member.params);
      controller->bind(factory.plant_info(), member.channels);
      if (!wants_calibration(*controller)) continue;
      const Calibration cal =
          calibrate_controller(factory, member, calibration_seed(spec, i, name, m));
      member.params = parameters_from_json(to_json(cal.parameters), member.record->schema,
                                           "calibration of " + name);
      member.calibration = cal.report;
    }
  }
  return set;
}

Evaluation evaluation_of(const TrialRecord& r) {
  Evaluation e;
  e.ok = r.ok;
  e.cost = r.cost;
  e.reason = to_string(r.reason);
  e.message = r.message;
  e.trial = r.trial;
  e.wall_seconds = r.wall_seconds;
  for (const auto& [k, v] : r.metrics.items())
    if (v.is_number()) e.metrics[k] = v.get<double>();
  return e;
}

}  // namespace

StudySpec::StudySpec(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
StudySpec::~StudySpec() = default;
StudySpec::StudySpec(const StudySpec&) = default;
StudySpec& StudySpec::operator=(const StudySpec&) = default;

StudySpec StudySpec::load(const fs::path& file, const Plugins& plugins) {
  return StudySpec(std::make_shared<Impl>(
      Impl{plugins.impl(), checked_spec(load_spec(file), *plugins.impl()->registry)}));
}

StudySpec StudySpec::parse(const std::string& text, const fs::path& file, const Plugins& plugins) {
  return StudySpec(std::make_shared<Impl>(
      Impl{plugins.impl(), checked_spec(load_spec_text(text, file), *plugins.impl()->registry)}));
}

const std::string& StudySpec::name() const { return impl_->spec->name; }
std::uint64_t StudySpec::seed() const { return impl_->spec->seed; }
const std::string& StudySpec::hash() const { return impl_->spec->hash; }
const fs::path& StudySpec::file() const { return impl_->spec->file; }

std::vector<std::string> StudySpec::sets() const {
  std::vector<std::string> out;
  for (const auto& s : impl_->spec->controllers) out.push_back(s.name);
  return out;
}

std::vector<std::string> StudySpec::joints() const {
  const TrialFactory factory(impl_->spec, impl_->registry());
  std::vector<std::string> out;
  for (const auto& c : factory.plant_info().channels) out.push_back(c.name);
  return out;
}

nlohmann::json StudySpec::stages() const {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < impl_->spec->study.size(); ++i) {
    const StageSpec& st = impl_->spec->study[i];
    nlohmann::json j = {{"index", i}, {"stage", st.kind_name()}};
    if (const auto* tune = std::any_cast<TuneStageSpec>(&st.body)) {
      j["from"] = tune->from;
      j["as"] = tune->output;
      j["joints"] = tune->joints;
      j["candidate"] = tune->candidate.plugin;
      j["optimizer"] = tune->optimizer.plugin;
      j["evaluations"] = tune->evaluations;
      j["batch"] = tune->batch;
      nlohmann::json search = nlohmann::json::array();
      for (const auto& p : tune->search)
        search.push_back(
            {{"name", p.name}, {"lower", p.lower}, {"upper", p.upper}, {"log", p.log}});
      j["search"] = search;
    } else if (const auto* calibrate = std::any_cast<CalibrateStageSpec>(&st.body)) {
      j["sets"] = calibrate->sets;
    } else if (const auto* compare = std::any_cast<CompareStageSpec>(&st.body)) {
      j["sets"] = compare->sets;
    }
    std::vector<std::string> cases;
    for (const auto& c : st.cases) cases.push_back(c.name);
    j["cases"] = cases;
    out.push_back(j);
  }
  return out;
}

RunResult StudySpec::run(const RunRequest& request) const {
  // Study and its factories keep references: this copy outlives them.
  ValidatedSpec spec = impl_->spec;
  // As `simtune run --seed`: every seed of the run derives from this one.
  if (request.seed) spec.reseed(*request.seed);
  RunOptions options;
  options.out_dir = request.out_dir.empty() ? fs::path("out") / spec->name : request.out_dir;
  options.resume = request.resume;
  options.jobs = request.jobs;
  options.progress = request.print_progress;
  options.write_traces = request.write_traces;
  options.on_progress = request.on_progress;
  options.stop_requested = request.stop_requested;
  Study study(spec, impl_->registry(), options);
  RunResult result;
  result.summary = nlohmann::json(study.run());
  result.had_failures = study.had_failures();
  result.out_dir = options.out_dir;
  return result;
}

EpisodeRecord StudySpec::episode(const std::string& set, std::optional<std::uint64_t> seed,
                                 bool calibrate) const {
  const ValidatedSpec& spec = impl_->spec;
  if (!declared_set(spec, set))
    throw InputError(
        {{{spec->file.string(), 0, 0},
          "controllers",
          "no controller set named '" + set + "'; the spec declares: " + joined(this->sets())}});
  const TrialFactory factory(spec, impl_->registry());
  const ResolvedSet resolved =
      calibrated_set(spec, factory, set, calibrate ? spec->study.size() : 0);
  EpisodeRecord out;
  const TrialResult res = factory.evaluate(resolved, seed.value_or(episode_seed(spec)), &out.trace);
  TrialRecord r;
  r.trial = -1;
  fill_result(r, res);
  out.outcome = evaluation_of(r);
  return out;
}

// ---------------------------------------------------------------------------------------------
// StageProblem

struct StageProblem::Impl {
  Impl(std::shared_ptr<StudySpec::Impl> owner_in, ValidatedSpec spec_in)
      : owner(std::move(owner_in)), spec(std::move(spec_in)) {}

  std::shared_ptr<StudySpec::Impl> owner;           // keeps the registry loaded
  ValidatedSpec spec;                               // the spec, with the problem's seed
  std::unique_ptr<TrialFactories> trial_factories;  // numbered as a run numbers them
  const TrialFactory* factory = nullptr;            // the spec's own plant
  std::vector<const TrialFactory*> factories;
  std::vector<CaseEpisode> episodes;  // the stage's case episodes; empty: the spec's plant alone
  std::size_t stage_index = 0;
  ResolvedSet start;
  TuningCandidate candidate;
  std::vector<Dimension> dims;
  std::unique_ptr<RunFolderLock> lock;
  std::unique_ptr<Journal> journal;
  std::int64_t next_trial = 0;

  [[nodiscard]] const StageSpec& stage() const { return spec->study[stage_index]; }
  [[nodiscard]] const TuneStageSpec& tune() const { return stage().as<TuneStageSpec>(); }

  // The record a tune stage writes for trial `trial` at `x`, before its result.
  [[nodiscard]] TrialRecord record_head(std::int64_t trial, std::span<const double> x) const {
    TrialRecord r;
    r.stage_index = static_cast<std::int64_t>(stage_index);
    r.stage = stage().kind_name();
    r.trial = trial;
    r.joint = candidate.label;
    r.controller_set = tune().output;
    r.parameters = nlohmann::json::object();
    for (std::size_t d = 0; d < candidate.dims.size(); ++d)
      r.parameters[candidate.dims[d].name] = x[d];
    return r;
  }

  void check_size(std::span<const double> x) const {
    if (x.size() != candidate.dims.size())
      throw std::invalid_argument("a point of " + candidate.label + "'s problem has " +
                                  std::to_string(candidate.dims.size()) + " coordinates (" +
                                  [&] {
                                    std::string names;
                                    for (const auto& d : candidate.dims)
                                      names += (names.empty() ? "" : ", ") + d.name;
                                    return names;
                                  }() +
                                  "), got " + std::to_string(x.size()));
  }

  // The trial's task at `x`, or a failed record when the candidate's schema rejects `x`.
  std::optional<TrialRecord> invalid_or_task(std::span<const double> x, std::int64_t trial,
                                             TrialTask& task) const {
    std::string invalid;
    const std::vector<ResolvedController> placed =
        candidate_controllers(candidate, tune(), x, &invalid);
    if (!invalid.empty())
      return record_of(record_head(trial, x),
                       TrialResult::failed(FailureReason::kInvalidParameters, invalid));
    task.set = start;
    for (const ResolvedController& rc : placed) task.set.members.push_back(rc);
    task.seed = episode_seed(spec);
    if (tune().objective_on_tuned_joints) task.objective_joints = candidate.joints;
    return std::nullopt;
  }

  Evaluation finish(const TrialRecord& r) {
    Evaluation e = evaluation_of(r);
    if (journal)
      journal->record(r);
    else
      e.trial = -1;
    return e;
  }

  // The trials at `xs`, numbered from next_trial, their episodes on `jobs` threads: on a stage
  // with cases one episode per case and seed, journaled each (as the stage journals them) and
  // aggregated by the stage's rule into the candidate's record.
  std::vector<Evaluation> evaluate_points(const std::vector<std::vector<double>>& xs,
                                          std::size_t jobs) {
    for (const auto& x : xs) check_size(x);
    const std::size_t per_point = std::max<std::size_t>(1, episodes.size());
    std::vector<std::optional<TrialRecord>> failed(xs.size());
    std::vector<TrialTask> tasks;
    std::vector<std::size_t> first_task(xs.size(), 0);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      TrialTask base;
      failed[i] = invalid_or_task(xs[i], next_trial + static_cast<std::int64_t>(i), base);
      if (failed[i]) continue;
      first_task[i] = tasks.size();
      for (std::size_t e = 0; e < per_point; ++e) {
        TrialTask& task = tasks.emplace_back(base);
        if (episodes.empty()) continue;
        const CaseEpisode& ce = episodes[e];
        task.factory = ce.factory;
        task.seed = case_episode_seed(spec, stage().cases[ce.case_index].name, ce.seed_index);
      }
    }
    LocalExecutor executor(factories, jobs == 0 ? default_jobs() : jobs);
    executor.evaluate(tasks);
    std::vector<Evaluation> out;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const std::int64_t trial = next_trial + static_cast<std::int64_t>(i);
      if (failed[i]) {
        out.push_back(finish(*failed[i]));
        continue;
      }
      if (episodes.empty()) {
        out.push_back(finish(record_of(record_head(trial, xs[i]), tasks[first_task[i]].result)));
        continue;
      }
      std::vector<CaseResult> per_case;
      for (std::size_t e = 0; e < episodes.size(); ++e) {
        per_case.push_back({episodes[e].label, tasks[first_task[i] + e].result});
        TrialRecord r = record_of(record_head(trial, xs[i]), per_case.back().result);
        r.case_name = episodes[e].label;
        if (journal) journal->record(r);
      }
      out.push_back(finish(record_of(record_head(trial, xs[i]),
                                     aggregate_case_results(aggregation_of(tune()), per_case))));
    }
    next_trial += static_cast<std::int64_t>(xs.size());
    return out;
  }
};

StageProblem::StageProblem(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StageProblem::~StageProblem() = default;
StageProblem::StageProblem(StageProblem&&) noexcept = default;
StageProblem& StageProblem::operator=(StageProblem&&) noexcept = default;

StageProblem StudySpec::problem(std::optional<std::size_t> stage_index, const std::string& joint,
                                const ProblemOptions& options) const {
  auto p = std::make_unique<StageProblem::Impl>(impl_, impl_->spec);
  if (options.seed) p->spec.reseed(*options.seed);
  const Spec& spec = *p->spec;
  const SourceMark at_file{spec.file.string(), 0, 0};
  // The stage.
  std::optional<std::size_t> found;
  if (stage_index) {
    if (*stage_index >= spec.study.size())
      throw InputError({{at_file, "study",
                         "the spec has " + std::to_string(spec.study.size()) +
                             " stages; there is no study[" + std::to_string(*stage_index) + "]"}});
    found = stage_index;
  } else {
    for (std::size_t i = 0; i < spec.study.size() && !found; ++i)
      if (spec.study[i].is<TuneStageSpec>()) found = i;
    if (!found) throw InputError({{at_file, "study", "the spec has no tune stage"}});
  }
  const StageSpec& stage = spec.study[*found];
  if (!stage.is<TuneStageSpec>())
    throw InputError({{stage.mark, stage.key_path,
                       "a problem is made of a tune, tune_sequential or tune_coupled stage; " +
                           stage.key_path + " is a " + stage.kind_name() + " stage"}});
  const TuneStageSpec& tune = stage.as<TuneStageSpec>();
  if (!declared_set(spec, tune.from))
    throw InputError({{stage.mark, stage.key_path + ".from",
                       "the stage starts from '" + tune.from +
                           "', a set made by an earlier stage; a problem starts from a set the "
                           "spec declares (" +
                           joined(this->sets()) + ")"}});
  std::vector<std::string> group;
  if (tune.mode == TuneMode::kCoupled) {
    if (!joint.empty())
      throw InputError({{stage.mark, stage.key_path + ".joints",
                         "a tune_coupled stage searches all its joints at once (" +
                             joined(tune.joints) + "); give no joint"}});
    group = tune.joints;
  } else {
    const std::string j = joint.empty() ? tune.joints.front() : joint;
    if (std::find(tune.joints.begin(), tune.joints.end(), j) == tune.joints.end())
      throw InputError({{stage.mark, stage.key_path + ".joints",
                         "'" + j + "' is not tuned by " + stage.key_path + "; it tunes " +
                             joined(tune.joints)}});
    group = {j};
  }
  p->stage_index = *found;
  p->trial_factories = std::make_unique<TrialFactories>(p->spec, impl_->registry());
  p->factory = &p->trial_factories->front();
  p->factories = p->trial_factories->pointers();
  p->episodes = case_episodes(stage, p->trial_factories->first_case(*found));
  p->start = calibrated_set(spec, *p->factory, tune.from, *found);
  p->start.name = tune.output;
  p->candidate = prepare_candidate(*p->factory, tune, p->start, group);
  p->dims = p->candidate.dims;

  if (!options.out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(options.out_dir, ec);
    if (ec) throw RuntimeFailure("cannot create " + options.out_dir.string() + ": " + ec.message());
    p->lock = std::make_unique<RunFolderLock>(options.out_dir);
    std::vector<InputComponent> components;
    const auto add = [&](const ComponentSpec& c) {
      components.push_back({c.key_path, c.record, &c.params});
    };
    add(spec.plant);
    add(spec.objective);
    for (std::size_t f = 1; f < p->factories.size(); ++f) add(p->factories[f]->spec().plant);
    add(tune.candidate);
    for (const auto& e : declared_set(spec, tune.from)->entries) add(e.component);
    const nlohmann::json inputs = input_fingerprints(components);
    const fs::path file = options.out_dir / "journal.sqlite";
    p->journal = std::make_unique<Journal>(
        options.resume ? Journal::resume(file, spec.hash, spec.seed, "problem", inputs)
                       : Journal::create(file, spec.hash, spec.seed, "problem", inputs));
    p->next_trial = p->journal->count();
  }
  return StageProblem(std::move(p));
}

const std::vector<Dimension>& StageProblem::dimensions() const { return impl_->dims; }
std::vector<double> StageProblem::initial_point() const {
  const SearchSpace& space = impl_->candidate.space;
  return space.to_physical(space.initial_guesses.front());
}
std::size_t StageProblem::stage_index() const { return impl_->stage_index; }
const std::string& StageProblem::joint() const { return impl_->candidate.label; }
const std::string& StageProblem::controller_set() const { return impl_->tune().output; }
nlohmann::json StageProblem::seeded_from() const { return impl_->candidate.seeded; }
std::int64_t StageProblem::evaluations() const { return impl_->next_trial; }

Evaluation StageProblem::evaluate(std::span<const double> x) {
  return impl_->evaluate_points({std::vector<double>(x.begin(), x.end())}, 1).front();
}

std::vector<Evaluation> StageProblem::evaluate_batch(const std::vector<std::vector<double>>& xs,
                                                     std::size_t jobs) {
  return impl_->evaluate_points(xs, jobs);
}

}  // namespace simtune::api
