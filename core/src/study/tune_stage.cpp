// The tune, tune_sequential and tune_coupled stages. For each group of joints (a tune stage's
// joint, tune_sequential's one at a time, each starting from the previous best; tune_coupled's all
// together, one candidate per joint in one search space) the candidate takes the group over from
// the set being tuned; the optimiser asks in batches, the executor evaluates, every trial is
// journaled before the optimiser is told, and the best point is kept.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "params/params_json.hpp"
#include "study/seeds.hpp"
#include "study/stages.hpp"
#include "study/study.hpp"
#include "trial/trial_record.hpp"

namespace simtune {

namespace {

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

// The joints one optimiser run tunes together.
std::vector<std::vector<std::string>> tuning_groups(const TuneStageSpec& tune) {
  std::vector<std::vector<std::string>> groups;
  if (tune.mode == TuneMode::kSequential)
    for (const auto& j : tune.joints) groups.push_back({j});
  else
    groups.push_back(tune.joints);
  return groups;
}

// One proposed point and what became of it: its result (on several cases, their aggregate),
// which the optimiser is told, and on a multi-case stage each case episode's result.
struct Evaluated {
  std::vector<double> unit;
  std::vector<double> physical;
  nlohmann::json params;  // the searched values by name, as the journal keys them
  TrialResult result;
  std::vector<CaseResult> cases;
  bool replayed = false;  // taken from the journal of a resumed run: recorded already
};

// The running tally of one group's trials.
struct Tally {
  std::vector<double> history;  // cost per trial, NaN when failed
  double best = std::numeric_limits<double>::infinity();
  std::int64_t best_trial = -1;
  std::vector<double> best_x;
  std::int64_t failures = 0;

  void add(std::int64_t trial, const Outcome& o, const std::vector<double>& physical) {
    history.push_back(o.ok ? o.cost : std::nan(""));
    if (o.ok && o.cost < best) {
      best = o.cost;
      best_trial = trial;
      best_x = physical;
    }
    if (!o.ok) ++failures;
  }
};

// The stage's optimizer, begun on `space` with the stage's budget; its parameter and input errors
// become diagnostics at the optimizer's line.
Instance<Optimizer> begin_optimizer(const Registry& registry, const ValidatedSpec& spec,
                                    std::size_t stage_index, const SearchSpace& space,
                                    const std::string& label) {
  const StageSpec& stage = spec->study[stage_index];
  const TuneStageSpec& tune = stage.as<TuneStageSpec>();
  const std::string& name = tune.optimizer.plugin;
  auto optimizer = call_optimizer(name, "could not be built", [&] {
    return registry.create<Optimizer>(tune.optimizer.plugin_record(), tune.optimizer.params);
  });
  // A coupled stage's dimension is the user's search block times the joints: say so.
  std::string coupled;
  if (tune.mode == TuneMode::kCoupled)
    coupled = " (a tune_coupled stage searches " + std::to_string(tune.search.size()) +
              " parameters x " + std::to_string(tune.joints.size()) +
              " joints = " + std::to_string(space.size()) + " dimensions)";
  try {
    call_optimizer(name, "begin", [&] {
      optimizer->begin(space, static_cast<std::size_t>(tune.evaluations),
                       derive_seed(spec->seed, {stage_index, hash_name(label), 7}));
    });
  } catch (const ParameterError& e) {
    throw InputError(
        {{tune.optimizer.mark, tune.optimizer.key_path + "." + e.key(), e.what() + coupled}});
  } catch (const InputError& e) {
    std::vector<Diagnostic> ds;
    for (auto d : e.diagnostics()) {
      if (d.mark.line == 0) d.mark = tune.optimizer.mark;
      d.key_path = stage.key_path + "." + d.key_path;
      d.message += coupled;
      ds.push_back(d);
    }
    throw InputError(ds);
  }
  return optimizer;
}

// The names of a stage's search dimensions: the search block's, or for tune_coupled the search
// block once per joint, "<joint>.<parameter>".
std::vector<Dimension> search_dimensions(const TuneStageSpec& tune,
                                         const std::string& joint_prefix) {
  std::vector<Dimension> dims;
  for (const auto& p : tune.search)
    dims.push_back({joint_prefix + p.name, p.lower, p.upper, p.log});
  return dims;
}

class TuneStage {
 public:
  TuneStage(const StageContext& ctx, ResolvedSet start)
      : ctx_(ctx),
        stage_(ctx.stage),
        tune_(ctx.stage.as<TuneStageSpec>()),
        info_(ctx.factory.plant_info()),
        current_(std::move(start)),
        episodes_(case_episodes(ctx.stage, ctx.factories.first_case(ctx.index))) {
    current_.name = tune_.output;
  }

