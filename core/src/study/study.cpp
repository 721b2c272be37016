#include "study/study.hpp"

#include <algorithm>
#include <fstream>

#include "exec/executor.hpp"
#include "exec/parallel.hpp"
#include "params/params_json.hpp"
#include "simtune/version.hpp"
#include "spec/stage_kind.hpp"
#include "store/summary.hpp"
#include "trial/set_json.hpp"

namespace simtune {

namespace fs = std::filesystem;

Study::Study(const ValidatedSpec& spec, const Registry& registry, RunOptions options)
    : spec_(spec),
      registry_(registry),
      options_(std::move(options)),
      factories_(spec, registry),
      factory_(factories_.front()) {
  if (options_.jobs == 0) options_.jobs = default_jobs();
  std::vector<Diagnostic> problems;
  for (const auto& s : spec_->controllers) {
    try {
      state_.put(factory_.resolve(s));
    } catch (const InputError& e) {
      for (const auto& d : e.diagnostics()) problems.push_back(d);
    }
  }
  for (std::size_t i = 0; i < spec_->study.size(); ++i)
    if (const auto check = spec_->study[i].kind->check)
      check({spec_, registry_, factory_, i}, problems);
  if (!problems.empty()) throw InputError(std::move(problems));
}

Study::~Study() = default;

namespace {
// How many stages the summary.json in `dir` holds (0 when there is none or it is unreadable).
std::size_t stages_in_summary(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return 0;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object() || !j.contains("stages") || !j["stages"].is_array()) return 0;
  return j["stages"].size();
}
}  // namespace

void check_new_run_folder(const fs::path& dir, bool force, const char* command) {
  std::error_code ec;
  if (force || !fs::is_directory(dir, ec)) return;
  if (fs::exists(dir / "journal.sqlite", ec)) return;  // Journal::create says what to do
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name != ".simtune.lock") found.push_back(name);
  }
  if (ec) throw RuntimeFailure("cannot read " + dir.string() + ": " + ec.message());
  if (found.empty()) return;
  std::sort(found.begin(), found.end());
  std::string listed;
  for (std::size_t i = 0; i < found.size() && i < 4; ++i)
    listed += (listed.empty() ? "" : ", ") + found[i];
  if (found.size() > 4) listed += ", ... (" + std::to_string(found.size()) + " entries)";
  throw RuntimeFailure(dir.string() + " already holds files (" + listed +
                       ") but no journal.sqlite: it is not a folder a simtune " + command +
                       " is writing, and a new " + command +
                       " would overwrite what is there. Choose another --out, empty the "
                       "folder, or pass --force to write into it anyway");
}

// DIR, its journal (new, or resumed) and traces/ folder, and the executor.
void Study::open_run_directory() {
  std::error_code ec;
  if (!options_.resume) check_new_run_folder(options_.out_dir, options_.force, "run");
  created_out_dir_ = fs::create_directories(options_.out_dir, ec);
  if (ec) throw RuntimeFailure("cannot create " + options_.out_dir.string() + ": " + ec.message());
  lock_ = std::make_unique<RunFolderLock>(options_.out_dir);
  const fs::path journal_file = options_.out_dir / "journal.sqlite";
  std::vector<InputComponent> components;
  const auto add = [&](const ComponentSpec& c) {
    components.push_back({c.key_path, c.record, &c.params});
  };
  add(spec_->plant);
  add(spec_->objective);
  for (std::size_t f = 1; f < factories_.size(); ++f) add(factories_[f].spec().plant);
  for (const auto& set : spec_->controllers)
    for (const auto& e : set.entries) add(e.component);
  for (const auto& st : spec_->study)
    if (st.kind->components)
      for (const ComponentSpec* c : st.kind->components(st)) add(*c);
  nlohmann::json inputs = input_fingerprints(components);
  for (const auto& st : spec_->study)
    for (const auto& [file, hash] : st.case_files)
      inputs[st.key_path + ".cases " + file] = {{"file", file}, {"hash", hash}};
  journal_ = std::make_unique<Journal>(
      options_.resume ? Journal::resume(journal_file, spec_->hash, spec_->seed, "run", inputs)
                      : Journal::create(journal_file, spec_->hash, spec_->seed, "run", inputs));
  if (options_.resume) summary_stages_on_disk_ = stages_in_summary(options_.out_dir);
  if (options_.write_traces) fs::create_directories(options_.out_dir / "traces", ec);
  const std::vector<const TrialFactory*> factories = factories_.pointers();
  executor_ = options_.make_executor ? options_.make_executor(factories, options_.jobs)
                                     : make_local_executor(factories, options_.jobs);
}

