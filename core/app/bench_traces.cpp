#include "bench_traces.hpp"

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>

#include "params/params_json.hpp"
#include "store/trace_csv.hpp"
#include "trial/trial.hpp"
#include "trial/trial_factories.hpp"

namespace simtune::cli {

namespace fs = std::filesystem;

std::vector<std::size_t> select_trace_cases(const Suite& suite,
                                            const std::vector<std::string>& values) {
  std::vector<std::size_t> cases;
  auto add = [&](std::size_t c) {
    if (std::find(cases.begin(), cases.end(), c) == cases.end()) cases.push_back(c);
  };
  for (const auto& v : values) {
    if (v == "none") continue;
    if (v == "all") {
      for (std::size_t c = 0; c < suite.cases.size(); ++c) add(c);
      continue;
    }
    const auto by_name = std::find_if(suite.cases.begin(), suite.cases.end(),
                                      [&](const SuiteCase& c) { return c.name == v; });
    if (by_name != suite.cases.end()) {
      add(static_cast<std::size_t>(by_name - suite.cases.begin()));
      continue;
    }
    const bool is_index = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
    if (is_index && v.size() < 10 && std::stoul(v) < suite.cases.size()) {
      add(std::stoul(v));
      continue;
    }
    throw InputError(
        {{{suite.file.string(), 0, 0},
          "--traces",
          "'" + v + "' is not a case of suite '" + suite.name +
              "'; allowed: all, none, a case index 0.." + std::to_string(suite.cases.size() - 1) +
              " or a case name as in summary.json \"cases\""}});
  }
  std::sort(cases.begin(), cases.end());
  return cases;
}

namespace {

std::string file_safe(const std::string& name) {
  std::string out;
  for (char ch : name) out += std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' ? ch : '_';
  return out;
}

// The bench's own result of (case, set, seed index 0), from its summary.
const CaseEpisodeSummary* bench_result(const BenchSummary& summary, const std::string& case_name,
                                       const std::string& set) {
  for (const auto& r : summary.results)
    if (r.case_name == case_name && r.controller_set == set && r.seed_index == 0) return &r;
  return nullptr;
}

}  // namespace

void record_bench_traces(const Suite& suite, const std::vector<BenchEntry>& entries,
                         const Registry& registry, const std::vector<std::size_t>& cases,
                         const fs::path& out_dir, const BenchSummary& summary, std::size_t jobs,
                         const ExecutorFactory& make_executor) {
  if (cases.empty()) return;
  // Every case's factory, numbered as the bench numbers them (factory i = case i), so that the
  // traced episodes go through the bench's kind of executor: --isolate and MPI ranks cover them
  // like the bench's own trials.
  const TrialFactories factories(suite_case_specs(suite), registry);
  const std::vector<const TrialFactory*> factory_ptrs = factories.pointers();
  const std::size_t n = cases.size() * entries.size();
  std::vector<TrialTask> tasks(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = i / entries.size(), s = i % entries.size();
    tasks[i].factory = cases[k];
    tasks[i].set = entries[s].set;
    tasks[i].seed = bench_episode_seed(suite, cases[k], 0);
    tasks[i].keep_trace = true;
  }
  auto executor =
      make_executor ? make_executor(factory_ptrs, jobs) : make_local_executor(factory_ptrs, jobs);
  executor->evaluate(tasks);
  static const Trace kNoTrace;  // the plant or the set could not be built

  const fs::path dir = out_dir / "traces";
  fs::create_directories(dir);
  nlohmann::json episodes = nlohmann::json::array();
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const SuiteCase& sc = suite.cases[cases[k]];
    const PlantInfo& info = factories[cases[k]].plant_info();
    nlohmann::json files = nlohmann::json::object(), outcomes = nlohmann::json::object();
    for (std::size_t s = 0; s < entries.size(); ++s) {
      const std::size_t i = k * entries.size() + s;
      const std::string& set = entries[s].set.name;
      const std::string file =
          "bench_case" + std::to_string(cases[k]) + "_" + file_safe(set) + ".csv";
      write_trace_csv(tasks[i].result.trace ? *tasks[i].result.trace : kNoTrace, dir / file);
      files[set] = file;
      const Outcome& o = tasks[i].result.outcome;
      outcomes[set] = {{"ok", o.ok},
                       {"cost", o.ok ? nlohmann::json(o.cost) : nlohmann::json(nullptr)},
                       {"reason", to_string(o.reason)},
                       {"message", o.message}};
      if (const CaseEpisodeSummary* r = bench_result(summary, sc.name, set)) {
        const bool same = r->ok == o.ok && (!o.ok || (r->cost && *r->cost == o.cost));
        if (!same)
          std::cerr << "warning: the traced episode of case " << cases[k] << " (" << sc.name
                    << "), set " << set << " gave " << outcomes[set].dump() << ", the bench gave "
                    << nlohmann::json(*r).dump()
                    << ": a plugin is not deterministic, or the bench lost that trial\n";
      }
    }
    nlohmann::json events = nlohmann::json::array();
    for (const auto& e : info.events) events.push_back({{"time", e.time}, {"label", e.label}});
    episodes.push_back({{"case", sc.name},
                        {"case_index", cases[k]},
                        {"seed_index", 0},
                        {"plant_plugin", sc.plant.plugin},
                        {"plant_parameters", to_json(sc.plant.params)},
                        {"duration", info.duration},
                        {"events", events},
                        {"traces", files},
                        {"results", outcomes}});
  }
  std::ofstream out(dir / "index.json");
  out << nlohmann::json({{"suite", suite.name}, {"episodes", episodes}}).dump(2) << '\n';
  if (!out) throw RuntimeFailure("cannot write " + (dir / "index.json").string());
}

}  // namespace simtune::cli
