// Registers a second plant named test.oscillator, so loading it next to the test plugins must
// fail with an error naming both files.
#include "simtune/simtune.hpp"

namespace {
class Duplicate final : public simtune::Plant {
 public:
  static simtune::Schema schema() { return {}; }
  explicit Duplicate(const simtune::Parameters&) {}
  const simtune::PlantInfo& info() const override { return info_; }
  void reset(std::uint64_t) override {}
  void observe(simtune::Observation&) const override {}
  simtune::StepStatus step(std::span<const double>) override { return {}; }

 private:
  simtune::PlantInfo info_;
};
}  // namespace
SIMTUNE_REGISTER_PLANT(Duplicate, "test.oscillator", "0.0.1", "duplicate name (for tests)");
SIMTUNE_PLUGIN_LIBRARY("duplicate")
