#include "sobol_search.hpp"

#include "optimizer_checks.hpp"
#include "simtune/error.hpp"

namespace simtune::baseline_optimizers {

Schema SobolSearch::schema() {
  Schema s;
  s.boolean("scramble", true,
            "apply a seeded random digital shift (else the plain sequence, starting at the "
            "corner 0, identical for every seed)");
  return s;
}

SobolSearch::SobolSearch(const Parameters& params) : scramble_(params.boolean("scramble")) {}

void SobolSearch::begin(const SearchSpace& space, std::size_t budget, std::uint64_t seed) {
  optimizer_support::check_begin("sobol", space, budget);
  if (space.size() > optimizer_support::SobolSequence::kMaxDimensions)
    throw InputError({{{},
                       "optimizer(sobol)",
                       "the space has " + std::to_string(space.size()) +
                           " dimensions; the Sobol' generator supports up to " +
                           std::to_string(optimizer_support::SobolSequence::kMaxDimensions)}});
  space_ = space;
  next_guess_ = 0;
  sequence_ = scramble_ ? std::make_unique<optimizer_support::SobolSequence>(space.size(), seed)
                        : std::make_unique<optimizer_support::SobolSequence>(space.size());
}

std::vector<double> SobolSearch::ask() {
  if (next_guess_ < space_.initial_guesses.size()) return space_.initial_guesses[next_guess_++];
  return sequence_->next();
}

void SobolSearch::tell(std::span<const double> unit_x, const Outcome& /*outcome*/) {
  optimizer_support::check_told_point("sobol", space_, unit_x);
}

}  // namespace simtune::baseline_optimizers
