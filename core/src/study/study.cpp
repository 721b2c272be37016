#include "study/study.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "exec/executor.hpp"
#include "exec/parallel.hpp"
#include "params/params_json.hpp"
#include "simtune/version.hpp"
#include "store/summary_file.hpp"
#include "store/trace_csv.hpp"
#include "store/trial_record.hpp"
#include "study/seeds.hpp"
#include "trial/set_json.hpp"

namespace simtune {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A Plant that owns a plugin instance: lets a calibrating plugin own plants created by another
// library while deletion still runs in the library that created them.
// Counts its episodes (resets), so that a study can say how many episodes a calibration ran.
class OwnedPlant final : public Plant {
 public:
  OwnedPlant(Instance<Plant> inner, std::int64_t* episodes)
      : inner_(std::move(inner)), episodes_(episodes) {}
  const PlantInfo& info() const override { return inner_->info(); }
  void reset(std::uint64_t seed) override {
    ++*episodes_;
    inner_->reset(seed);
  }
  void observe(Observation& out) const override { inner_->observe(out); }
  StepStatus step(std::span<const double> effort) override { return inner_->step(effort); }
  nlohmann::json episode_stats() const override { return inner_->episode_stats(); }

 private:
  Instance<Plant> inner_;
  std::int64_t* episodes_;
};

class StudyExperiment final : public Experiment {
 public:
  StudyExperiment(const TrialFactory& factory, std::uint64_t seed)
      : factory_(factory), seed_(seed) {}
  std::unique_ptr<Plant> make_plant() override {
    return std::make_unique<OwnedPlant>(factory_.make_plant(), &episodes_);
  }
  std::uint64_t seed() const override { return seed_; }
  [[nodiscard]] std::int64_t episodes() const { return episodes_; }

