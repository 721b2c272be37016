// bench_optimizers: runs optimisers on Problems for S seeds x N evaluations and reports, per
// (optimiser, problem), the best cost found at 10, 20 and 30 evaluations (median and quartiles
// over seeds) as simple regret (best minus the problem's known minimum) when the problem knows
// its minimum, and the median optimiser overhead per iteration (ask + tell, evaluation excluded)
// with the overhead of the last iteration separately (the one with the most points in the model).
// --per-seed FILE writes every seed's result at every checkpoint (CSV or JSON) for significance
// tests (bench/optimizers/compare_optimizers.py).
//
// Optimisers and problems are plugins, made through the public study API (simtune/study_api.hpp:
// Plugins::make_optimizer, make_problem) as `simtune` finds them (--plugin-path,
// SIMTUNE_PLUGIN_PATH, then the plugin folder next to libsimtune), so a third-party optimiser or
// Problem is benchmarked exactly like the built-in ones:
//
//   bench_optimizers [--json] [--per-seed FILE.csv|FILE.json] [--seeds S] [--first-seed K]
//                    [--evaluations N] [--batch Q] [--plugin-path DIR ...]
//                    [--allow-unsafe-plugins]
//                    [--optimizers gp_ei,gp_hybrid,...] [--optimizer PLUGIN[:key=value,...] ...]
//                    [--problems branin,hartmann6,...] [--problem PLUGIN[:key=value,...] ...]
//                    [--gp KEY=VALUE ...]   (override a gp_ei / gp_hybrid parameter)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "simtune/error.hpp"
#include "simtune/optimizer.hpp"
#include "simtune/study_api.hpp"