  [[nodiscard]] bool failed() const { return failed_; }

  TuneStageSummary run(StudyState& state) {
    TuneStageSummary out;
    out.from = tune_.from;
    out.as = tune_.output;
    out.candidate = tune_.candidate.plugin;
    out.optimizer = tune_.optimizer.plugin;
    out.evaluations = tune_.evaluations;
    if (!episodes_.empty()) out.cases = cases_summary();
    const auto groups = tuning_groups(tune_);
    total_trials_ = groups.size() * static_cast<std::size_t>(tune_.evaluations);
    t0_ = Clock::now();
    for (const auto& group : groups)
      out.joints.push_back(tune(prepare_candidate(ctx_.factory, tune_, current_, group)));
    drop_members_that_drive_nothing();
    state.put(current_);
    out.wall_seconds = seconds_since(t0_);
    return out;
  }

 private:
  TunedGroupSummary tune(const TuningCandidate& target) {
    const SearchSpace& space = target.space;
    auto optimizer = begin_optimizer(ctx_.registry, ctx_.spec, ctx_.index, space, target.label);
    const std::string& optimizer_name = tune_.optimizer.plugin;
    Tally tally;
    for (std::int64_t t = 0; t < tune_.evaluations;) {
      const auto remaining = static_cast<std::size_t>(tune_.evaluations - t);
      const std::vector<std::vector<double>> asks = call_optimizer(optimizer_name, "ask", [&] {
        if (tune_.batch > 1)
          return optimizer->ask_batch(std::min(static_cast<std::size_t>(tune_.batch), remaining));
        // Sequential BO: one point per tell, except the points the optimiser has fixed before
        // any tell (its design), which are asked in a row and evaluated at once.
        std::vector<std::vector<double>> sequence;
        for (std::size_t k = 0, n = asks_together(*optimizer, remaining); k < n; ++k)
          sequence.push_back(optimizer->ask());
        return sequence;
      });
      std::vector<Evaluated> batch = evaluate(target, space, asks, t);
      for (std::size_t b = 0; b < batch.size(); ++b) {
        const Evaluated& ev = batch[b];
        const std::int64_t trial = t + static_cast<std::int64_t>(b);
        if (!ev.replayed) record_trial(target, trial, ev);
        call_optimizer(optimizer_name, "tell",
                       [&] { optimizer->tell(ev.unit, ev.result.outcome); });
        tally.add(trial, ev.result.outcome, ev.physical);
        report(target, trial, ev.result.outcome, tally);
      }
      t += static_cast<std::int64_t>(batch.size());
    }
    return group_result(target, tally);
  }

  // How many tell-independent asks of a `batch: 1` stage go to the executor together: all the
  // optimiser has, up to kMostAsksTogether, so that a long design (a random search's every
  // point) still reaches the journal in pieces. The numbers do not depend on it if the optimiser
  // keeps Optimizer::independent_asks' promise; the limit is a constant, not the executor's
  // width, so that even an optimiser that breaks it gives the same numbers on any thread count.
  [[nodiscard]] std::size_t asks_together(const Optimizer& optimizer, std::size_t remaining) const {
    if (!ctx_.options.independent_asks_together) return 1;
    constexpr std::size_t kMostAsksTogether = 16;
    return std::clamp<std::size_t>(optimizer.independent_asks(), 1,
                                   std::min(remaining, kMostAsksTogether));
  }

