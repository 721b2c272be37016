// bench_optimizers: runs optimisers on Problems for S seeds x N evaluations and reports, per
// (optimiser, problem), the best cost found at 10, 20 and 30 evaluations (median and quartiles
// over seeds) as simple regret (best minus the problem's known minimum) when the problem knows
// its minimum, and the median optimiser overhead per iteration (ask + tell, evaluation excluded)
// with the overhead of the last iteration separately (the one with the most points in the model).
//
// Optimisers and problems are plugins, loaded like `simtune` loads them (--plugin-path,
// SIMTUNE_PLUGIN_PATH, then the plugin folder next to this program), so a third-party Problem is
// benchmarked exactly like the built-in `synthetic` functions:
//
//   bench_optimizers [--json] [--seeds S] [--first-seed K] [--evaluations N] [--batch Q]
//                    [--plugin-path DIR ...] [--allow-unsafe-plugins]
//                    [--optimizers gp_ei,gp_hybrid,...] [--problems branin,hartmann6,...]
//                    [--problem PLUGIN[:key=value,...] ...]
//                    [--gp KEY=VALUE ...]   (override a gp_ei / gp_hybrid parameter)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "plugin/plugin_argument.hpp"
#include "plugin/registry.hpp"
#include "simtune/error.hpp"
#include "simtune/optimizer.hpp"
#include "simtune/plugin.hpp"

namespace {

using simtune::Instance;
using simtune::Optimizer;
using simtune::Parameters;
using simtune::PluginRecord;
using simtune::Problem;
using simtune::Registry;

// The optimisers of the table: a plugin and fixed settings (the nlopt methods are one plugin).
struct OptimizerConfig {
  std::string name;
  std::string plugin;
  std::vector<std::pair<std::string, std::string>> settings;
};

std::vector<OptimizerConfig> known_optimizers() {
  return {{"gp_ei", "gp_ei", {}},
          // The paper's GP-EI (bench/specs/paper.yaml): squared-exponential ARD kernel.
          {"gp_ei_paper", "gp_ei", {{"kernel", "se_ard"}}},
          {"gp_hybrid", "gp_hybrid", {}},
          {"random_search", "random_search", {}},
          {"sobol", "sobol", {}},
          {"nlopt_bobyqa", "nlopt", {{"method", "bobyqa"}}},
          {"nlopt_neldermead", "nlopt", {{"method", "neldermead"}}},
          {"nlopt_cobyla", "nlopt", {{"method", "cobyla"}}}};
}

// A name without parameters is a Problem plugin when one has that name, else a synthetic
// function: "branin" is synthetic:function=branin.
std::string problem_argument(const Registry& registry, const std::string& name) {
  if (name.find(':') != std::string::npos) return name;
  const auto* r = registry.find_any(name);
  if (r && r->kind == simtune::plugin_detail::kind_of<Problem>()) return name;
  return "synthetic:function=" + name;
}

std::string problem_label(const simtune::PluginArgument& arg) {
  if (arg.plugin == "synthetic" && arg.settings.size() == 1 && arg.settings[0].first == "function")
    return arg.settings[0].second;
  return arg.text;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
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
  Instance<Problem> problem;
  std::optional<double> minimum;
};

struct CaseResult {
  std::vector<std::vector<double>> best;  // [checkpoint][seed], inf when nothing succeeded
  std::vector<double> overhead_ms;        // every iteration of every seed
  std::vector<double> last_overhead_ms;   // the last iteration of every seed
  std::size_t failures = 0;
};

CaseResult run_case(const Registry& registry, const PluginRecord& record, const Parameters& params,
                    Problem& problem, std::size_t seeds, std::uint64_t first_seed,
                    std::size_t evaluations, std::size_t batch,
                    const std::vector<std::size_t>& checkpoints) {
  CaseResult result{std::vector<std::vector<double>>(checkpoints.size()), {}, {}, 0};
  // Process CPU time (every thread: NLopt's methods run on a worker thread), so that the overhead
  // does not depend on how busy the machine is.
  auto cpu_now = [] {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
  };
  for (std::size_t s = 0; s < seeds; ++s) {
    auto optimizer = registry.create<Optimizer>(record, params);
    optimizer->begin(problem.space(), evaluations, first_seed + s);
    double best = INFINITY;
    std::size_t done = 0;
    double per_point = 0;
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
          ++result.failures;
        ++done;
        for (std::size_t c = 0; c < checkpoints.size(); ++c)
          if (checkpoints[c] == done) result.best[c].push_back(best);
      }
      // Overhead per evaluated point, so that batch and sequential runs compare directly.
      per_point = spent / static_cast<double>(points.size());
      for (std::size_t j = 0; j < points.size(); ++j) result.overhead_ms.push_back(per_point);
    }
    result.last_overhead_ms.push_back(per_point);
  }
  return result;
}