namespace {

using simtune::Optimizer;
using simtune::Problem;
using simtune::api::Plugins;

using Settings = std::vector<std::pair<std::string, std::string>>;

// An optimiser of the table: its label, its plugin and its settings.
struct OptimizerConfig {
  std::string name;
  std::string plugin;
  Settings settings;
};

// Short names for the shipped optimisers' usual configurations (the nlopt methods are one
// plugin); any other plugin or setting is named with --optimizer PLUGIN:key=value.
std::vector<OptimizerConfig> known_optimizers() {
  return {{"gp_ei", "gp_ei", {}},
          // The paper's GP-EI (bench/specs/paper.yaml): squared-exponential ARD kernel.
          {"gp_ei_paper", "gp_ei", {{"kernel", "se_ard"}}},
          {"gp_hybrid", "gp_hybrid", {}},
          {"random_search", "random_search", {}},
          {"sobol", "sobol", {}},
          {"nlopt_bobyqa", "nlopt", {{"method", "bobyqa"}}},
          {"nlopt_neldermead", "nlopt", {{"method", "neldermead"}}},
          {"nlopt_cobyla", "nlopt", {{"method", "cobyla"}}},
          {"nlopt_sbplx", "nlopt", {{"method", "sbplx"}}}};
}

std::string settings_text(const Settings& settings) {
  std::string out;
  for (const auto& [k, v] : settings) out += (out.empty() ? "" : ",") + k + "=" + v;
  return out;
}

// "PLUGIN:key=value,..." -> {PLUGIN, "key=value,..."}; the API reads and validates the settings.
std::pair<std::string, std::string> split_argument(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return {text, ""};
  return {text.substr(0, colon), text.substr(colon + 1)};
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// The names and kinds of every discovered plugin.
bool is_plugin_of_kind(const Plugins& plugins, const std::string& name, const std::string& kind) {
  for (const auto& p : plugins.list())
    if (p.at("name") == name && p.at("kind") == kind) return true;
  return false;
}

// A name without parameters is a Problem plugin when one has that name, else a synthetic
// function: "branin" is synthetic:function=branin.
std::string problem_argument(const Plugins& plugins, const std::string& name) {
  if (name.find(':') != std::string::npos || is_plugin_of_kind(plugins, name, "problem"))
    return name;
  return "synthetic:function=" + name;
}

std::string problem_label(const std::string& argument) {
  const std::string prefix = "synthetic:function=";
  if (argument.rfind(prefix, 0) == 0 && argument.find(',') == std::string::npos)
    return argument.substr(prefix.size());
  return argument;
}

double quantile(std::vector<double> values, double q) {  // linear interpolation (type 7)
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

struct ProblemCase {
  std::string label;
  std::shared_ptr<Problem> problem;
  std::optional<double> minimum;
};

struct ChosenOptimizer {
  std::string name;
  std::string plugin;
  std::string settings;  // "key=value,..." as given to the plugin
};

// One seed's run: the best cost at every checkpoint, its failed trials, and its overheads.
struct SeedResult {
  std::uint64_t seed = 0;
  std::vector<double> best;           // [checkpoint], inf when nothing succeeded yet
  std::vector<std::size_t> failures;  // [checkpoint], failed trials so far
  std::vector<double> overhead_ms;    // every iteration
  double last_overhead_ms = 0;        // the last iteration
};

SeedResult run_seed(const Plugins& plugins, const ChosenOptimizer& chosen, Problem& problem,
                    std::uint64_t seed, std::size_t evaluations, std::size_t batch,
                    const std::vector<std::size_t>& checkpoints) {
  SeedResult result;
  result.seed = seed;
  // Process CPU time (every thread: NLopt's methods run on a worker thread), so that the overhead
  // does not depend on how busy the machine is.
  auto cpu_now = [] {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
  };
  const std::string argument =
      chosen.settings.empty() ? chosen.plugin : chosen.plugin + ":" + chosen.settings;
  const std::shared_ptr<Optimizer> optimizer = plugins.make_optimizer(argument, "--optimizer");
  optimizer->begin(problem.space(), evaluations, seed);
  double best = INFINITY;
  std::size_t done = 0, failures = 0;
  while (done < evaluations) {
    const std::size_t q = std::min(batch, evaluations - done);
    const double t0 = cpu_now();
    const auto points =
        q == 1 ? std::vector<std::vector<double>>{optimizer->ask()} : optimizer->ask_batch(q);
    double spent = cpu_now() - t0;
    for (const auto& u : points) {
      const auto outcome = problem.evaluate(problem.space().to_physical(u));
      const double t1 = cpu_now();
      optimizer->tell(u, outcome);
      spent += cpu_now() - t1;
      if (outcome.ok && std::isfinite(outcome.cost))
        best = std::min(best, outcome.cost);
      else
        ++failures;
      ++done;
      for (std::size_t checkpoint : checkpoints)
        if (checkpoint == done) {
          result.best.push_back(best);
          result.failures.push_back(failures);
        }
    }
    // Overhead per evaluated point, so that batch and sequential runs compare directly.
    const double per_point = spent / static_cast<double>(points.size());
    for (std::size_t j = 0; j < points.size(); ++j) result.overhead_ms.push_back(per_point);
    result.last_overhead_ms = per_point;
  }
  return result;
}

int fail(const std::string& message) {
  std::cerr << "bench_optimizers: " << message << "\n";
  return 2;
}

int fail(const simtune::InputError& e) {
  for (const auto& d : e.diagnostics()) std::cerr << "error: " << d.str() << "\n";
  return 2;
}

// A CSV field, quoted when it holds a separator or a quote (problem arguments hold commas).
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// The per-seed rows, one per (problem, optimiser, seed, checkpoint).
struct PerSeedRow {
  std::string problem, optimizer, plugin, settings;
  std::uint64_t seed;
  std::size_t evaluations;
  double best_cost;
  std::optional<double> known_minimum;
  std::size_t failures;
  double overhead_ms;
};

void write_per_seed(const std::string& file, const std::vector<PerSeedRow>& rows) {
  std::ofstream out(file);
  if (!out) throw std::runtime_error("cannot write " + file);
  const bool json = file.size() >= 5 && file.compare(file.size() - 5, 5, ".json") == 0;
  if (json) {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& r : rows) {
      nlohmann::json j{{"problem", r.problem},    {"optimizer", r.optimizer},
                       {"plugin", r.plugin},      {"settings", r.settings},
                       {"seed", r.seed},          {"evaluations", r.evaluations},
                       {"failures", r.failures},  {"overhead_ms", r.overhead_ms},
                       {"best_cost", nullptr},    {"regret", nullptr},
                       {"known_minimum", nullptr}};
      // No success yet: null, not inf (JSON has no infinity).
      if (std::isfinite(r.best_cost)) j["best_cost"] = r.best_cost;
      if (r.known_minimum) {
        j["known_minimum"] = *r.known_minimum;
        if (std::isfinite(r.best_cost)) j["regret"] = r.best_cost - *r.known_minimum;
      }
      all.push_back(j);
    }
    out << all.dump(1) << "\n";
    return;
  }
  out << "problem,optimizer,plugin,settings,seed,evaluations,best_cost,regret,known_minimum,"
         "failures,overhead_ms\n";
  for (const auto& r : rows) {
    const bool found = std::isfinite(r.best_cost);
    out << csv_field(r.problem) << ',' << csv_field(r.optimizer) << ',' << csv_field(r.plugin)
        << ',' << csv_field(r.settings) << ',' << r.seed << ',' << r.evaluations << ','
        << (found ? number_text(r.best_cost) : "") << ','
        << (found && r.known_minimum ? number_text(r.best_cost - *r.known_minimum) : "") << ','
        << (r.known_minimum ? number_text(*r.known_minimum) : "") << ',' << r.failures << ','
        << number_text(r.overhead_ms) << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  std::size_t seeds = 20, evaluations = 30, batch = 1;
  std::uint64_t first_seed = 1;
  std::string per_seed_file;
  std::vector<std::string> optimizer_names, optimizer_texts, problem_texts;
  Settings gp_overrides;
  simtune::api::PluginSearch search;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
        return argv[++i];
      };
      if (arg == "--json")
        json = true;
      else if (arg == "--per-seed")
        per_seed_file = value();
      else if (arg == "--seeds")
        seeds = std::stoul(value());
      else if (arg == "--first-seed")
        first_seed = std::stoull(value());
      else if (arg == "--evaluations")
        evaluations = std::stoul(value());
      else if (arg == "--batch")
        batch = std::stoul(value());
      else if (arg == "--optimizers")
        for (const auto& o : split(value())) optimizer_names.push_back(o);
      else if (arg == "--optimizer")
        optimizer_texts.push_back(value());
      else if (arg == "--problems")
        for (const auto& p : split(value())) problem_texts.push_back(p);
      else if (arg == "--problem")
        problem_texts.push_back(value());
      else if (arg == "--plugin-path")
        search.paths.push_back(value());
      else if (arg == "--allow-unsafe-plugins")
        search.allow_unsafe = true;
      else if (arg == "--gp") {
        const std::string text = value();
        const auto eq = text.find('=');
        if (eq == std::string::npos || eq == 0)
          throw std::invalid_argument("--gp expects KEY=VALUE, got " + text);
        gp_overrides.emplace_back(text.substr(0, eq), text.substr(eq + 1));
      } else if (arg == "--help" || arg == "-h") {
        std::cout
            << "usage: bench_optimizers [--json] [--per-seed FILE.csv|FILE.json] [--seeds S]\n"
               "         [--first-seed K] [--evaluations N] [--batch Q] [--plugin-path DIR]...\n"
               "         [--allow-unsafe-plugins] [--optimizers a,b]\n"
               "         [--optimizer PLUGIN[:k=v,...]]... [--problems f,g]\n"
               "         [--problem PLUGIN[:k=v,...]]... [--gp KEY=VALUE]...\n"
               "--optimizers takes short names: gp_ei, gp_ei_paper (kernel se_ard), gp_hybrid,\n"
               "random_search, sobol, nlopt_bobyqa, nlopt_neldermead, nlopt_cobyla, nlopt_sbplx,\n"
               "or optimizer plugins without settings; --optimizer any optimizer plugin with its\n"
               "settings (e.g. nlopt:method=sbplx,xtol=1e-6). --problems takes synthetic\n"
               "function names; --problem any Problem plugin with its parameters (e.g.\n"
               "synthetic:function=levy10). --per-seed writes one row per problem, optimizer,\n"
               "seed and checkpoint.\n";
        return 0;
      } else {
        throw std::invalid_argument("unknown option " + arg);
      }
    }
    if (seeds == 0 || evaluations == 0 || batch == 0)
      throw std::invalid_argument("seeds, evaluations and batch must be >= 1");
  } catch (const std::exception& e) {
    return fail(e.what());
  }