  // Trials already in the journal are taken from it (after checking that the optimiser proposes
  // the same point again); the rest go to the executor together.
  std::vector<Evaluated> evaluate(const TuningCandidate& target, const SearchSpace& space,
                                  const std::vector<std::vector<double>>& asks,
                                  std::int64_t first_trial) {
    std::vector<Evaluated> batch(asks.size());
    std::vector<TrialTask> tasks;
    constexpr std::size_t kNoTask = std::numeric_limits<std::size_t>::max();
    std::vector<std::size_t> task_of(batch.size(), kNoTask);  // first task of each candidate
    for (std::size_t b = 0; b < batch.size(); ++b) {
      Evaluated& ev = batch[b];
      ev.unit = asks[b];
      ev.physical = space.to_physical(asks[b]);
      const std::int64_t trial = first_trial + static_cast<std::int64_t>(b);
      ev.params = nlohmann::json::object();
      for (std::size_t d = 0; d < target.dims.size(); ++d)
        ev.params[target.dims[d].name] = ev.physical[d];
      if (auto saved = replayed(target, trial, ev.physical)) {
        ev.result = result_of(*saved);
        ev.replayed = true;
        continue;
      }
      std::string invalid;
      const std::vector<ResolvedController> placed =
          candidate_controllers(target, tune_, ev.physical, &invalid);
      if (!invalid.empty()) {
        ev.result.outcome = Outcome::failure(FailureReason::kInvalidParameters, invalid);
        continue;
      }
      task_of[b] = tasks.size();
      const std::size_t per_candidate = std::max<std::size_t>(1, episodes_.size());
      for (std::size_t e = 0; e < per_candidate; ++e) {
        TrialTask& task = tasks.emplace_back();
        task.set = current_;
        for (const ResolvedController& rc : placed) task.set.members.push_back(rc);
        if (episodes_.empty()) {
          task.seed = episode_seed(ctx_.spec);
        } else {
          const CaseEpisode& ce = episodes_[e];
          task.factory = ce.factory;
          task.seed = case_episode_seed(ctx_.spec, stage_.cases[ce.case_index].name, ce.seed_index);
        }
        if (tune_.objective_on_tuned_joints) task.objective_joints = target.joints;
      }
    }
    // Every episode of every candidate at once: the executor fills results by index, so the
    // numbers do not depend on how many run in parallel.
    ctx_.executor.evaluate(tasks);
    for (std::size_t b = 0; b < batch.size(); ++b) {
      if (task_of[b] == kNoTask) continue;
      Evaluated& ev = batch[b];
      if (episodes_.empty()) {
        ev.result = std::move(tasks[task_of[b]].result);
        continue;
      }
      for (std::size_t e = 0; e < episodes_.size(); ++e)
        ev.cases.push_back({episodes_[e].label, std::move(tasks[task_of[b] + e].result)});
      ev.result = aggregate_case_results(aggregation_of(tune_), ev.cases);
    }
    return batch;
  }

  // Journals a trial evaluated now: each case episode's record, then the candidate's.
  void record_trial(const TuningCandidate& target, std::int64_t trial, const Evaluated& ev) const {
    for (const CaseResult& c : ev.cases) {
      TrialRecord r = record_of(record_head(target, trial, ev.params), c.result);
      r.case_name = c.label;
      ctx_.journal.record(r);
    }
    ctx_.journal.record(record_of(record_head(target, trial, ev.params), ev.result));
  }

