#include "optimizer_checks.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "simtune/error.hpp"

namespace simtune::optimizer_support {

void check_begin(const char* who, const SearchSpace& space, std::size_t budget) {
  std::vector<Diagnostic> problems;
  const std::string key = std::string("optimizer(") + who + ")";
  if (space.size() == 0) problems.push_back({{}, key, "the search space has no dimensions"});
  if (budget == 0)
    problems.push_back({{}, key + ".evaluations", "the budget is 0; at least 1 is needed"});
  for (std::size_t g = 0; g < space.initial_guesses.size(); ++g) {
    const auto& guess = space.initial_guesses[g];
    const std::string gkey = key + ".initial_guesses[" + std::to_string(g) + "]";
    if (guess.size() != space.size()) {
      problems.push_back({{},
                          gkey,
                          "has " + std::to_string(guess.size()) + " coordinates; the space has " +
                              std::to_string(space.size())});
      continue;
    }
    for (std::size_t i = 0; i < guess.size(); ++i)
      if (!std::isfinite(guess[i]) || guess[i] < 0.0 || guess[i] > 1.0)
        problems.push_back({{},
                            gkey + "[" + std::to_string(i) + "]",
                            "unit coordinate " + std::to_string(guess[i]) +
                                " is outside [0, 1] (initial guesses are in unit coordinates)"});
  }
  if (!problems.empty()) throw InputError(std::move(problems));
}

void check_told_point(const char* who, const SearchSpace& space, std::span<const double> unit_x) {
  const std::string key = std::string("optimizer(") + who + ").tell";
  if (unit_x.size() != space.size())
    throw InputError({{{},
                       key,
                       "told a point with " + std::to_string(unit_x.size()) +
                           " coordinates; the space has " + std::to_string(space.size())}});
  for (double v : unit_x)
    if (!std::isfinite(v))
      throw InputError({{{}, key, "told a point with a non-finite coordinate"}});
}

}  // namespace simtune::optimizer_support