  const Plugins plugins(search);

  // Optimisers: the short names, then --optimizer arguments; each one built once here so that an
  // unknown plugin or a bad setting is reported before anything runs.
  std::vector<ChosenOptimizer> optimizers;
  const auto known = known_optimizers();
  for (const auto& o : optimizer_names)
    if (std::none_of(known.begin(), known.end(), [&](const auto& c) { return c.name == o; }) &&
        !is_plugin_of_kind(plugins, o, "optimizer")) {
      std::string names;
      for (const auto& c : known) names += (names.empty() ? "" : ", ") + c.name;
      return fail("unknown optimizer '" + o + "'; known: " + names +
                  ", or an optimizer plugin (simtune plugins; with settings: --optimizer)");
    }
  for (const auto& [key, v] : gp_overrides) {
    bool used = false;
    for (const char* gp : {"gp_ei", "gp_hybrid"}) {
      if (!is_plugin_of_kind(plugins, gp, "optimizer")) continue;
      for (const auto& p : plugins.describe(gp).at("parameters"))
        if (p.at("name") == key) used = true;
    }
    if (!used)
      return fail("--gp " + key + "=" + v + ": neither gp_ei nor gp_hybrid has '" + key + "'");
  }
  auto has_parameter = [&](const std::string& plugin, const std::string& key) {
    for (const auto& p : plugins.describe(plugin).at("parameters"))
      if (p.at("name") == key) return true;
    return false;
  };
  try {
    const bool all = optimizer_names.empty() && optimizer_texts.empty();
    for (const auto& config : known) {
      if (!all && std::find(optimizer_names.begin(), optimizer_names.end(), config.name) ==
                      optimizer_names.end())
        continue;
      auto settings = config.settings;
      if (config.plugin == "gp_ei" || config.plugin == "gp_hybrid")
        for (const auto& kv : gp_overrides) {
          if (!has_parameter(config.plugin, kv.first)) continue;
          std::erase_if(settings, [&](const auto& s) { return s.first == kv.first; });
          settings.push_back(kv);
        }
      optimizers.push_back({config.name, config.plugin, settings_text(settings)});
    }
    for (const auto& o : optimizer_names)
      if (std::none_of(known.begin(), known.end(), [&](const auto& c) { return c.name == o; }))
        optimizers.push_back({o, o, ""});
    for (const auto& text : optimizer_texts) {
      const auto [plugin, settings] = split_argument(text);
      optimizers.push_back({text, plugin, settings});
    }
    for (const auto& o : optimizers)
      static_cast<void>(
          plugins.make_optimizer(o.settings.empty() ? o.plugin : o.plugin + ":" + o.settings,
                                 "optimizer(" + o.name + ")"));
  } catch (const simtune::InputError& e) {
    return fail(e);
  } catch (const std::exception& e) {
    return fail(e.what());
  }

