// Optimizer::independent_asks is a promise: the next N asks are fixed, so asking them in a row
// and telling them afterwards gives the points that alternating ask and tell gives. A tune stage
// relies on it to evaluate an optimiser's design at once (tune_stage.cpp), so a broken promise
// would change a study's numbers with the executor's width. Every shipped optimiser is held to
// it here on a cost with a failing region (so failures are told too), and the tune stage is
// checked to batch the design and to give the same study either way.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "comparable_summary.hpp"
#include "exec/executor.hpp"
#include "simtune/study_api.hpp"
#include "spec/spec.hpp"
#include "study/study.hpp"
#include "study_runner.hpp"
#include "test_support.hpp"

namespace simtune::testing {
namespace {

namespace fs = std::filesystem;

// A shifted sphere that fails (as an unstable gain set would) in one corner of the cube.
Outcome cost_of(const std::vector<double>& x) {
  if (x[0] > 0.85 && x[1] > 0.85) return Outcome::failure(FailureReason::kDiverged, "corner");
  double c = 0;
  for (std::size_t i = 0; i < x.size(); ++i) c += (x[i] - 0.3 - 0.05 * i) * (x[i] - 0.3 - 0.05 * i);
  return Outcome::success(c);
}

SearchSpace space_of(std::size_t dims) {
  std::vector<Dimension> d;
  const char* const names[] = {"x0", "x1", "x2", "x3", "x4", "x5"};
  for (std::size_t i = 0; i < dims; ++i) d.push_back({names[i], 0.0, 1.0, false});
  SearchSpace s(d);
  s.initial_guesses.push_back(std::vector<double>(dims, 0.5));
  return s;
}

// The asks of a run of `budget` evaluations; with `grouped`, each round asks as many points as
// independent_asks() promised before telling any of them. `promises` receives each round's size.
std::vector<std::vector<double>> asks_of(Optimizer& opt, const SearchSpace& space,
                                         std::size_t budget, bool grouped,
                                         std::vector<std::size_t>* promises = nullptr) {
  opt.begin(space, budget, 11);
  std::vector<std::vector<double>> asked;
  while (asked.size() < budget) {
    const std::size_t promised = opt.independent_asks();
    EXPECT_GE(promised, 1u);
    const std::size_t n = grouped ? std::min(promised, budget - asked.size()) : 1;
    if (promises) promises->push_back(n);
    std::vector<std::vector<double>> round;
    for (std::size_t k = 0; k < n; ++k) round.push_back(opt.ask());
    for (const auto& x : round) opt.tell(x, cost_of(x));
    asked.insert(asked.end(), round.begin(), round.end());
  }
  return asked;
}

std::vector<std::string> optimizer_names(const api::Plugins& plugins) {
  std::vector<std::string> names;
  for (const auto& p : plugins.list())
    if (p.at("kind") == "optimizer") names.push_back(p.at("name").get<std::string>());
  return names;
}

api::Plugins first_party_plugins() {
  api::PluginSearch search;
  search.paths = {SIMTUNE_FIRST_PARTY_PLUGIN_DIR};
  search.use_environment = false;
  return api::Plugins(search);
}

TEST(IndependentAsks, EveryShippedOptimizerAsksTheSamePointsWhenItsPromisedAsksComeTogether) {
  const api::Plugins plugins = first_party_plugins();
  const std::vector<std::string> names = optimizer_names(plugins);
  ASSERT_GE(names.size(), 4u);  // gp_ei, gp_hybrid, random_search, sobol, nlopt, ...
  std::size_t grouping = 0;     // optimisers that promised more than one ask somewhere
  for (const std::string& name : names) {
    for (const std::size_t dims : {2u, 5u}) {
      SCOPED_TRACE(name + " in " + std::to_string(dims) + " dimensions");
      const SearchSpace space = space_of(dims);
      auto one = plugins.make_optimizer(name);
      auto grouped = plugins.make_optimizer(name);
      std::vector<std::size_t> rounds;
      const auto expected = asks_of(*one, space, 18, false);
      const auto actual = asks_of(*grouped, space, 18, true, &rounds);
      ASSERT_EQ(actual.size(), expected.size());
      for (std::size_t k = 0; k < expected.size(); ++k)
        EXPECT_EQ(actual[k], expected[k]) << "ask " << k;  // bit for bit
      if (rounds.size() < expected.size()) ++grouping;
    }
  }
  EXPECT_GE(grouping, 4u);  // gp_ei, gp_hybrid, random_search and sobol, in both spaces
}

TEST(IndependentAsks, GpEiPromisesItsInitialGuessesAndItsDesignThenOneAtATime) {
  const api::Plugins plugins = first_party_plugins();
  // The automatic design is max(d + 1, 4) points (docs/optimizers.md): 6 in five dimensions,
  // after the one initial guess; from then on each ask depends on the costs told.
  auto opt = plugins.make_optimizer("gp_ei");
  std::vector<std::size_t> rounds;
  (void)asks_of(*opt, space_of(5), 20, true, &rounds);
  ASSERT_EQ(rounds.size(), 20u - 7u + 1u);
  EXPECT_EQ(rounds.front(), 7u);
  for (std::size_t r = 1; r < rounds.size(); ++r) EXPECT_EQ(rounds[r], 1u);

  auto nlopt = plugins.make_optimizer("nlopt");  // a sequential method promises one
  nlopt->begin(space_of(3), 10, 3);
  EXPECT_EQ(nlopt->independent_asks(), 1u);
}

// An executor that runs trials on the local one and notes each batch's size.
class CountingExecutor final : public TrialExecutor {
 public:
  CountingExecutor(std::vector<const TrialFactory*> factories, std::size_t jobs,
                   std::vector<std::size_t>* sizes)
      : inner_(make_local_executor(std::move(factories), jobs)), sizes_(sizes) {}
  void evaluate(std::span<TrialTask> tasks) override {
    sizes_->push_back(tasks.size());
    inner_->evaluate(tasks);
  }
  [[nodiscard]] std::size_t width() const override { return inner_->width(); }