 private:
  const TrialFactory& factory_;
  std::uint64_t seed_;
  std::int64_t episodes_ = 0;
};

std::string fmt_cost(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A tuned value as the parameter's declared type (a real list holds one broadcast value).
Value tuned_value(const ParamSpec& spec, double v) {
  if (spec.type == ParamType::kRealList) return std::vector<double>{v};
  if (spec.type == ParamType::kInteger) return static_cast<std::int64_t>(std::llround(v));
  return v;
}

// A parameter's value as one number, if it has one.
std::optional<double> scalar_of(const Parameters& p, const std::string& name) {
  if (!p.has(name)) return std::nullopt;
  const Value& v = p.entry(name).value;
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  if (const auto* l = std::get_if<std::vector<double>>(&v); l && l->size() == 1) return (*l)[0];
  return std::nullopt;
}

// Runs one call into an optimizer. An optimizer that throws cannot go on proposing points, so the
// study stops: with a RuntimeFailure (exit code 1) that names the optimizer and the call; every
// trial recorded before stays in the journal.
template <class Call>
auto call_optimizer(const std::string& name, const char* call, Call&& f) -> decltype(f()) {
  const std::string who = "optimizer '" + name + "' " + call;
  const char* kept = "; the journal keeps every trial recorded before";
  try {
    return f();
  } catch (const ParameterError&) {
    throw;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw RuntimeFailure(who + " threw: " + e.what() + kept);
  } catch (...) {
    throw RuntimeFailure(who + " threw an exception not derived from std::exception" + kept);
  }
}

}  // namespace

std::uint64_t episode_seed(const Spec& spec) {
  // Every evaluation episode of a run uses the same seed: the objective is then a deterministic
  // function of the controller parameters, and tuned and baseline sets meet the same noise.
  return derive_seed(spec.seed, {hash_name("episode")});
}

Calibration calibrate_controller(const TrialFactory& factory, const ResolvedController& member,
                                 std::uint64_t seed, std::int64_t* episodes) {
  auto controller = factory.registry().create<Controller>(*member.record, member.params);
  controller->bind(factory.plant_info(), member.channels);
  StudyExperiment experiment(factory, seed);
  // Counted also when the calibration throws: a failed one says how many episodes it ran.
  struct Count {
    const StudyExperiment& experiment;
    std::int64_t* out;
    ~Count() {
      if (out) *out = experiment.episodes();
    }
  } count{experiment, episodes};
  return controller->calibrate(experiment);
}

std::uint64_t calibration_seed(const Spec& spec, std::size_t stage_index,
                               const std::string& set_name, std::size_t member) {
  return derive_seed(spec.seed, {stage_index, hash_name(set_name), member});
}

TuningCandidate prepare_candidate(const TrialFactory& factory, const StageSpec& stage,
                                  const ResolvedSet& current,
                                  const std::vector<std::string>& group) {
  const PlantInfo& info = factory.plant_info();
  TuningCandidate tc;
  tc.joints = group;
  for (const auto& j : group) {
    tc.label += (tc.label.empty() ? "" : "+") + j;
    tc.channels.push_back(factory.channel_index(j));
  }
  // Seed the candidate from the linear gains of the controller it replaces (ZN gains).
  tc.base_params = stage.candidate.params;
  tc.seeded = nlohmann::json::object();
  const Schema& schema = stage.candidate.record->schema;
  if (stage.seed_from_baseline && tc.channels.size() == 1 && schema.find("init.kp")) {
    const std::size_t c = tc.channels[0];
    std::size_t owner = current.members.size();
    for (std::size_t m = 0; m < current.members.size(); ++m)
      for (std::size_t ch : current.members[m].channels)
        if (ch == c) owner = m;
    if (owner < current.members.size()) {
      auto ctrl = factory.registry().create<Controller>(*current.members[owner].record,
                                                        current.members[owner].params);
      ctrl->bind(info, current.members[owner].channels);
      if (auto g = ctrl->linear_gains(info.channels[c].name)) {
        tc.base_params.set("init.kp", g->kp);
        if (schema.find("init.ki")) tc.base_params.set("init.ki", g->ki);
        if (schema.find("init.kd")) tc.base_params.set("init.kd", g->kd);
        tc.seeded = {{"kp", g->kp},
                     {"ki", g->ki},
                     {"kd", g->kd},
                     {"from", current.members[owner].record->name}};
      }
    }
  }
  for (const auto& p : stage.search) tc.dims.push_back({p.name, p.lower, p.upper, p.log});
  tc.space = SearchSpace(tc.dims);
  // First point: the candidate's own values (e.g. the ZN-equivalent point), clamped into the box.
  std::vector<double> guess;
  for (const auto& d : tc.dims) {
    const double v = scalar_of(tc.base_params, d.name).value_or(0.5 * (d.lower + d.upper));
    guess.push_back(std::clamp(v, d.lower, d.upper));
  }
  tc.space.initial_guesses.push_back(tc.space.to_unit(guess));
  return tc;
}

ResolvedController candidate_controller(const TuningCandidate& tc, const StageSpec& stage,
                                        std::span<const double> physical, std::string* invalid) {
  const Schema& schema = stage.candidate.record->schema;
  ResolvedController rc;
  rc.record = stage.candidate.record;
  rc.params = tc.base_params;
  rc.channels = tc.channels;
  for (std::size_t d = 0; d < tc.dims.size(); ++d) {
    const ParamSpec* ps = schema.find(tc.dims[d].name);
    Value v = tuned_value(*ps, physical[d]);
    if (invalid) {
      const std::string why = check_value(*ps, v);
      if (!why.empty()) *invalid += tc.dims[d].name + ": " + why + "; ";
    }
    rc.params.set(tc.dims[d].name, v);
  }
  return rc;
}

// ---------------------------------------------------------------------------------------------
Study::Study(const Spec& spec, const Registry& registry, RunOptions options)
    : spec_(spec), registry_(registry), options_(std::move(options)), factory_(spec, registry) {
  if (options_.jobs == 0) options_.jobs = default_jobs();
  std::vector<Diagnostic> problems;
  for (const auto& s : spec_.controllers) {
    try {
      sets_[s.name] = factory_.resolve(s);
      set_order_.push_back(s.name);
    } catch (const InputError& e) {
      for (const auto& d : e.diagnostics()) problems.push_back(d);
    }
  }
  for (const auto& st : spec_.study)
    for (const auto& j : st.joints)
      if (factory_.channel_index(j) == factory_.plant_info().channels.size()) {
        std::string known;
        for (const auto& c : factory_.plant_info().channels)
          known += (known.empty() ? "" : ", ") + c.name;
        problems.push_back({st.mark, st.key_path + ".joints",
                            "unknown joint '" + j + "'; the plant's joints are: " + known});
      }
  if (!problems.empty()) throw InputError(std::move(problems));
}

Study::~Study() = default;

void Study::progress(const std::string& line, bool final_line) const {
  if (!options_.progress) return;
  static const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (tty) {
    std::cerr << '\r' << line << "\x1b[K";
    if (final_line) std::cerr << '\n';
  } else {
    std::cerr << line << '\n';
  }
  std::cerr.flush();
}

void Study::write_summary(const nlohmann::json& summary) const {
  write_summary_file(options_.out_dir, summary);
}

nlohmann::json Study::run() {
  const auto t0 = Clock::now();
  std::error_code ec;
  fs::create_directories(options_.out_dir, ec);
  if (ec) throw RuntimeFailure("cannot create " + options_.out_dir.string() + ": " + ec.message());
  lock_ = std::make_unique<RunFolderLock>(options_.out_dir);
  const fs::path journal_file = options_.out_dir / "journal.sqlite";
  std::vector<InputComponent> components;
  const auto add = [&](const ComponentSpec& c) {
    components.push_back({c.key_path, c.record, &c.params});
  };
  add(spec_.plant);
  add(spec_.objective);
  for (const auto& set : spec_.controllers)
    for (const auto& e : set.entries) add(e.component);
  for (const auto& st : spec_.study) {
    add(st.candidate);
    add(st.optimizer);
  }
  const nlohmann::json inputs = input_fingerprints(components);
  journal_ = std::make_unique<Journal>(
      options_.resume ? Journal::resume(journal_file, spec_.hash, spec_.seed, "run", inputs)
                      : Journal::create(journal_file, spec_.hash, spec_.seed, "run", inputs));
  if (options_.write_traces) fs::create_directories(options_.out_dir / "traces", ec);
  executor_ = options_.make_executor ? options_.make_executor({&factory_}, options_.jobs)
                                     : make_local_executor({&factory_}, options_.jobs);

  const PlantInfo& info = factory_.plant_info();
  nlohmann::json summary;
  summary["kind"] = "run";
  summary["summary_version"] = kSummaryVersion;
  summary["name"] = spec_.name;
  summary["description"] = spec_.description;
  summary["spec_file"] = spec_.file.string();
  summary["spec_hash"] = spec_.hash;
  summary["seed"] = spec_.seed;
  summary["simtune_version"] = kVersion;
  summary["abi_version"] = kAbiVersion;
  nlohmann::json channels = nlohmann::json::array();
  for (const auto& c : info.channels)
    channels.push_back({{"name", c.name},
                        {"effort_limit", c.effort_limit},
                        {"position_min", c.position_min},
                        {"position_max", c.position_max}});
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : info.events) events.push_back({{"time", e.time}, {"label", e.label}});
  summary["plant"] = {{"plugin", spec_.plant.plugin}, {"parameters", to_json(spec_.plant.params)},
                      {"channels", channels},         {"control_period", info.control_period},
                      {"duration", info.duration},    {"events", events}};
  summary["objective"] = {{"plugin", spec_.objective.plugin},
                          {"parameters", to_json(spec_.objective.params)}};
  summary["stages"] = nlohmann::json::array();