  // Problems: every synthetic function unless some are named.
  if (problem_texts.empty()) {
    try {
      for (const auto& p : plugins.describe("synthetic").at("parameters"))
        if (p.at("name") == "function")
          for (const auto& name : p.at("allowed")) problem_texts.push_back(name);
    } catch (const simtune::InputError&) {
      return fail("no Problem named 'synthetic' found; check --plugin-path");
    }
  }
  std::vector<ProblemCase> problems;
  for (const auto& text : problem_texts) {
    const std::string argument = problem_argument(plugins, text);
    try {
      auto problem = plugins.make_problem(argument, "--problem");
      const auto minimum = problem->known_minimum();
      problems.push_back({problem_label(argument), std::move(problem), minimum});
    } catch (const simtune::InputError& e) {
      return fail(e);
    } catch (const std::exception& e) {
      return fail("problem '" + text + "' could not be built: " + e.what());
    }
  }

  std::vector<std::size_t> checkpoints;
  for (std::size_t c : {10, 20, 30})
    if (c <= evaluations) checkpoints.push_back(c);
  if (checkpoints.empty() || checkpoints.back() != evaluations) checkpoints.push_back(evaluations);

  nlohmann::json out = nlohmann::json::array();
  std::vector<PerSeedRow> per_seed;
  if (!json) {
    std::printf(
        "%zu seeds x %zu evaluations (batch %zu); median [q25, q75] over seeds of the "
        "simple regret (best - known minimum), or of the best cost (*) when the problem "
        "has no known minimum\n\n",
        seeds, evaluations, batch);
    std::printf("| %-17s | %-20s |", "optimizer", "problem");
    for (auto c : checkpoints) std::printf(" @%-26zu |", c);
    std::printf(" overhead ms/iter | at last iter |\n|---|---|");
    for (std::size_t c = 0; c < checkpoints.size(); ++c) std::printf("---|");
    std::printf("---|---|\n");
  }
  for (auto& p : problems) {
    for (const auto& o : optimizers) {
      std::vector<SeedResult> runs;
      try {
        for (std::size_t s = 0; s < seeds; ++s)
          runs.push_back(
              run_seed(plugins, o, *p.problem, first_seed + s, evaluations, batch, checkpoints));
      } catch (const std::exception& e) {
        return fail(o.name + " on " + p.label + ": " + e.what());
      }
      std::vector<std::vector<double>> best(checkpoints.size());
      std::vector<double> overhead, last_overhead;
      std::size_t failures = 0;
      for (const auto& r : runs) {
        for (std::size_t c = 0; c < checkpoints.size(); ++c) {
          best[c].push_back(r.best[c]);
          per_seed.push_back({p.label, o.name, o.plugin, o.settings, r.seed, checkpoints[c],
                              r.best[c], p.minimum, r.failures[c], quantile(r.overhead_ms, 0.5)});
        }
        overhead.insert(overhead.end(), r.overhead_ms.begin(), r.overhead_ms.end());
        last_overhead.push_back(r.last_overhead_ms);
        failures += r.failures.back();
      }
      const double offset = p.minimum.value_or(0.0);
      auto stat = [&](std::size_t c, double q) { return quantile(best[c], q) - offset; };
      const double median_overhead = quantile(overhead, 0.5);
      const double last = quantile(last_overhead, 0.5);
      if (json) {
        nlohmann::json row{{"optimizer", o.name},
                           {"plugin", o.plugin},
                           {"settings", o.settings},
                           {"problem", p.label},
                           {"seeds", seeds},
                           {"evaluations", evaluations},
                           {"overhead_ms", median_overhead},
                           {"last_overhead_ms", last},
                           {"failures", failures}};
        if (p.minimum) row["known_minimum"] = *p.minimum;
        for (std::size_t c = 0; c < checkpoints.size(); ++c) {
          const std::string k = std::to_string(checkpoints[c]);
          row["best_median_" + k] = quantile(best[c], 0.5);
          row["best_q25_" + k] = quantile(best[c], 0.25);
          row["best_q75_" + k] = quantile(best[c], 0.75);
          if (p.minimum) {
            row["regret_median_" + k] = stat(c, 0.5);
            row["regret_q25_" + k] = stat(c, 0.25);
            row["regret_q75_" + k] = stat(c, 0.75);
          }
        }
        out.push_back(row);
      } else {
        std::printf("| %-17s | %-20s |", o.name.c_str(), p.label.c_str());
        for (std::size_t c = 0; c < checkpoints.size(); ++c)
          std::printf(" %9.3g [%7.3g, %7.3g]%s |", stat(c, 0.5), stat(c, 0.25), stat(c, 0.75),
                      p.minimum ? " " : "*");
        std::printf(" %16.3f | %12.3f |\n", median_overhead, last);
        std::fflush(stdout);
      }
    }
  }
  if (json) std::cout << out.dump(2) << "\n";
  if (!per_seed_file.empty()) {
    try {
      write_per_seed(per_seed_file, per_seed);
    } catch (const std::exception& e) {
      return fail(e.what());
    }
  }
  return 0;
}