  // What the summary says about a multi-case stage's cases.
  [[nodiscard]] TuneCasesSummary cases_summary() const {
    TuneCasesSummary out;
    for (const auto& c : stage_.cases) out.names.push_back(c.name);
    out.episodes_per_candidate = episodes_.size();
    out.aggregate = to_string(tune_.aggregate);
    if (tune_.aggregate == Aggregate::kCvar) out.alpha = tune_.alpha;
    out.failed_case = tune_.failed_case_cost;
    return out;
  }

  // The journal's record of this trial, if a resumed run has one; refuses a different point.
  std::optional<TrialRecord> replayed(const TuningCandidate& target, std::int64_t trial,
                                      const std::vector<double>& physical) const {
    auto saved = ctx_.journal.find(static_cast<std::int64_t>(ctx_.index), target.label, trial, "",
                                   tune_.output);
    if (!saved) return saved;
    const std::vector<Dimension>& dims = target.dims;
    for (std::size_t d = 0; d < dims.size(); ++d) {
      const double was = saved->parameters.value(dims[d].name, std::nan(""));
      if (!(std::abs(was - physical[d]) <= 1e-12 * std::max(1.0, std::abs(was))))
        throw ResumeRefused("cannot resume: trial " + std::to_string(trial) + " of " +
                            target.label + " in the journal has " + dims[d].name + " = " +
                            short_number(was) + " but the optimiser now proposes " +
                            short_number(physical[d]) +
                            " (was the journal written by another version?)");
    }
    return saved;
  }

  // Which trial a record is, before its result.
  TrialRecord record_head(const TuningCandidate& target, std::int64_t trial,
                          const nlohmann::json& params) const {
    TrialRecord r;
    r.stage_index = static_cast<std::int64_t>(ctx_.index);
    r.stage = stage_.kind_name();
    r.trial = trial;
    r.joint = target.label;
    r.controller_set = tune_.output;
    r.parameters = params;
    return r;
  }

  void report(const TuningCandidate& target, std::int64_t trial, const Outcome& o,
              const Tally& tally) {
    ++done_trials_;
    const double elapsed = seconds_since(t0_);
    const double eta = elapsed / static_cast<double>(done_trials_) *
                       static_cast<double>(total_trials_ - done_trials_);
    std::ostringstream line;
    line << ctx_.tag(target.label) << " trial " << trial + 1 << '/' << tune_.evaluations;
    if (o.ok)
      line << " J=" << short_number(o.cost);
    else
      line << " failed (" << to_string(o.reason) << ')';
    line << "  best " << (tally.best_trial >= 0 ? short_number(tally.best) : std::string("-"))
         << "  ETA " << static_cast<long>(eta) << " s";
    ctx_.progress(line.str(), trial + 1 == tune_.evaluations);
  }

  // The group's summary entry; the best candidate joins the set being tuned.
  TunedGroupSummary group_result(const TuningCandidate& target, const Tally& tally) {
    TunedGroupSummary jr;
    jr.joint = target.label;
    jr.trials = tune_.evaluations;
    jr.failures = tally.failures;
    jr.seeded_from = target.seeded;
    for (double h : tally.history)
      jr.history.push_back(std::isfinite(h) ? std::optional<double>(h) : std::nullopt);
    if (tally.best_trial < 0) {
      failed_ = true;
      jr.note = "no feasible candidate; the joint keeps its previous controller";
      return jr;
    }
    std::vector<ResolvedController> placed =
        candidate_controllers(target, tune_, tally.best_x, nullptr);
    for (std::size_t d = 0; d < target.dims.size(); ++d)
      jr.best_parameters[target.dims[d].name] = tally.best_x[d];
    jr.best_cost = tally.best;
    jr.best_trial = tally.best_trial;
    if (target.parts.empty()) {
      jr.parameters = to_json(placed.front().params);
    } else {
      // One candidate per joint: each joint's parameters under its name.
      jr.coupled_joints = target.joints;
      jr.parameters = nlohmann::json::object();
      for (std::size_t k = 0; k < placed.size(); ++k)
        jr.parameters[target.joints[k]] = to_json(placed[k].params);
    }
    for (ResolvedController& rc : placed) current_.members.push_back(std::move(rc));
    return jr;
  }