  for (std::size_t i = 0; i < spec_.study.size(); ++i) {
    const auto& st = spec_.study[i];
    nlohmann::json result;
    try {
      switch (st.kind) {
        case StageKind::kCalibrate:
          result = run_calibrate(i, st);
          break;
        case StageKind::kTune:
        case StageKind::kTuneSequential:
          result = run_tune(i, st);
          break;
        case StageKind::kCompare:
          result = run_compare(i, st);
          break;
      }
    } catch (const RuntimeFailure& e) {
      // The run stops, but its summary says how far it got and why (the journal keeps the rest).
      summary["stages"].push_back(
          {{"index", i}, {"stage", to_string(st.kind)}, {"failed", true}, {"error", e.what()}});
      summary["failed"] = true;
      summary["trials"] = journal_->count();
      summary["calibration_episodes"] = calibration_episodes_;
      summary["wall_seconds"] = seconds_since(t0);
      write_summary(summary);
      throw;
    }
    result["index"] = i;
    result["stage"] = to_string(st.kind);
    summary["stages"].push_back(std::move(result));
    summary["compare"] = compare_;
    summary["trials"] = journal_->count();
    summary["wall_seconds"] = seconds_since(t0);
    nlohmann::json sets = nlohmann::json::object();
    for (const auto& name : set_order_) sets[name] = describe_set(sets_.at(name), info);
    summary["sets"] = sets;
    write_summary(summary);  // after every stage, so a killed run keeps what it finished
  }
  summary["failed"] = had_failures_;
  summary["wall_seconds"] = seconds_since(t0);
  summary["trials"] = journal_->count();
  summary["calibration_episodes"] = calibration_episodes_;
  write_summary(summary);
  return summary;
}

