// A stage kind is one row of the table (spec/stage_kind.hpp): a kind registered here, outside the
// core, is read from a spec, run by the study, written to summary.json and read back, and printed,
// with nothing else changed.
#include "spec/stage_kind.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "expect_throws.hpp"
#include "spec/spec.hpp"
#include "spec/spec_reader.hpp"
#include "spec/stage_readers.hpp"
#include "store/summary.hpp"
#include "study/stages.hpp"
#include "study/study.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

// stage: test.first_kp: the (first) `kp` of each named set's first controller when the stage runs.
struct FirstKpSpec {
  std::vector<std::string> sets;
};
struct FirstKpSummary {
  std::map<std::string, double> kp;
};
void to_json(nlohmann::json& j, const FirstKpSummary& s) { j = {{"kp", s.kp}}; }
void from_json(const nlohmann::json& j, FirstKpSummary& s) {
  s.kp = j.at("kp").get<std::map<std::string, double>>();
}

void read_first_kp(StudyReader& in, const YAML::Node& node, StageSpec& stage) {
  in.r.check_keys(node, stage.key_path, {"stage", "controllers"});
  stage.body = FirstKpSpec{read_stage_sets(in, node, stage.key_path)};
}

std::any run_first_kp(const StageContext& ctx, StudyState& state) {
  FirstKpSummary out;
  for (const auto& name : ctx.stage.as<FirstKpSpec>().sets)
    out.kp[name] = state.sets.at(name).members.front().params.reals("kp").front();
  return out;
}

void print_first_kp(std::ostream& out, const StageResult& result) {
  for (const auto& [set, kp] : std::any_cast<const FirstKpSummary&>(result.body).kp)
    out << set << ": kp " << kp << "\n";
}

// The one row.
const StageKind kFirstKp{"test.first_kp",
                         false,
                         false,
                         read_first_kp,
                         nullptr,
                         nullptr,
                         nullptr,
                         run_first_kp,
                         summary_json<FirstKpSummary>,
                         summary_of_json<FirstKpSummary>,
                         print_first_kp};

void register_once() {
  static const bool done = [] {
    register_stage_kind(kFirstKp);
    return true;
  }();
  (void)done;
}

std::string spec_text(const std::string& stage) {
  return R"(spec_version: 1
name: counting
seed: 3
plant: {plugin: test.oscillator, duration: 0.5}
controllers:
  baseline: {plugin: test.pd, joints: all, kp: 2.0, kd: 0.5}
  soft: {plugin: test.pd, joints: [x], kp: 0.5, kd: 0.1}
objective: {plugin: test.iae}
study:
  - )" + stage +
         R"(
  - {stage: compare, controllers: [baseline]}
)";
}

TEST(StageKind, ARegisteredKindIsReadRunWrittenReadBackAndPrinted) {
  register_once();
  testing::TempDir dir;
  auto registry = testing::test_registry();
  const ValidatedSpec spec = validate_spec(
      load_spec_text(spec_text("{stage: test.first_kp, controllers: [soft, baseline]}"),
                     dir.path() / "s.yaml"),
      *registry);
  ASSERT_EQ(spec->study[0].kind, find_stage_kind("test.first_kp"));
  EXPECT_EQ(spec->study[0].as<FirstKpSpec>().sets, (std::vector<std::string>{"soft", "baseline"}));
  RunOptions options;
  options.out_dir = dir.path() / "run";
  options.progress = false;
  const RunSummary summary = Study(spec, *registry, options).run();
  ASSERT_EQ(summary.stages.size(), 2u);
  const auto* found = std::any_cast<FirstKpSummary>(&summary.stages[0].body);
  ASSERT_NE(found, nullptr);
  EXPECT_EQ(found->kp, (std::map<std::string, double>{{"baseline", 2.0}, {"soft", 0.5}}));

  std::ifstream in(options.out_dir / "summary.json");
  const nlohmann::json written = nlohmann::json::parse(in);
  EXPECT_EQ(written["stages"][0]["stage"], "test.first_kp");
  EXPECT_EQ(written["stages"][0]["kp"]["soft"], 0.5);
  const auto back = written.get<RunSummary>();
  const auto* read_back = std::any_cast<FirstKpSummary>(&back.stages[0].body);
  ASSERT_NE(read_back, nullptr);
  EXPECT_EQ(read_back->kp, found->kp);

  std::ostringstream printed;
  find_stage_kind("test.first_kp")->print(printed, back.stages[0]);
  EXPECT_EQ(printed.str(), "baseline: kp 2\nsoft: kp 0.5\n");
}

TEST(StageKind, ARegisteredKindIsAmongTheAllowedAndReadsItsOwnKeys) {
  register_once();
  SIMTUNE_EXPECT_THROWS_MESSAGE(
      (void)load_spec_text(spec_text("{stage: count}"), "/tmp/s.yaml"), InputError,
      "study\\[0\\]\\.stage: unknown stage 'count'; allowed: calibrate, tune, tune_sequential, "
      "tune_coupled, compare, test\\.first_kp");
  SIMTUNE_EXPECT_THROWS_MESSAGE(
      (void)load_spec_text(spec_text("{stage: test.first_kp, controllers: [nobody]}"),
                           "/tmp/s.yaml"),
      InputError, "study\\[0\\]\\.controllers: unknown controller set 'nobody'");
  SIMTUNE_EXPECT_THROWS_MESSAGE(
      (void)load_spec_text(spec_text("{stage: test.first_kp, controllers: [soft], joints: [x]}"),
                           "/tmp/s.yaml"),
      InputError, "study\\[0\\]\\.joints: unknown key");
}

TEST(StageKind, ANameIsRegisteredOnce) {
  register_once();
  EXPECT_THROW(register_stage_kind(kFirstKp), std::logic_error);
  StageKind tune = kFirstKp;
  tune.name = "tune";
  EXPECT_THROW(register_stage_kind(tune), std::logic_error);
}

// The body of a stage is read as its own kind's type only.
TEST(StageKind, ABodyIsReadAsItsOwnType) {
  auto registry = testing::test_registry();
  const Spec spec =
      load_spec_text(spec_text("{stage: calibrate, controllers: [baseline]}"), "/tmp/s.yaml");
  EXPECT_EQ(spec.study[0].as<CalibrateStageSpec>().sets, std::vector<std::string>{"baseline"});
  EXPECT_TRUE(spec.study[1].is<CompareStageSpec>());
  EXPECT_THROW((void)spec.study[0].as<TuneStageSpec>(), std::logic_error);
  EXPECT_THROW((void)spec.plant.plugin_record(), std::logic_error);  // before validate_spec
}

}  // namespace
}  // namespace simtune