// What the summary says before any stage ran: the run, the plant, the objective and the sets as
// the spec gives them.
RunSummary Study::summary_header() const {
  const PlantInfo& info = factory_.plant_info();
  RunSummary summary;
  summary.name = spec_->name;
  summary.description = spec_->description;
  summary.spec_file = spec_->file.string();
  summary.spec_hash = spec_->hash;
  summary.seed = spec_->seed;
  summary.simtune_version = kVersion;
  summary.abi_version = static_cast<int>(kAbiVersion);
  summary.plant.plugin = spec_->plant.plugin;
  summary.plant.parameters = to_json(spec_->plant.params);
  for (const auto& c : info.channels)
    summary.plant.channels.push_back({c.name, c.effort_limit, c.position_min, c.position_max});
  summary.plant.control_period = info.control_period;
  summary.plant.duration = info.duration;
  for (const auto& e : info.events) summary.plant.events.push_back({e.time, e.label});
  summary.objective = {spec_->objective.plugin, to_json(spec_->objective.params)};
  summary.sets = sets_summary();
  return summary;
}

// The controller sets known so far, in summary form.
SetsSummary Study::sets_summary() const {
  SetsSummary sets;
  for (const auto& name : state_.set_order)
    sets[name] = describe_set(state_.sets.at(name), factory_.plant_info());
  return sets;
}

StageResult Study::run_stage(std::size_t index) {
  const StageSpec& stage = spec_->study[index];
  const StageContext context{spec_,      registry_, factory_, factories_, *journal_,
                             *executor_, options_,  index,    stage};
  StageResult result;
  result.index = index;
  result.stage = stage.kind_name();
  result.body = stage.kind->run(context, state_);
  return result;
}

RunSummary Study::run() {
  try {
    return run_stages();
  } catch (...) {
    discard_if_nothing_recorded();
    throw;
  }
}

// A new run that stops before recording any trial or calibration (e.g. an optimiser that refuses
// its search space) leaves no journal behind: otherwise the next `simtune run` into the same
// folder would be refused as an existing run, though there is nothing to resume. A resumed run's
// folder and anything recorded are never touched.
void Study::discard_if_nothing_recorded() noexcept {
  if (options_.resume || !journal_) return;
  try {
    if (!journal_->records_nothing()) return;
  } catch (...) {
    return;
  }
  executor_.reset();
  journal_->remove_files();
  journal_.reset();
  std::error_code ec;
  fs::remove(options_.out_dir / "summary.json", ec);
  fs::remove(options_.out_dir / "traces", ec);  // only if empty
  lock_.reset();
  if (created_out_dir_) {
    fs::remove(options_.out_dir / ".simtune.lock", ec);
    fs::remove(options_.out_dir, ec);  // only if empty: files someone else put there stay
  }
}

RunSummary Study::run_stages() {
  const auto t0 = Clock::now();
  open_run_directory();
  RunSummary summary = summary_header();
  for (std::size_t i = 0; i < spec_->study.size(); ++i) {
    try {
      summary.stages.push_back(run_stage(i));
    } catch (const ResumeRefused&) {
      throw;  // the journal is not this run's: the summary the run wrote stays as it was
    } catch (const RuntimeFailure& e) {
      // The run stops, but its summary says how far it got and why (the journal keeps the rest).
      StageResult& failed = summary.stages.emplace_back();
      failed.index = i;
      failed.stage = spec_->study[i].kind_name();
      failed.error = e.what();
      summary.failed = true;
      summary.trials = journal_->count();
      summary.calibration_episodes = state_.calibration_episodes;
      summary.wall_seconds = seconds_since(t0);
      if (summary.stages.size() >= summary_stages_on_disk_)
        write_summary(options_.out_dir, summary);
      throw;
    }
    summary.compare = state_.compare;
    summary.trials = journal_->count();
    summary.wall_seconds = seconds_since(t0);
    summary.sets = sets_summary();
    // After every stage, so that a killed run keeps it; a resumed run does not replace a summary
    // that got further than it has yet (it holds what the journal will give back).
    if (summary.stages.size() >= summary_stages_on_disk_) write_summary(options_.out_dir, summary);
  }
  summary.failed = state_.had_failures;
  summary.wall_seconds = seconds_since(t0);
  summary.trials = journal_->count();
  summary.calibration_episodes = state_.calibration_episodes;
  write_summary(options_.out_dir, summary);
  return summary;
}

}  // namespace simtune