nlohmann::json Study::run_calibrate(std::size_t index, const StageSpec& stage) {
  nlohmann::json out;
  out["controllers"] = stage.sets;
  nlohmann::json reports = nlohmann::json::object();
  const PlantInfo& info = factory_.plant_info();
  for (const auto& name : stage.sets) {
    ResolvedSet& set = sets_.at(name);
    nlohmann::json set_reports = nlohmann::json::array();
    for (std::size_t m = 0; m < set.members.size(); ++m) {
      auto& member = set.members[m];
      auto controller = registry_.create<Controller>(*member.record, member.params);
      controller->bind(info, member.channels);
      if (!controller->needs_calibration()) continue;
      const auto t0 = Clock::now();
      nlohmann::json result;
      if (auto saved = journal_->find_calibration(static_cast<std::int64_t>(index), name,
                                                  static_cast<std::int64_t>(m))) {
        result = *saved;
        progress("[" + std::to_string(index + 1) + "/" + std::to_string(spec_.study.size()) +
                     " calibrate] " + name + "[" + std::to_string(m) + "] " + member.record->name +
                     ": from the journal",
                 true);
      } else {
        progress("[" + std::to_string(index + 1) + "/" + std::to_string(spec_.study.size()) +
                     " calibrate] " + name + "[" + std::to_string(m) + "] " + member.record->name +
                     " ...",
                 true);
        Calibration cal;
        std::string failure;
        std::int64_t episodes = 0;
        try {
          cal = calibrate_controller(factory_, member, calibration_seed(spec_, index, name, m),
                                     &episodes);
        } catch (const std::exception& e) {
          failure = e.what();
        } catch (...) {
          failure = "it threw an exception not derived from std::exception";
        }
        calibration_episodes_ += episodes;
        if (!failure.empty()) {
          // Journaled as well: the failure and its episode count stay with the run, and a
          // --resume reports the same failure instead of repeating the experiments.
          result = {{"failed", true},
                    {"error", "calibration of " + name + "[" + std::to_string(m) + "] (" +
                                  member.record->name + ") failed: " + failure},
                    {"episodes", episodes},
                    {"wall_seconds", seconds_since(t0)}};
        } else {
          result = {{"parameters", to_json(cal.parameters)},
                    {"report", cal.report},
                    {"episodes", episodes},
                    {"wall_seconds", seconds_since(t0)}};
        }
        journal_->record_calibration(static_cast<std::int64_t>(index), name,
                                     static_cast<std::int64_t>(m), result);
      }
      if (result.value("failed", false))
        throw RuntimeFailure(result.value("error", std::string("calibration failed")) + " (after " +
                             std::to_string(result.value("episodes", std::int64_t{0})) +
                             " calibration episodes)");
      if (result.at("report").is_object() && result.at("report").contains("warnings"))
        for (const auto& w : result.at("report").at("warnings"))
          std::cerr << "warning: " << (w.is_string() ? w.get<std::string>() : w.dump()) << '\n';
      member.params = parameters_from_json(result.at("parameters"), member.record->schema,
                                           "calibration of " + name);
      member.calibration = result.at("report");
      if (result.at("report").is_object() && result.at("report").contains("summary"))
        progress("  " + result.at("report").at("summary").dump(), true);
      set_reports.push_back({{"member", m},
                             {"plugin", member.record->name},
                             {"report", result.at("report")},
                             {"parameters", result.at("parameters")},
                             {"episodes", result.value("episodes", std::int64_t{0})},
                             {"wall_seconds", result.value("wall_seconds", 0.0)}});
    }
    reports[name] = set_reports;
  }
  out["results"] = reports;
  return out;
}

