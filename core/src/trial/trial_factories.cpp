#include "trial/trial_factories.hpp"

namespace simtune {

TrialFactories::TrialFactories(const ValidatedSpec& spec, const Registry& registry) {
  specs_.push_back(std::make_unique<const ValidatedSpec>(spec));
  for (ValidatedSpec& s : stage_case_specs(spec))
    specs_.push_back(std::make_unique<const ValidatedSpec>(std::move(s)));
  std::size_t next = 1;
  for (const StageSpec& stage : spec->study) {
    first_case_.push_back(next);
    next += stage.cases.size();
  }
  for (const auto& s : specs_) factories_.push_back(std::make_unique<TrialFactory>(*s, registry));
}

TrialFactories::TrialFactories(std::vector<ValidatedSpec> specs, const Registry& registry) {
  for (ValidatedSpec& s : specs)
    specs_.push_back(std::make_unique<const ValidatedSpec>(std::move(s)));
  for (const auto& s : specs_) factories_.push_back(std::make_unique<TrialFactory>(*s, registry));
}

std::vector<const TrialFactory*> TrialFactories::pointers() const {
  std::vector<const TrialFactory*> out;
  for (const auto& f : factories_) out.push_back(f.get());
  return out;
}

}  // namespace simtune