 private:
  std::unique_ptr<TrialExecutor> inner_;
  std::vector<std::size_t>* sizes_;
};

// tests/specs/two_loops_gp_ei.yaml at `batch: 1` with its optimizer block replaced by `optimizer`
// (the shipped one: gp_ei in 10 evaluations over two dimensions, one initial guess and a design
// of 4), on `jobs` threads, with the fixed asks together or one at a time.
nlohmann::json run_two_loops(const fs::path& out, const std::string& optimizer, bool together,
                             std::size_t jobs, std::vector<std::size_t>* sizes) {
  std::ifstream in(fs::path(SIMTUNE_SOURCE_ROOT) / "tests/specs/two_loops_gp_ei.yaml");
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string shipped =
      "optimizer: {plugin: gp_ei, evaluations: 10, batch: 2, initial_design: 4}";
  const auto at = text.find(shipped);
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) text.replace(at, shipped.size(), "optimizer: " + optimizer);
  RunOptions o;
  o.out_dir = out;
  o.jobs = jobs;
  o.progress = false;
  o.write_traces = false;
  o.independent_asks_together = together;
  o.make_executor = [sizes](std::vector<const TrialFactory*> factories, std::size_t j) {
    return std::make_unique<CountingExecutor>(std::move(factories), j, sizes);
  };
  return comparable_summary(run_study_text(text, o));
}

// The first `n` batch sizes the executor saw.
std::vector<std::size_t> first(const std::vector<std::size_t>& sizes, std::size_t n) {
  EXPECT_GE(sizes.size(), n);
  return {sizes.begin(), sizes.begin() + static_cast<std::ptrdiff_t>(std::min(n, sizes.size()))};
}

TEST(IndependentAsks, ATuneStageEvaluatesTheDesignAtOnceAndGetsTheSameStudy) {
  TempDir tmp;
  const std::string gp_ei = "{plugin: gp_ei, evaluations: 10, batch: 1, initial_design: 4}";
  std::vector<std::size_t> one_at_a_time, together, together_one_thread;
  const auto expected = run_two_loops(tmp.path() / "a", gp_ei, false, 2, &one_at_a_time);
  const auto actual = run_two_loops(tmp.path() / "b", gp_ei, true, 2, &together);
  const auto one_thread = run_two_loops(tmp.path() / "c", gp_ei, true, 1, &together_one_thread);
  EXPECT_EQ(actual, expected);
  EXPECT_EQ(one_thread, expected);
  // One batch per trial (then the compare stage's); together: the guess and the 4 design points
  // in one batch, then the 5 GP-EI trials one by one, whatever the thread count.
  EXPECT_EQ(first(one_at_a_time, 10), std::vector<std::size_t>(10, 1));
  const std::vector<std::size_t> design_first{5, 1, 1, 1, 1, 1};
  EXPECT_EQ(first(together, 6), design_first);
  EXPECT_EQ(first(together_one_thread, 6), design_first);
}

TEST(IndependentAsks, AFullyFixedSearchGoesToTheExecutorInBatchesOfSixteen) {
  TempDir tmp;
  // random_search knows all its points: 20 evaluations are 16 together, then 4.
  const std::string random = "{plugin: random_search, evaluations: 20}";
  std::vector<std::size_t> one_at_a_time, together;
  const auto expected = run_two_loops(tmp.path() / "a", random, false, 2, &one_at_a_time);
  const auto actual = run_two_loops(tmp.path() / "b", random, true, 2, &together);
  EXPECT_EQ(actual, expected);
  EXPECT_EQ(first(together, 2), (std::vector<std::size_t>{16, 4}));
}

}  // namespace
}  // namespace simtune::testing