nlohmann::json Study::run_tune(std::size_t index, const StageSpec& stage) {
  const PlantInfo& info = factory_.plant_info();
  nlohmann::json out;
  out["from"] = stage.from;
  out["as"] = stage.output;
  out["candidate"] = stage.candidate.plugin;
  out["optimizer"] = stage.optimizer.plugin;
  out["evaluations"] = stage.evaluations;
  nlohmann::json joint_results = nlohmann::json::array();

  ResolvedSet current = sets_.at(stage.from);
  current.name = stage.output;
  // A tune stage tunes one candidate on all listed joints together; tune_sequential one joint
  // at a time, each starting from the previous best.
  std::vector<std::vector<std::string>> groups;
  if (stage.kind == StageKind::kTune)
    groups.push_back(stage.joints);
  else
    for (const auto& j : stage.joints) groups.push_back({j});

  const std::size_t total_trials = groups.size() * static_cast<std::size_t>(stage.evaluations);
  std::size_t done_trials = 0;
  const auto stage_t0 = Clock::now();
  for (const auto& group : groups) {
    const TuningCandidate tc = prepare_candidate(factory_, stage, current, group);
    const std::string& label = tc.label;
    const nlohmann::json& seeded = tc.seeded;
    const std::vector<Dimension>& dims = tc.dims;
    const SearchSpace& space = tc.space;
    const std::string& optimizer_name = stage.optimizer.plugin;
    auto optimizer = call_optimizer(optimizer_name, "could not be built", [&] {
      return registry_.create<Optimizer>(*stage.optimizer.record, stage.optimizer.params);
    });
    try {
      call_optimizer(optimizer_name, "begin", [&] {
        optimizer->begin(space, static_cast<std::size_t>(stage.evaluations),
                         derive_seed(spec_.seed, {index, hash_name(label), 7}));
      });
    } catch (const ParameterError& e) {
      throw InputError(
          {{stage.optimizer.mark, stage.optimizer.key_path + "." + e.key(), e.what()}});
    } catch (const InputError& e) {
      std::vector<Diagnostic> ds;
      for (auto d : e.diagnostics()) {
        if (d.mark.line == 0) d.mark = stage.optimizer.mark;
        d.key_path = stage.key_path + "." + d.key_path;
        ds.push_back(d);
      }
      throw InputError(ds);
    }

    struct Evaluated {
      std::vector<double> unit;
      std::vector<double> physical;
      TrialRecord record;
    };
    std::vector<double> history;
    double best = std::numeric_limits<double>::infinity();
    std::int64_t best_trial = -1;
    std::vector<double> best_x;
    std::int64_t failures = 0;
    std::int64_t t = 0;
    while (t < stage.evaluations) {
      const auto q =
          static_cast<std::size_t>(std::min<std::int64_t>(stage.batch, stage.evaluations - t));
      std::vector<std::vector<double>> asks = call_optimizer(optimizer_name, "ask", [&] {
        return q == 1 ? std::vector<std::vector<double>>{optimizer->ask()}
                      : optimizer->ask_batch(q);
      });
      std::vector<Evaluated> batch(asks.size());
      for (std::size_t b = 0; b < asks.size(); ++b) {
        batch[b].unit = asks[b];
        batch[b].physical = space.to_physical(asks[b]);
      }
      // Trials already in the journal are taken from it (after checking that the optimiser
      // proposes the same point again); the rest go to the executor together.
      std::vector<TrialTask> tasks;
      std::vector<std::size_t> task_of(batch.size(), batch.size());
      auto fill = [&](TrialRecord& r, std::int64_t trial, const nlohmann::json& params,
                      const TrialResult& res) {
        r.stage_index = static_cast<std::int64_t>(index);
        r.stage = to_string(stage.kind);
        r.trial = trial;
        r.joint = label;
        r.controller_set = stage.output;
        r.parameters = params;
        fill_result(r, res);
      };
      std::vector<nlohmann::json> batch_params(batch.size());
      for (std::size_t b = 0; b < batch.size(); ++b) {
        Evaluated& ev = batch[b];
        const std::int64_t trial = t + static_cast<std::int64_t>(b);
        nlohmann::json& params = batch_params[b];
        params = nlohmann::json::object();
        for (std::size_t d = 0; d < dims.size(); ++d) params[dims[d].name] = ev.physical[d];
        if (auto saved =
                journal_->find(static_cast<std::int64_t>(index), label, trial, "", stage.output)) {
          for (std::size_t d = 0; d < dims.size(); ++d) {
            const double was = saved->parameters.value(dims[d].name, std::nan(""));
            if (!(std::abs(was - ev.physical[d]) <= 1e-12 * std::max(1.0, std::abs(was))))
              throw RuntimeFailure("cannot resume: trial " + std::to_string(trial) + " of " +
                                   label + " in the journal has " + dims[d].name + " = " +
                                   fmt_cost(was) + " but the optimiser now proposes " +
                                   fmt_cost(ev.physical[d]) +
                                   " (was the journal written by another version?)");
          }
          ev.record = *saved;
          continue;
        }
        ResolvedSet candidate = current;
        std::string invalid;
        ResolvedController rc = candidate_controller(tc, stage, ev.physical, &invalid);
        if (!invalid.empty()) {
          TrialResult res;
          res.outcome = Outcome::failure(FailureReason::kInvalidParameters, invalid);
          fill(ev.record, trial, params, res);
          continue;
        }
        candidate.members.push_back(std::move(rc));
        task_of[b] = tasks.size();
        TrialTask& task = tasks.emplace_back();
        task.set = std::move(candidate);
        task.seed = episode_seed(spec_);
        if (stage.objective_on_tuned_joints) task.objective_joints = group;
      }
      executor_->evaluate(tasks);
      for (std::size_t b = 0; b < batch.size(); ++b)
        if (task_of[b] < batch.size())
          fill(batch[b].record, t + static_cast<std::int64_t>(b), batch_params[b],
               tasks[task_of[b]].result);
      for (std::size_t b = 0; b < batch.size(); ++b) {
        const TrialRecord& r = batch[b].record;
        journal_->record(r);
        const Outcome o = outcome_of(r);
        call_optimizer(optimizer_name, "tell", [&] { optimizer->tell(batch[b].unit, o); });
        history.push_back(r.ok ? r.cost : std::nan(""));
        if (r.ok && r.cost < best) {
          best = r.cost;
          best_trial = r.trial;
          best_x = batch[b].physical;
        }
        if (!r.ok) ++failures;
        ++done_trials;
        const double elapsed = seconds_since(stage_t0);
        const double eta = elapsed / static_cast<double>(done_trials) *
                           static_cast<double>(total_trials - done_trials);
        std::ostringstream line;
        line << '[' << index + 1 << '/' << spec_.study.size() << ' ' << to_string(stage.kind) << ' '
             << label << "] trial " << r.trial + 1 << '/' << stage.evaluations;
        if (r.ok)
          line << " J=" << fmt_cost(r.cost);
        else
          line << " failed (" << r.reason << ')';
        line << "  best " << (best_trial >= 0 ? fmt_cost(best) : std::string("-")) << "  ETA "
             << static_cast<long>(eta) << " s";
        progress(line.str(), r.trial + 1 == stage.evaluations);
      }
      t += static_cast<std::int64_t>(batch.size());
      trial_count_ += static_cast<std::int64_t>(batch.size());
    }

    nlohmann::json jr = {{"joint", label},
                         {"trials", stage.evaluations},
                         {"failures", failures},
                         {"seeded_from", seeded}};
    nlohmann::json hist = nlohmann::json::array();
    for (double h : history) hist.push_back(std::isfinite(h) ? nlohmann::json(h) : nullptr);
    jr["history"] = hist;
    if (best_trial < 0) {
      had_failures_ = true;
      jr["best_cost"] = nullptr;
      jr["note"] = "no feasible candidate; the joint keeps its previous controller";
    } else {
      ResolvedController rc = candidate_controller(tc, stage, best_x, nullptr);
      nlohmann::json best_params = nlohmann::json::object();
      for (std::size_t d = 0; d < dims.size(); ++d) best_params[dims[d].name] = best_x[d];
      jr["best_cost"] = best;
      jr["best_trial"] = best_trial;
      jr["best_parameters"] = best_params;
      jr["parameters"] = to_json(rc.params);
      current.members.push_back(std::move(rc));
    }
    joint_results.push_back(std::move(jr));
  }
  // Drop members that no longer drive any channel (fully taken over by candidates).
  {
    std::vector<std::size_t> owner(info.channels.size(), 0);
    for (std::size_t m = 0; m < current.members.size(); ++m)
      for (std::size_t c : current.members[m].channels) owner[c] = m;
    std::vector<ResolvedController> kept;
    for (std::size_t m = 0; m < current.members.size(); ++m) {
      bool drives = false;
      for (std::size_t c : current.members[m].channels) drives = drives || owner[c] == m;
      if (drives) kept.push_back(current.members[m]);
    }
    current.members = std::move(kept);
  }
  if (!sets_.count(stage.output)) set_order_.push_back(stage.output);
  sets_[stage.output] = current;
  out["joints"] = joint_results;
  out["wall_seconds"] = seconds_since(stage_t0);
  return out;
}

