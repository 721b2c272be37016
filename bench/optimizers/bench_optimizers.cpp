// bench_optimizers: runs every optimizer on every synthetic problem for S seeds x N evaluations
// and reports the simple regret (best value found minus the known minimum) at 10, 20 and 30
// evaluations (median and quartiles over seeds) and the median optimiser overhead per iteration
// (the time spent in ask + tell, excluding the evaluation itself).
//
//   bench_optimizers [--json] [--seeds S] [--evaluations N] [--first-seed K]
//                    [--optimizers gp_ei,random_search,...] [--problems branin,hartmann6,...]
//                    [--gp KEY=VALUE ...]   (override gp_ei parameters, e.g. --gp kernel=se_ard)
//                    [--batch Q]            (ask Q points at a time with ask_batch, then tell all)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "gp_ei_optimizer.hpp"
#include "gp_hybrid_optimizer.hpp"
#include "nlopt_search.hpp"
#include "random_search.hpp"
#include "simtune/error.hpp"
#include "sobol_search.hpp"
#include "synthetic_problem.hpp"

namespace {

using simtune::Optimizer;
using simtune::Parameters;
using simtune::Schema;

struct OptimizerConfig {
  std::string name;
  std::function<std::unique_ptr<Optimizer>()> make;
};

template <class T>
std::unique_ptr<Optimizer> build(const std::map<std::string, simtune::Value>& values) {
  Parameters given;
  for (const auto& [k, v] : values) given.set(k, v);
  return std::make_unique<T>(simtune::complete(T::schema(), given));
}

// Parses "key=value" against the gp_ei schema's declared type.
std::pair<std::string, simtune::Value> parse_gp_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw std::invalid_argument("--gp expects KEY=VALUE, got " + text);
  const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  const Schema schema = simtune::gp::GpHybridOptimizer::schema();
  const auto* spec = schema.find(key);
  if (!spec) throw std::invalid_argument("gp_ei has no parameter '" + key + "'");
  switch (spec->type) {
    case simtune::ParamType::kReal:
      return {key, std::stod(value)};
    case simtune::ParamType::kInteger:
      return {key, static_cast<std::int64_t>(std::stoll(value))};
    case simtune::ParamType::kBool:
      return {key, value == "true"};
    default:
      return {key, value};
  }
}

