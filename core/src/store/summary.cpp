#include "store/summary.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <stdexcept>
#include <system_error>

#include "simtune/error.hpp"
#include "spec/stage_kind.hpp"

namespace simtune {

using nlohmann::json;

namespace {

json number_or_null(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// A key that holds a number or null (an episode that failed, a table cell with no value).
std::optional<double> number_or_none(const json& j, const char* key) {
  const json& v = j.at(key);
  if (v.is_null()) return std::nullopt;
  return v.get<double>();
}

// A limit written as null: JSON has no infinity (nlohmann::json writes it as null). Read back as
// NaN, which is written as null again.
double number_or_nan(const json& v) { return v.is_null() ? std::nan("") : v.get<double>(); }

template <class T>
void put_optional(json& j, const char* key, const std::optional<T>& v) {
  if (v) j[key] = *v;
}

template <class T>
void get_optional(const json& j, const char* key, std::optional<T>& v) {
  if (j.contains(key))
    v = j.at(key).get<T>();
  else
    v.reset();
}

// The keys of `j` that are none of `known`: a table's metric columns.
std::map<std::string, double> other_numbers(const json& j,
                                            std::initializer_list<const char*> known) {
  std::map<std::string, double> out;
  for (const auto& [k, v] : j.items()) {
    bool is_known = false;
    for (const char* name : known) is_known = is_known || k == name;
    if (!is_known) out[k] = number_or_nan(v);
  }
  return out;
}

void require(const json& j, const char* kind) {
  const std::string found = j.at("kind").get<std::string>();
  const int version = j.at("summary_version").get<int>();
  if (found != kind || version != kSummaryVersion)
    throw RuntimeFailure("a summary of kind '" + found + "', version " + std::to_string(version) +
                         "; expected '" + kind + "', version " + std::to_string(kSummaryVersion));
}

void write_summary_json(const std::filesystem::path& dir, const json& summary) {
  const std::filesystem::path tmp = dir / "summary.json.tmp";
  const std::filesystem::path file = dir / "summary.json";
  {
    errno = 0;
    std::ofstream out(tmp);
    out << summary.dump(2, ' ', false, json::error_handler_t::replace) << '\n';
    out.close();
    if (!out) {
      // The system's reason: "File too large" past a file-size limit, "No space left on device".
      const int error = errno;
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw RuntimeFailure("cannot write " + tmp.string() +
                           (error != 0 ? std::string(": ") + std::strerror(error) : std::string()) +
                           "; " + file.string() + " is left as it was");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw RuntimeFailure("cannot replace " + file.string() + ": " + ec.message());
}

}  // namespace

// ---- episodes -------------------------------------------------------------------------------

EpisodeSummary EpisodeSummary::of(const TrialRecord& r) {
  EpisodeSummary e;
  e.ok = r.ok;
  if (r.ok) e.cost = r.cost;
  e.reason = to_string(r.reason);
  e.message = r.message;
  e.metrics = r.metrics;
  return e;
}

void to_json(json& j, const EpisodeSummary& e) {
  j = {{"ok", e.ok},
       {"cost", number_or_null(e.cost)},
       {"reason", e.reason},
       {"message", e.message},
       {"metrics", e.metrics}};
}

void from_json(const json& j, EpisodeSummary& e) {
  e.ok = j.at("ok").get<bool>();
  e.cost = number_or_none(j, "cost");
  e.reason = j.at("reason").get<std::string>();
  e.message = j.at("message").get<std::string>();
  e.metrics = j.at("metrics");
}

CaseEpisodeSummary CaseEpisodeSummary::of(const TrialRecord& r, std::int64_t seed_index,
                                          std::optional<std::string> role) {
  CaseEpisodeSummary e;
  e.case_name = r.case_name;
  e.role = std::move(role);
  e.seed_index = seed_index;
  e.controller_set = r.controller_set;
  e.ok = r.ok;
  if (r.ok) e.cost = r.cost;
  e.reason = to_string(r.reason);
  e.message = r.message;
  return e;
}

void to_json(json& j, const CaseEpisodeSummary& e) {
  j = {
      {"case", e.case_name}, {"seed_index", e.seed_index},     {"controller_set", e.controller_set},
      {"ok", e.ok},          {"cost", number_or_null(e.cost)}, {"reason", e.reason},
      {"message", e.message}};
  put_optional(j, "role", e.role);
}

void from_json(const json& j, CaseEpisodeSummary& e) {
  e.case_name = j.at("case").get<std::string>();
  get_optional(j, "role", e.role);
  e.seed_index = j.at("seed_index").get<std::int64_t>();
  e.controller_set = j.at("controller_set").get<std::string>();
  e.ok = j.at("ok").get<bool>();
  e.cost = number_or_none(j, "cost");
  e.reason = j.at("reason").get<std::string>();
  e.message = j.at("message").get<std::string>();
}

// ---- sets and components --------------------------------------------------------------------

void to_json(json& j, const SetMemberSummary& m) {
  j = {{"plugin", m.plugin}, {"joints", m.joints}, {"parameters", m.parameters}};
  if (!m.calibration.is_null()) j["calibration"] = m.calibration;
}

void from_json(const json& j, SetMemberSummary& m) {
  m.plugin = j.at("plugin").get<std::string>();
  m.joints = j.at("joints").get<std::vector<std::string>>();
  m.parameters = j.at("parameters");
  m.calibration = j.value("calibration", json());
}

SetsSummary sets_of_summary(const json& summary) { return summary.at("sets").get<SetsSummary>(); }

void to_json(json& j, const ComponentSummary& c) {
  j = {{"plugin", c.plugin}, {"parameters", c.parameters}};
}

void from_json(const json& j, ComponentSummary& c) {
  c.plugin = j.at("plugin").get<std::string>();
  c.parameters = j.at("parameters");
}

void to_json(json& j, const ChannelSummary& c) {
  j = {{"name", c.name},
       {"effort_limit", c.effort_limit},
       {"position_min", c.position_min},
       {"position_max", c.position_max}};
}

void from_json(const json& j, ChannelSummary& c) {
  c.name = j.at("name").get<std::string>();
  c.effort_limit = number_or_nan(j.at("effort_limit"));
  c.position_min = number_or_nan(j.at("position_min"));
  c.position_max = number_or_nan(j.at("position_max"));
}

void to_json(json& j, const EventSummary& e) { j = {{"time", e.time}, {"label", e.label}}; }

void from_json(const json& j, EventSummary& e) {
  e.time = j.at("time").get<double>();
  e.label = j.at("label").get<std::string>();
}

void to_json(json& j, const PlantSummary& p) {
  j = {{"plugin", p.plugin},     {"parameters", p.parameters},
       {"channels", p.channels}, {"control_period", p.control_period},
       {"duration", p.duration}, {"events", p.events}};
}

void from_json(const json& j, PlantSummary& p) {
  p.plugin = j.at("plugin").get<std::string>();
  p.parameters = j.at("parameters");
  p.channels = j.at("channels").get<std::vector<ChannelSummary>>();
  p.control_period = j.at("control_period").get<double>();
  p.duration = j.at("duration").get<double>();
  p.events = j.at("events").get<std::vector<EventSummary>>();
}

// ---- calibrate stages -----------------------------------------------------------------------

void to_json(json& j, const CalibrationSummary& c) {
  j = {{"member", c.member},         {"plugin", c.plugin},     {"report", c.report},
       {"parameters", c.parameters}, {"episodes", c.episodes}, {"wall_seconds", c.wall_seconds}};
}

void from_json(const json& j, CalibrationSummary& c) {
  c.member = j.at("member").get<std::size_t>();
  c.plugin = j.at("plugin").get<std::string>();
  c.report = j.at("report");
  c.parameters = j.at("parameters");
  c.episodes = j.at("episodes").get<std::int64_t>();
  c.wall_seconds = j.at("wall_seconds").get<double>();
}

void to_json(json& j, const CalibrateStageSummary& s) {
  j = {{"controllers", s.controllers}, {"results", s.results}};
}

void from_json(const json& j, CalibrateStageSummary& s) {
  s.controllers = j.at("controllers").get<std::vector<std::string>>();
  s.results = j.at("results").get<std::map<std::string, std::vector<CalibrationSummary>>>();
}

// ---- tune stages ----------------------------------------------------------------------------

void to_json(json& j, const TuneCasesSummary& c) {
  j = {{"names", c.names},
       {"episodes_per_candidate", c.episodes_per_candidate},
       {"aggregate", c.aggregate},
       {"failed_case", c.failed_case ? json(*c.failed_case) : json("fails the candidate")}};
  put_optional(j, "alpha", c.alpha);
}

void from_json(const json& j, TuneCasesSummary& c) {
  c.names = j.at("names").get<std::vector<std::string>>();
  c.episodes_per_candidate = j.at("episodes_per_candidate").get<std::size_t>();
  c.aggregate = j.at("aggregate").get<std::string>();
  get_optional(j, "alpha", c.alpha);
  const json& failed = j.at("failed_case");
  c.failed_case = failed.is_number() ? std::optional<double>(failed.get<double>()) : std::nullopt;
}

void to_json(json& j, const TunedGroupSummary& g) {
  json history = json::array();
  for (const auto& h : g.history) history.push_back(number_or_null(h));
  j = {{"joint", g.joint},       {"trials", g.trials},
       {"failures", g.failures}, {"seeded_from", g.seeded_from},
       {"history", history},     {"best_cost", number_or_null(g.best_cost)}};
  if (g.best_trial) {  // a feasible point was found: the best one, searched values and all
    j["best_trial"] = *g.best_trial;
    j["best_parameters"] = g.best_parameters;
    j["parameters"] = g.parameters;
  }
  put_optional(j, "coupled_joints", g.coupled_joints);
  put_optional(j, "note", g.note);
}

void from_json(const json& j, TunedGroupSummary& g) {
  g.joint = j.at("joint").get<std::string>();
  g.trials = j.at("trials").get<std::int64_t>();
  g.failures = j.at("failures").get<std::int64_t>();
  g.seeded_from = j.at("seeded_from");
  g.history.clear();
  for (const auto& h : j.at("history"))
    g.history.push_back(h.is_null() ? std::nullopt : std::optional<double>(h.get<double>()));
  g.best_cost = number_or_none(j, "best_cost");
  get_optional(j, "best_trial", g.best_trial);
  if (g.best_trial) {
    g.best_parameters = j.at("best_parameters").get<std::map<std::string, double>>();
    g.parameters = j.at("parameters");
  }
  get_optional(j, "coupled_joints", g.coupled_joints);
  get_optional(j, "note", g.note);
}

void to_json(json& j, const TuneStageSummary& s) {
  j = {{"from", s.from},
       {"as", s.as},
       {"candidate", s.candidate},
       {"optimizer", s.optimizer},
       {"evaluations", s.evaluations},
       {"joints", s.joints},
       {"wall_seconds", s.wall_seconds}};
  put_optional(j, "cases", s.cases);
}

void from_json(const json& j, TuneStageSummary& s) {
  s.from = j.at("from").get<std::string>();
  s.as = j.at("as").get<std::string>();
  s.candidate = j.at("candidate").get<std::string>();
  s.optimizer = j.at("optimizer").get<std::string>();
  s.evaluations = j.at("evaluations").get<std::int64_t>();
  get_optional(j, "cases", s.cases);
  s.joints = j.at("joints").get<std::vector<TunedGroupSummary>>();
  s.wall_seconds = j.at("wall_seconds").get<double>();
}

// ---- compare stages -------------------------------------------------------------------------

void to_json(json& j, const CaseTableRow& r) {
  j = {{"controller_set", r.controller_set},
       {"episodes", r.episodes},
       {"failures", r.failures},
       {"cost_mean", number_or_null(r.cost_mean)},
       {"cost_median", number_or_null(r.cost_median)},
       {"cost_worst", number_or_null(r.cost_worst)}};
  for (const auto& [k, v] : r.metric_means) j[k] = v;
  put_optional(j, "cost_change_vs_baseline", r.cost_change_vs_baseline);
  put_optional(j, "wins", r.wins);
  put_optional(j, "losses", r.losses);
  put_optional(j, "ties", r.ties);
}

void from_json(const json& j, CaseTableRow& r) {
  r.controller_set = j.at("controller_set").get<std::string>();
  r.episodes = j.at("episodes").get<std::int64_t>();
  r.failures = j.at("failures").get<std::int64_t>();
  r.cost_mean = number_or_none(j, "cost_mean");
  r.cost_median = number_or_none(j, "cost_median");
  r.cost_worst = number_or_none(j, "cost_worst");
  get_optional(j, "cost_change_vs_baseline", r.cost_change_vs_baseline);
  get_optional(j, "wins", r.wins);
  get_optional(j, "losses", r.losses);
  get_optional(j, "ties", r.ties);
  r.metric_means =
      other_numbers(j, {"controller_set", "episodes", "failures", "cost_mean", "cost_median",
                        "cost_worst", "cost_change_vs_baseline", "wins", "losses", "ties"});
}

void to_json(json& j, const CompareCasesSummary& c) {
  j = {{"baseline", c.baseline}, {"names", c.names}, {"tables", c.tables}, {"results", c.results}};
}

void from_json(const json& j, CompareCasesSummary& c) {
  c.baseline = j.at("baseline").get<std::string>();
  c.names = j.at("names").get<std::map<std::string, std::vector<std::string>>>();
  c.tables = j.at("tables").get<std::map<std::string, std::vector<CaseTableRow>>>();
  c.results = j.at("results").get<std::vector<CaseEpisodeSummary>>();
}

void to_json(json& j, const CompareStageSummary& s) {
  j = {{"controllers", s.controllers}, {"results", s.results}, {"wall_seconds", s.wall_seconds}};
  put_optional(j, "cases", s.cases);
}

void from_json(const json& j, CompareStageSummary& s) {
  s.controllers = j.at("controllers").get<std::vector<std::string>>();
  s.results = j.at("results").get<std::map<std::string, EpisodeSummary>>();
  get_optional(j, "cases", s.cases);
  s.wall_seconds = j.at("wall_seconds").get<double>();
}

// ---- stages and runs ------------------------------------------------------------------------

// A stage's body is written and read by its kind (spec/stage_kind.hpp), so that summary.json's
// reader knows every kind the table knows, registered ones included.
void to_json(json& j, const StageResult& s) {
  if (!s.body.has_value()) {
    j = {{"failed", true}, {"error", s.error.value_or("")}};
  } else {
    const StageKind* kind = find_stage_kind(s.stage);
    if (!kind)
      throw std::logic_error("summary: stage " + std::to_string(s.index) + " is of unknown kind '" +
                             s.stage + "'");
    j = kind->summary_to_json(s.body);
  }
  j["index"] = s.index;
  j["stage"] = s.stage;
}

void from_json(const json& j, StageResult& s) {
  s.index = j.at("index").get<std::size_t>();
  s.stage = j.at("stage").get<std::string>();
  s.error.reset();
  s.body.reset();
  if (j.value("failed", false)) {
    s.error = j.at("error").get<std::string>();
  } else if (const StageKind* kind = find_stage_kind(s.stage)) {
    s.body = kind->summary_from_json(j);
  } else {
    throw RuntimeFailure("summary.json: stage " + std::to_string(s.index) +
                         " is of unknown kind '" + s.stage + "'");
  }
}

void to_json(json& j, const RunSummary& s) {
  j = {{"kind", "run"},
       {"summary_version", kSummaryVersion},
       {"name", s.name},
       {"description", s.description},
       {"spec_file", s.spec_file},
       {"spec_hash", s.spec_hash},
       {"seed", s.seed},
       {"simtune_version", s.simtune_version},
       {"abi_version", s.abi_version},
       {"plant", s.plant},
       {"objective", s.objective},
       {"stages", s.stages},
       {"compare", s.compare},
       {"sets", s.sets},
       {"trials", s.trials},
       {"wall_seconds", s.wall_seconds}};
  put_optional(j, "failed", s.failed);
  put_optional(j, "calibration_episodes", s.calibration_episodes);
}

void from_json(const json& j, RunSummary& s) {
  require(j, "run");
  s.name = j.at("name").get<std::string>();
  s.description = j.at("description").get<std::string>();
  s.spec_file = j.at("spec_file").get<std::string>();
  s.spec_hash = j.at("spec_hash").get<std::string>();
  s.seed = j.at("seed").get<std::uint64_t>();
  s.simtune_version = j.at("simtune_version").get<std::string>();
  s.abi_version = j.at("abi_version").get<int>();
  s.plant = j.at("plant").get<PlantSummary>();
  s.objective = j.at("objective").get<ComponentSummary>();
  s.stages = j.at("stages").get<std::vector<StageResult>>();
  s.compare = j.at("compare").get<std::map<std::string, EpisodeSummary>>();
  s.sets = sets_of_summary(j);
  s.trials = j.at("trials").get<std::int64_t>();
  s.wall_seconds = j.at("wall_seconds").get<double>();
  get_optional(j, "failed", s.failed);
  get_optional(j, "calibration_episodes", s.calibration_episodes);
}

// ---- benches --------------------------------------------------------------------------------

void to_json(json& j, const BenchTableRow& r) {
  j = {{"controller_set", r.controller_set},
       {"origin", r.origin},
       {"trials", r.trials},
       {"failures", r.failures},
       {"cost_mean", number_or_null(r.cost_mean)},
       {"cost_median", number_or_null(r.cost_median)},
       {"cost_worst", number_or_null(r.cost_worst)}};
  for (const auto& [k, v] : r.metrics) j[k] = v;
  put_optional(j, "cost_change_vs_baseline", r.cost_change_vs_baseline);
}

void from_json(const json& j, BenchTableRow& r) {
  r.controller_set = j.at("controller_set").get<std::string>();
  r.origin = j.at("origin").get<std::string>();
  r.trials = j.at("trials").get<std::int64_t>();
  r.failures = j.at("failures").get<std::int64_t>();
  r.cost_mean = number_or_none(j, "cost_mean");
  r.cost_median = number_or_none(j, "cost_median");
  r.cost_worst = number_or_none(j, "cost_worst");
  get_optional(j, "cost_change_vs_baseline", r.cost_change_vs_baseline);
  r.metrics = other_numbers(j, {"controller_set", "origin", "trials", "failures", "cost_mean",
                                "cost_median", "cost_worst", "cost_change_vs_baseline"});
}

void to_json(json& j, const BenchCaseSummary& c) {
  j = {{"name", c.name}, {"overrides", c.overrides}};
}

void from_json(const json& j, BenchCaseSummary& c) {
  c.name = j.at("name").get<std::string>();
  c.overrides = j.at("overrides").get<std::map<std::string, std::string>>();
}

void to_json(json& j, const BenchPlantSummary& p) {
  json channels = json::array();
  for (const auto& c : p.channels)
    channels.push_back({{"name", c.name}, {"effort_limit", c.effort_limit}});
  j = {{"plugin", p.plugin}, {"channels", channels}};
}

void from_json(const json& j, BenchPlantSummary& p) {
  p.plugin = j.at("plugin").get<std::string>();
  p.channels.clear();
  for (const auto& c : j.at("channels")) {
    ChannelSummary& channel = p.channels.emplace_back();
    channel.name = c.at("name").get<std::string>();
    channel.effort_limit = number_or_nan(c.at("effort_limit"));
  }
}

void to_json(json& j, const BenchSummary& s) {
  j = {{"kind", "bench"},
       {"summary_version", kSummaryVersion},
       {"name", s.name},
       {"description", s.description},
       {"suite_file", s.suite_file},
       {"spec_hash", s.spec_hash},
       {"seed", s.seed},
       {"seeds", s.seeds},
       {"simtune_version", s.simtune_version},
       {"plant", s.plant},
       {"objective", s.objective},
       {"baseline", s.baseline},
       {"cases", s.cases},
       {"table", s.table},
       {"results", s.results},
       {"sets", s.sets},
       {"trials", s.trials},
       {"jobs", s.jobs},
       {"wall_seconds", s.wall_seconds}};
}

void from_json(const json& j, BenchSummary& s) {
  require(j, "bench");
  s.name = j.at("name").get<std::string>();
  s.description = j.at("description").get<std::string>();
  s.suite_file = j.at("suite_file").get<std::string>();
  s.spec_hash = j.at("spec_hash").get<std::string>();
  s.seed = j.at("seed").get<std::uint64_t>();
  s.seeds = j.at("seeds").get<std::int64_t>();
  s.simtune_version = j.at("simtune_version").get<std::string>();
  s.plant = j.at("plant").get<BenchPlantSummary>();
  s.objective = j.at("objective").get<ComponentSummary>();
  s.baseline = j.at("baseline").get<std::string>();
  s.cases = j.at("cases").get<std::vector<BenchCaseSummary>>();
  s.table = j.at("table").get<std::vector<BenchTableRow>>();
  s.results = j.at("results").get<std::vector<CaseEpisodeSummary>>();
  s.sets = sets_of_summary(j);
  s.trials = j.at("trials").get<std::int64_t>();
  s.jobs = j.at("jobs").get<std::size_t>();
  s.wall_seconds = j.at("wall_seconds").get<double>();
}

void write_summary(const std::filesystem::path& dir, const RunSummary& summary) {
  write_summary_json(dir, summary);
}

void write_summary(const std::filesystem::path& dir, const BenchSummary& summary) {
  write_summary_json(dir, summary);
}

}  // namespace simtune