  // Members whose channels were all taken over by candidates leave the set.
  void drop_members_that_drive_nothing() {
    std::vector<std::size_t> owner(info_.channels.size(), 0);
    for (std::size_t m = 0; m < current_.members.size(); ++m)
      for (std::size_t c : current_.members[m].channels) owner[c] = m;
    std::vector<ResolvedController> kept;
    for (std::size_t m = 0; m < current_.members.size(); ++m) {
      bool drives = false;
      for (std::size_t c : current_.members[m].channels) drives = drives || owner[c] == m;
      if (drives) kept.push_back(current_.members[m]);
    }
    current_.members = std::move(kept);
  }

  const StageContext& ctx_;
  const StageSpec& stage_;
  const TuneStageSpec& tune_;
  const PlantInfo& info_;
  ResolvedSet current_;
  std::vector<CaseEpisode> episodes_;  // empty: the spec's plant alone
  std::size_t total_trials_ = 0;
  std::size_t done_trials_ = 0;
  Clock::time_point t0_;
  bool failed_ = false;
};

// One candidate over `group` (a tune stage's joint, or one joint of the others).
TuningCandidate prepare_one_candidate(const TrialFactory& factory, const TuneStageSpec& tune,
                                      const ResolvedSet& current,
                                      const std::vector<std::string>& group) {
  const PlantInfo& info = factory.plant_info();
  TuningCandidate tc;
  tc.joints = group;
  for (const auto& j : group) {
    tc.label += (tc.label.empty() ? "" : "+") + j;
    tc.channels.push_back(factory.channel_index(j));
  }
  // Seed the candidate from the linear gains of the controller it replaces (e.g. ZN gains): each
  // candidate parameter that declares `seeded_by` takes that gain.
  tc.base_params = tune.candidate.params;
  tc.seeded = nlohmann::json::object();
  const Schema& schema = tune.candidate.plugin_record().schema;
  std::vector<const ParamSpec*> seeded_params;
  for (const auto& p : schema.params())
    if (!p.seeded_by.empty()) seeded_params.push_back(&p);
  // A candidate over several joints (a `tune` stage with a joint list) gets one gain per joint,
  // in its joints' order, when every one of them replaces a controller with linear gains; its
  // seeded_from then lists them per joint, as a coupled stage's does.
  if (tune.seed_from_baseline && !tc.channels.empty() && !seeded_params.empty()) {
    std::vector<LinearGains> gains;
    nlohmann::json seeded = nlohmann::json::object();
    for (std::size_t c : tc.channels) {
      std::size_t owner = current.members.size();
      for (std::size_t m = 0; m < current.members.size(); ++m)
        for (std::size_t ch : current.members[m].channels)
          if (ch == c) owner = m;
      if (owner == current.members.size()) break;
      const ResolvedController& replaced = current.members[owner];
      auto ctrl = factory.registry().create<Controller>(*replaced.record, replaced.params);
      ctrl->bind(info, replaced.channels);
      const ExposesLinearGains* source = ctrl->linear_gains_source();
      const auto g = source ? source->linear_gains(info.channels[c].name) : std::nullopt;
      if (!g) break;
      gains.push_back(*g);
      seeded[info.channels[c].name] = {
          {"kp", g->kp}, {"ki", g->ki}, {"kd", g->kd}, {"from", replaced.record->name}};
    }
    if (gains.size() == tc.channels.size()) {
      for (const ParamSpec* p : seeded_params) {
        const auto pick = [&](const LinearGains& g) {
          return p->seeded_by == "kp" ? g.kp : p->seeded_by == "ki" ? g.ki : g.kd;
        };
        if (gains.size() == 1) {
          tc.base_params.set(p->name, pick(gains[0]));
        } else if (p->type != ParamType::kRealList) {
          continue;  // one number cannot hold a gain per joint: left as the candidate gives it
        } else {
          std::vector<double> per_joint;
          for (const auto& g : gains) per_joint.push_back(pick(g));
          tc.base_params.set(p->name, per_joint);
        }
      }
      tc.seeded = gains.size() == 1 ? seeded.begin().value() : seeded;
    }
  }
  tc.dims = search_dimensions(tune, "");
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

}  // namespace

TuningCandidate prepare_candidate(const TrialFactory& factory, const TuneStageSpec& tune,
                                  const ResolvedSet& current,
                                  const std::vector<std::string>& group) {
  if (tune.mode != TuneMode::kCoupled) return prepare_one_candidate(factory, tune, current, group);
  // One candidate per joint, each seeded from the controller it replaces in `current`; the
  // first point is every joint's own first point (unit coordinates are per dimension).
  TuningCandidate tc;
  tc.joints = group;
  tc.base_params = tune.candidate.params;
  tc.seeded = nlohmann::json::object();
  std::vector<double> guess;
  for (const auto& j : group) {
    TuningCandidate part = prepare_one_candidate(factory, tune, current, {j});
    tc.label += (tc.label.empty() ? "" : "+") + j;
    tc.channels.insert(tc.channels.end(), part.channels.begin(), part.channels.end());
    for (const Dimension& d : search_dimensions(tune, j + ".")) tc.dims.push_back(d);
    const auto& g = part.space.initial_guesses.front();
    guess.insert(guess.end(), g.begin(), g.end());
    tc.seeded[j] = part.seeded;
    tc.parts.push_back(std::move(part));
  }
  tc.space = SearchSpace(tc.dims);
  tc.space.initial_guesses.push_back(guess);
  return tc;
}

ResolvedController candidate_controller(const TuningCandidate& tc, const TuneStageSpec& tune,
                                        std::span<const double> physical, std::string* invalid) {
  const Schema& schema = tune.candidate.plugin_record().schema;
  ResolvedController rc;
  rc.record = &tune.candidate.plugin_record();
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

std::vector<ResolvedController> candidate_controllers(const TuningCandidate& tc,
                                                      const TuneStageSpec& tune,
                                                      std::span<const double> physical,
                                                      std::string* invalid) {
  if (tc.parts.empty()) return {candidate_controller(tc, tune, physical, invalid)};
  std::vector<ResolvedController> out;
  std::size_t first = 0;
  for (const TuningCandidate& part : tc.parts) {
    std::string why;
    out.push_back(candidate_controller(part, tune, physical.subspan(first, part.dims.size()),
                                       invalid ? &why : nullptr));
    if (!why.empty()) *invalid += part.label + ": " + why;
    first += part.dims.size();
  }
  return out;
}

void check_optimizer_fits(const Registry& registry, const ValidatedSpec& spec,
                          std::size_t stage_index, std::vector<Diagnostic>& problems) {
  const TuneStageSpec& tune = spec->study[stage_index].as<TuneStageSpec>();
  std::vector<Dimension> dims;
  if (tune.mode == TuneMode::kCoupled)
    for (const auto& j : tune.joints)
      for (const Dimension& d : search_dimensions(tune, j + ".")) dims.push_back(d);
  else
    dims = search_dimensions(tune, "");
  SearchSpace space(dims);
  // A first point, as the stage gives one (its value does not matter here).
  space.initial_guesses.emplace_back(dims.size(), 0.5);
  try {
    (void)begin_optimizer(registry, spec, stage_index, space, "check");
  } catch (const InputError& e) {
    for (const auto& d : e.diagnostics()) problems.push_back(d);
  }
}

TuneStageSummary run_tune_stage(const StageContext& ctx, StudyState& state) {
  TuneStage stage(ctx, state.sets.at(ctx.stage.as<TuneStageSpec>().from));
  TuneStageSummary out = stage.run(state);
  if (stage.failed()) state.had_failures = true;
  return out;
}

}  // namespace simtune