nlohmann::json Study::run_compare(std::size_t index, const StageSpec& stage) {
  const auto t0 = Clock::now();
  std::vector<TrialRecord> records(stage.sets.size());
  std::vector<Trace> traces(stage.sets.size());
  std::vector<bool> from_journal(stage.sets.size(), false);
  parallel_for(stage.sets.size(), options_.jobs, [&](std::size_t i) {
    const auto& name = stage.sets[i];
    // Always re-run: the trace files come from the episode itself. A journaled result of an
    // earlier, killed attempt is kept (the episode is deterministic, so they agree).
    TrialResult res = factory_.evaluate(sets_.at(name), episode_seed(spec_), &traces[i]);
    TrialRecord& r = records[i];
    r.stage_index = static_cast<std::int64_t>(index);
    r.stage = "compare";
    r.trial = 0;
    r.controller_set = name;
    r.parameters = describe_set(sets_.at(name), factory_.plant_info());
    fill_result(r, res);
  });
  nlohmann::json out;
  out["controllers"] = stage.sets;
  nlohmann::json results = nlohmann::json::object();
  for (std::size_t i = 0; i < stage.sets.size(); ++i) {
    const auto& r = records[i];
    journal_->record(r);
    ++trial_count_;
    if (options_.write_traces)
      write_trace_csv(traces[i],
                      options_.out_dir / "traces" / ("compare_" + r.controller_set + ".csv"));
    nlohmann::json entry = {{"ok", r.ok},
                            {"cost", r.ok ? nlohmann::json(r.cost) : nlohmann::json(nullptr)},
                            {"reason", r.reason},
                            {"message", r.message},
                            {"metrics", r.metrics}};
    if (!r.ok) had_failures_ = true;
    results[r.controller_set] = entry;
    compare_[r.controller_set] = entry;
    progress("[" + std::to_string(index + 1) + "/" + std::to_string(spec_.study.size()) +
                 " compare] " + r.controller_set + ": " +
                 (r.ok ? "J = " + fmt_cost(r.cost) : "failed (" + r.reason + "): " + r.message),
             true);
  }
  out["results"] = results;
  out["wall_seconds"] = seconds_since(t0);
  return out;
}

}  // namespace simtune