std::vector<OptimizerConfig> all_optimizers(const std::map<std::string, simtune::Value>& gp) {
  using simtune::gp::GpEiOptimizer;
  using simtune::optim::NloptSearch;
  using simtune::optim::RandomSearch;
  using simtune::optim::SobolSearch;
  std::vector<OptimizerConfig> list;
  list.push_back({"gp_ei", [gp] { return build<GpEiOptimizer>(gp); }});
  list.push_back({"gp_hybrid", [gp] { return build<simtune::gp::GpHybridOptimizer>(gp); }});
  list.push_back({"random_search", [] { return build<RandomSearch>({}); }});
  list.push_back({"sobol", [] { return build<SobolSearch>({}); }});
  for (const char* method : {"bobyqa", "neldermead", "cobyla"}) {
    const std::string m = method;
    list.push_back({"nlopt_" + m, [m] { return build<NloptSearch>({{"method", m}}); }});
  }
  return list;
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

struct CaseResult {
  std::string optimizer, problem;
  std::vector<std::size_t> checkpoints;
  std::vector<std::vector<double>> regret;  // [checkpoint][seed]
  std::vector<double> overhead_ms;          // every iteration of every seed
};

CaseResult run_case(const OptimizerConfig& config, const std::string& function, std::size_t seeds,
                    std::uint64_t first_seed, std::size_t evaluations, std::size_t batch,
                    const std::vector<std::size_t>& checkpoints) {
  Parameters given;
  given.set("function", function);
  simtune::synthetic::SyntheticProblem problem(
      simtune::complete(simtune::synthetic::SyntheticProblem::schema(), given));
  const double minimum = *problem.known_minimum();
  CaseResult result{
      config.name, function, checkpoints, std::vector<std::vector<double>>(checkpoints.size()), {}};
  using Clock = std::chrono::steady_clock;
  for (std::size_t s = 0; s < seeds; ++s) {
    auto optimizer = config.make();
    optimizer->begin(problem.space(), evaluations, first_seed + s);
    double best = INFINITY;
    std::size_t done = 0;
    while (done < evaluations) {
      const std::size_t q = std::min(batch, evaluations - done);
      const auto t0 = Clock::now();
      const auto points =
          q == 1 ? std::vector<std::vector<double>>{optimizer->ask()} : optimizer->ask_batch(q);
      auto spent = Clock::now() - t0;
      for (const auto& u : points) {
        const auto outcome = problem.evaluate(problem.space().to_physical(u));
        const auto t1 = Clock::now();
        optimizer->tell(u, outcome);
        spent += Clock::now() - t1;
        if (outcome.ok) best = std::min(best, outcome.cost);
        ++done;
        for (std::size_t c = 0; c < checkpoints.size(); ++c)
          if (checkpoints[c] == done) result.regret[c].push_back(best - minimum);
      }
      // Overhead per evaluated point, so that batch and sequential runs compare directly.
      const double per_point = std::chrono::duration<double, std::milli>(spent).count() /
                               static_cast<double>(points.size());
      for (std::size_t j = 0; j < points.size(); ++j) result.overhead_ms.push_back(per_point);
    }
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  std::size_t seeds = 20, evaluations = 30, batch = 1;
  std::uint64_t first_seed = 1;
  std::vector<std::string> optimizer_names, problem_names;
  std::map<std::string, simtune::Value> gp_overrides;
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
        problem_names = split(value());
      else if (arg == "--gp")
        gp_overrides.insert(parse_gp_override(value()));
      else if (arg == "--help" || arg == "-h") {
        std::cout << "usage: bench_optimizers [--json] [--seeds S] [--first-seed K] "
                     "[--evaluations N] [--optimizers a,b] [--problems a,b] [--gp KEY=VALUE] "
                     "[--batch Q]\n";
        return 0;
      } else {
        throw std::invalid_argument("unknown option " + arg);
      }
    }
    if (seeds == 0 || evaluations == 0 || batch == 0)
      throw std::invalid_argument("seeds, evaluations and batch must be >= 1");
  } catch (const std::exception& e) {
    std::cerr << "bench_optimizers: " << e.what() << "\n";
    return 2;
  }

  const auto optimizers = all_optimizers(gp_overrides);
  std::vector<const OptimizerConfig*> chosen;
  for (const auto& o : optimizers)
    if (optimizer_names.empty() ||
        std::find(optimizer_names.begin(), optimizer_names.end(), o.name) != optimizer_names.end())
      chosen.push_back(&o);
  const auto& names = simtune::synthetic::function_names();
  for (const auto& p : problem_names)
    if (std::find(names.begin(), names.end(), p) == names.end()) {
      std::cerr << "bench_optimizers: unknown problem '" << p << "'\n";
      return 2;
    }
  for (const auto& o : optimizer_names)
    if (std::none_of(optimizers.begin(), optimizers.end(),
                     [&](const auto& c) { return c.name == o; })) {
      std::cerr << "bench_optimizers: unknown optimizer '" << o << "'\n";
      return 2;
    }
  if (problem_names.empty()) problem_names = names;

  std::vector<std::size_t> checkpoints;
  for (std::size_t c : {10, 20, 30})
    if (c <= evaluations) checkpoints.push_back(c);
  if (checkpoints.empty() || checkpoints.back() != evaluations) checkpoints.push_back(evaluations);

  nlohmann::json out = nlohmann::json::array();
  if (!json) {
    std::printf("%zu seeds x %zu evaluations (batch %zu); simple regret median [q25, q75]\n\n",
                seeds, evaluations, batch);
    std::printf("| %-17s | %-11s |", "optimizer", "problem");
    for (auto c : checkpoints) std::printf(" regret@%-19zu |", c);
    std::printf(" overhead ms/iter |\n|---|---|");
    for (std::size_t c = 0; c < checkpoints.size(); ++c) std::printf("---|");
    std::printf("---|\n");
  }
  for (const auto& problem : problem_names) {
    for (const auto* config : chosen) {
      const CaseResult r =
          run_case(*config, problem, seeds, first_seed, evaluations, batch, checkpoints);
      const double overhead = quantile(r.overhead_ms, 0.5);
      if (json) {
        nlohmann::json row{{"optimizer", r.optimizer},
                           {"problem", r.problem},
                           {"seeds", seeds},
                           {"evaluations", evaluations},
                           {"overhead_ms", overhead}};
        for (std::size_t c = 0; c < checkpoints.size(); ++c) {
          const std::string k = std::to_string(checkpoints[c]);
          row["regret_median_" + k] = quantile(r.regret[c], 0.5);
          row["regret_q25_" + k] = quantile(r.regret[c], 0.25);
          row["regret_q75_" + k] = quantile(r.regret[c], 0.75);
        }
        out.push_back(row);
      } else {
        std::printf("| %-17s | %-11s |", r.optimizer.c_str(), r.problem.c_str());
        for (std::size_t c = 0; c < checkpoints.size(); ++c)
          std::printf(" %8.3g [%7.3g, %7.3g] |", quantile(r.regret[c], 0.5),
                      quantile(r.regret[c], 0.25), quantile(r.regret[c], 0.75));
        std::printf(" %16.3f |\n", overhead);
        std::fflush(stdout);
      }
    }
  }
  if (json) std::cout << out.dump(2) << "\n";
  return 0;
}