int fail(const std::string& message) {
  std::cerr << "bench_optimizers: " << message << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  std::size_t seeds = 20, evaluations = 30, batch = 1;
  std::uint64_t first_seed = 1;
  std::vector<std::string> optimizer_names, problem_texts;
  std::vector<std::pair<std::string, std::string>> gp_overrides;
  simtune::RegistryOptions registry_options;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
        return argv[++i];
      };
      if (arg == "--json")
        json = true;
      else if (arg == "--seeds")
        seeds = std::stoul(value());
      else if (arg == "--first-seed")
        first_seed = std::stoull(value());
      else if (arg == "--evaluations")
        evaluations = std::stoul(value());
      else if (arg == "--batch")
        batch = std::stoul(value());
      else if (arg == "--optimizers")
        optimizer_names = split(value());
      else if (arg == "--problems")
        for (const auto& p : split(value())) problem_texts.push_back(p);
      else if (arg == "--problem")
        problem_texts.push_back(value());
      else if (arg == "--plugin-path")
        registry_options.plugin_paths.push_back(value());
      else if (arg == "--allow-unsafe-plugins")
        registry_options.allow_unsafe = true;
      else if (arg == "--gp") {
        const std::string text = value();
        const auto eq = text.find('=');
        if (eq == std::string::npos || eq == 0)
          throw std::invalid_argument("--gp expects KEY=VALUE, got " + text);
        gp_overrides.emplace_back(text.substr(0, eq), text.substr(eq + 1));
      } else if (arg == "--help" || arg == "-h") {
        std::cout
            << "usage: bench_optimizers [--json] [--seeds S] [--first-seed K] [--evaluations N]\n"
               "         [--batch Q] [--plugin-path DIR]... [--allow-unsafe-plugins]\n"
               "         [--optimizers a,b] [--problems f,g] [--problem PLUGIN[:k=v,...]]...\n"
               "         [--gp KEY=VALUE]...\n"
               "Optimizers: gp_ei, gp_ei_paper (kernel se_ard), gp_hybrid, random_search, sobol,\n"
               "nlopt_bobyqa, "
               "nlopt_neldermead, nlopt_cobyla. --problems takes synthetic function names;\n"
               "--problem any Problem plugin with its parameters (e.g. "
               "synthetic:function=levy10).\n";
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

  Registry registry(registry_options);
  registry.discover();

  // Optimisers: the chosen configs, their plugins found and their parameters validated up front.
  struct ChosenOptimizer {
    std::string name;
    const PluginRecord* record;
    Parameters params;
  };
  std::vector<ChosenOptimizer> optimizers;
  const auto known = known_optimizers();
  for (const auto& o : optimizer_names)
    if (std::none_of(known.begin(), known.end(), [&](const auto& c) { return c.name == o; })) {
      std::string names;
      for (const auto& c : known) names += (names.empty() ? "" : ", ") + c.name;
      return fail("unknown optimizer '" + o + "'; known: " + names);
    }
  for (const auto& [key, v] : gp_overrides) {
    bool used = false;
    for (const char* gp : {"gp_ei", "gp_hybrid"})
      if (const auto* r = registry.find_any(gp); r && r->schema.find(key)) used = true;
    if (!used)
      return fail("--gp " + key + "=" + v + ": neither gp_ei nor gp_hybrid has '" + key + "'");
  }
  try {
    for (const auto& config : known) {
      if (!optimizer_names.empty() && std::find(optimizer_names.begin(), optimizer_names.end(),
                                                config.name) == optimizer_names.end())
        continue;
      const PluginRecord& record =
          registry.find(simtune::plugin_detail::kind_of<Optimizer>(), config.plugin);
      auto settings = config.settings;
      if (config.plugin == "gp_ei" || config.plugin == "gp_hybrid")
        for (const auto& kv : gp_overrides) {
          if (!record.schema.find(kv.first)) continue;
          std::erase_if(settings, [&](const auto& s) { return s.first == kv.first; });
          settings.push_back(kv);
        }
      optimizers.push_back({config.name, &record,
                            simtune::parameters_from_settings(record.schema, settings,
                                                              "optimizer(" + config.name + ")")});
    }
  } catch (const simtune::PluginLoadError& e) {
    return fail(std::string(e.what()));
  } catch (const simtune::InputError& e) {
    for (const auto& d : e.diagnostics()) std::cerr << "error: " << d.str() << "\n";
    return 2;
  }

  // Problems: every synthetic function unless some are named.
  if (problem_texts.empty()) {
    const auto* synthetic = registry.find_any("synthetic");
    if (!synthetic) return fail("no Problem named 'synthetic' found; check --plugin-path");
    for (const auto& name : synthetic->schema.find("function")->allowed)
      problem_texts.push_back(name);
  }
  std::vector<ProblemCase> problems;
  for (const auto& text : problem_texts) {
    try {
      const auto arg =
          simtune::parse_plugin_argument(problem_argument(registry, text), "--problem");
      const PluginRecord& record =
          registry.find(simtune::plugin_detail::kind_of<Problem>(), arg.plugin);
      const Parameters params = simtune::parameters_from_settings(record.schema, arg.settings,
                                                                  "problem(" + arg.plugin + ")");
      auto problem = registry.create<Problem>(record, params);
      const auto minimum = problem->known_minimum();
      problems.push_back({problem_label(arg), std::move(problem), minimum});
    } catch (const simtune::PluginLoadError& e) {
      return fail(std::string(e.what()));
    } catch (const simtune::InputError& e) {
      for (const auto& d : e.diagnostics()) std::cerr << "error: " << d.str() << "\n";
      return 2;
    } catch (const simtune::ParameterError& e) {
      return fail("problem '" + text + "': " + e.key() + ": " + e.what());
    } catch (const std::exception& e) {
      return fail("problem '" + text + "' could not be built: " + e.what());
    }
  }

  std::vector<std::size_t> checkpoints;
  for (std::size_t c : {10, 20, 30})
    if (c <= evaluations) checkpoints.push_back(c);
  if (checkpoints.empty() || checkpoints.back() != evaluations) checkpoints.push_back(evaluations);

  nlohmann::json out = nlohmann::json::array();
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
      CaseResult r;
      try {
        r = run_case(registry, *o.record, o.params, *p.problem, seeds, first_seed, evaluations,
                     batch, checkpoints);
      } catch (const std::exception& e) {
        return fail(o.name + " on " + p.label + ": " + e.what());
      }
      const double offset = p.minimum.value_or(0.0);
      auto stat = [&](std::size_t c, double q) { return quantile(r.best[c], q) - offset; };
      const double overhead = quantile(r.overhead_ms, 0.5);
      const double last = quantile(r.last_overhead_ms, 0.5);
      if (json) {
        nlohmann::json row{{"optimizer", o.name},     {"problem", p.label},
                           {"seeds", seeds},          {"evaluations", evaluations},
                           {"overhead_ms", overhead}, {"last_overhead_ms", last},
                           {"failures", r.failures}};
        if (p.minimum) row["known_minimum"] = *p.minimum;
        for (std::size_t c = 0; c < checkpoints.size(); ++c) {
          const std::string k = std::to_string(checkpoints[c]);
          row["best_median_" + k] = quantile(r.best[c], 0.5);
          row["best_q25_" + k] = quantile(r.best[c], 0.25);
          row["best_q75_" + k] = quantile(r.best[c], 0.75);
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
        std::printf(" %16.3f | %12.3f |\n", overhead, last);
        std::fflush(stdout);
      }
    }
  }
  if (json) std::cout << out.dump(2) << "\n";
  return 0;
}
