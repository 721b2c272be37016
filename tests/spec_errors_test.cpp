// A table of bad specs: each must be rejected with the exact key path and line in the message.
#include <gtest/gtest.h>

#include <set>
#include <type_traits>

#include "expect_throws.hpp"
#include "spec/spec.hpp"
#include "study/study.hpp"
#include "test_support.hpp"
#include "trial/trial_factories.hpp"

namespace simtune {
namespace {

const char* kGoodSpec = R"(spec_version: 1
name: good
seed: 3
plant:
  plugin: test.oscillator
  stiffness: 4.0
  duration: 2.0
controllers:
  baseline:
    - {plugin: test.pd, joints: all, kp: 5.0, kd: 1.0}
objective: {plugin: test.iae}
study:
  - stage: tune
    from: baseline
    joints: [x]
    candidate:
      plugin: test.pd
      search: {kp: [1.0, 20.0], kd: [0.1, 5.0, log]}
    optimizer: {plugin: test.random, evaluations: 3}
  - {stage: compare, controllers: [baseline, tuned]}
)";

struct BadSpec {
  const char* name;
  std::string text;
  int line;              // expected line of the first diagnostic
  std::string key_path;  // expected key path
  std::string message;   // a fragment of the message
};

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

class SpecErrors : public ::testing::TestWithParam<BadSpec> {};

TEST_P(SpecErrors, NamesLineKeyAndProblem) {
  const BadSpec& bad = GetParam();
  testing::TempDir tmp;
  const auto file = tmp.write("spec.yaml", bad.text);
  auto registry = testing::test_registry();
  const auto e = testing::thrown<InputError>(
      [&] {
        const ValidatedSpec spec = validate_spec(load_spec(file), *registry);
        Study study(spec, *registry, RunOptions{});
      },
      "", bad.name);
  ASSERT_TRUE(e) << "spec was accepted: " << bad.name;
  ASSERT_FALSE(e->diagnostics().empty());
  bool matched = false;
  std::string all;
  for (const auto& d : e->diagnostics()) {
    all += d.str() + "\n";
    if (d.key_path == bad.key_path && d.mark.line == bad.line &&
        d.message.find(bad.message) != std::string::npos) {
      matched = true;
      EXPECT_EQ(d.mark.file, file.string());
      // The rendered message carries file:line:column and the key path.
      EXPECT_NE(d.str().find(file.string() + ":" + std::to_string(bad.line) + ":"),
                std::string::npos);
      EXPECT_NE(d.str().find(bad.key_path), std::string::npos);
    }
  }
  EXPECT_TRUE(matched) << bad.name << ": expected line " << bad.line << ", key '" << bad.key_path
                       << "', message with '" << bad.message << "'; got:\n"
                       << all;
}

const std::string g = kGoodSpec;
const std::string kFrom = "    from: baseline\n";
const std::string kTwoCases =
    "    cases: {cases: [{name: light, plant: {mass: 0.5}}, {name: heavy, plant: {mass: 2.0}}]}\n";
const std::string kOneCase = "    cases: {cases: [{name: heavy, plant: {mass: 2.0}}]}\n";
INSTANTIATE_TEST_SUITE_P(
    Table, SpecErrors,
    ::testing::Values(
        BadSpec{"yaml_syntax", replace(g, "seed: 3", "seed: [3"), 4, "", "not valid YAML"},
        // Issue 16, item 7: names that become file names are one safe path component.
        BadSpec{"name_escapes_out", replace(g, "name: good", "name: ../../escaped_run"), 2, "name",
                "the name contains '/'"},
        BadSpec{"name_absolute", replace(g, "name: good", "name: /tmp/escaped_run"), 2, "name",
                "the name contains '/'"},
        BadSpec{"name_dot_dot", replace(g, "name: good", "name: '..'"), 2, "name",
                "'..' names a folder"},
        BadSpec{"name_dot", replace(g, "name: good", "name: ."), 2, "name", "'.' names a folder"},
        BadSpec{"name_option", replace(g, "name: good", "name: -q"), 2, "name", "starts with '-'"},
        BadSpec{"name_escape", replace(g, "name: good", "name: \"a\\e[31mb\""), 2, "name",
                "control character 27"},
        BadSpec{"set_name_slash", replace(g, "  baseline:\n", "  base/line:\n"), 9,
                "controllers.base/line", "the name contains '/'"},
        BadSpec{"stage_as_slash",
                replace(g, "    from: baseline\n", "    from: baseline\n    as: a/b\n"), 15,
                "study[0].as", "the name contains '/'"},
        BadSpec{"unknown_top_key", replace(g, "seed: 3", "seed: 3\nsed: 4"), 4, "sed",
                "unknown key 'sed'"},
        BadSpec{"wrong_spec_version", replace(g, "spec_version: 1", "spec_version: 2"), 1,
                "spec_version", "unsupported spec_version 2"},
        BadSpec{"seed_not_integer", replace(g, "seed: 3", "seed: three"), 3, "seed",
                "expected a non-negative integer"},
        BadSpec{"unknown_plant_plugin", replace(g, "plugin: test.oscillator", "plugin: nope"), 5,
                "plant.plugin", "unknown plant plugin 'nope'"},
        BadSpec{"unknown_plant_parameter", replace(g, "  stiffness: 4.0", "  stifness: 4.0"), 6,
                "plant.stifness", "unknown parameter"},
        BadSpec{"wrong_type", replace(g, "stiffness: 4.0", "stiffness: soft"), 6, "plant.stiffness",
                "expected real, found 'soft'"},
        BadSpec{"out_of_range", replace(g, "duration: 2.0", "duration: -1"), 7, "plant.duration",
                "out of range"},
        // Issue 16, item 3: an episode that records no interval would cost 0 and win.
        BadSpec{"episode_without_a_tick",
                replace(g, "duration: 2.0", "duration: 0.3\n  control_rate: 1"), 5, "plant",
                "records 1 sample(s), but objective 'test.iae' needs at least 2"},
        // Issue 23, item 4: 0.005 s at 0.01 s is one tick past the episode's end (J = 0).
        BadSpec{"episode_shorter_than_one_control_period",
                replace(g, "duration: 2.0", "duration: 0.005\n  control_rate: 100"), 5, "plant",
                "records 1 sample(s), but objective 'test.iae' needs at least 2"},
        BadSpec{"record_every_beyond_the_episode",
                replace(g, "seed: 3", "seed: 3\nepisode: {record_every: 500}"), 6, "plant",
                "records 1 sample(s)"},
        BadSpec{"missing_joints", replace(g, "joints: all, ", ""), 10,
                "controllers.baseline[0].joints", "required key 'joints' is missing"},
        BadSpec{"unknown_joint", replace(g, "joints: all", "joints: [y]"), 10,
                "controllers.baseline[0].joints", "unknown joint 'y'"},
        BadSpec{"unknown_controller",
                replace(g, "{plugin: test.pd, joints", "{plugin: pdx, joints"), 10,
                "controllers.baseline[0].plugin", "unknown controller plugin 'pdx'"},
        // Issue 16, item 15: a set written as one map (no list) keeps its lines.
        BadSpec{"set_as_a_map_bad_parameter",
                replace(g, "  baseline:\n    - {plugin: test.pd, joints: all, kp: 5.0, kd: 1.0}",
                        "  baseline: {plugin: test.pd, joints: all, kq: 5.0, kd: 1.0}"),
                9, "controllers.baseline[0].kq", "unknown parameter"},
        BadSpec{"set_is_a_number",
                replace(g, "  baseline:\n    - {plugin: test.pd, joints: all, kp: 5.0, kd: 1.0}",
                        "  baseline: 5"),
                9, "controllers.baseline", "expected a controller (a map with 'plugin:')"},
        BadSpec{
            "controller_list_bad",
            replace(g, "    - {plugin: test.pd, joints: all, kp: 5.0, kd: 1.0}", "    - [1, 2]"),
            10, "controllers.baseline[0]", "expected a component"},
        BadSpec{"unknown_stage", replace(g, "stage: compare", "stage: comparee"), 20,
                "study[1].stage", "unknown stage 'comparee'"},
        BadSpec{"unknown_set_in_compare", replace(g, "[baseline, tuned]", "[baseline, tunde]"), 20,
                "study[1].controllers", "unknown controller set 'tunde'"},
        BadSpec{"empty_search_range", replace(g, "kp: [1.0, 20.0]", "kp: [5.0, 5.0]"), 18,
                "study[0].candidate.search.kp", "empty range"},
        BadSpec{"infinite_search_bound", replace(g, "kp: [1.0, 20.0]", "kp: [10, .inf]"), 18,
                "study[0].candidate.search.kp", "not a finite number"},
        BadSpec{"nan_search_bound", replace(g, "kp: [1.0, 20.0]", "kp: [.nan, 20.0]"), 18,
                "study[0].candidate.search.kp", "not a finite number"},
        BadSpec{"log_range_nonpositive", replace(g, "kd: [0.1, 5.0, log]", "kd: [0.0, 5.0, log]"),
                18, "study[0].candidate.search.kd", "positive lower bound"},
        BadSpec{"search_unknown_parameter", replace(g, "kp: [1.0, 20.0]", "kq: [1.0, 20.0]"), 18,
                "study[0].candidate.search.kq", "has no parameter 'kq'"},
        BadSpec{"search_not_tunable", replace(g, "kp: [1.0, 20.0]", "bias: [1.0, 20.0]"), 18,
                "study[0].candidate.search.bias", "is not tunable"},
        BadSpec{"evaluations_zero", replace(g, "evaluations: 3", "evaluations: 0"), 19,
                "study[0].optimizer.evaluations", "out of range"},
        BadSpec{"unknown_optimizer", replace(g, "plugin: test.random", "plugin: gp_eii"), 19,
                "study[0].optimizer.plugin", "unknown optimizer plugin 'gp_eii'"},
        BadSpec{"unknown_stage_key",
                replace(g, "    from: baseline", "    from: baseline\n    form: x"), 15,
                "study[0].form", "unknown key 'form'"},
        BadSpec{"missing_plant",
                replace(g, "plant:\n  plugin: test.oscillator\n  stiffness: 4.0\n  duration: 2.0\n",
                        ""),
                1, "plant", "required key 'plant' is missing"},
        // Multi-case tune stages (issue 14): bad combinations of cases, aggregate and alpha.
        BadSpec{"cases_without_aggregate", replace(g, "    from: baseline\n", kFrom + kTwoCases),
                15, "study[0].aggregate", "required key 'aggregate' is missing: 2 episodes"},
        BadSpec{"aggregate_on_one_case",
                replace(g, "    from: baseline\n", kFrom + kOneCase + "    aggregate: mean\n"), 16,
                "study[0].aggregate", "an aggregate over a single case"},
        BadSpec{"aggregate_without_cases",
                replace(g, "    from: baseline\n", kFrom + "    aggregate: max\n"), 15,
                "study[0].aggregate", "an aggregate needs cases"},
        BadSpec{"unknown_aggregate",
                replace(g, "    from: baseline\n", kFrom + kTwoCases + "    aggregate: median\n"),
                16, "study[0].aggregate", "unknown value 'median'; allowed: mean, max, cvar"},
        BadSpec{"cvar_without_alpha",
                replace(g, "    from: baseline\n", kFrom + kTwoCases + "    aggregate: cvar\n"), 16,
                "study[0].alpha", "aggregate: cvar needs 'alpha'"},
        BadSpec{"cvar_alpha_out_of_range",
                replace(g, "    from: baseline\n",
                        kFrom + kTwoCases + "    aggregate: cvar\n    alpha: 1.5\n"),
                17, "study[0].alpha", "allowed: 0 < alpha <= 1"},
        BadSpec{"alpha_without_cvar",
                replace(g, "    from: baseline\n",
                        kFrom + kTwoCases + "    aggregate: mean\n    alpha: 0.2\n"),
                17, "study[0].alpha", "aggregate: cvar only"},
        // Issue 23, item 2: "" is the key of a candidate's aggregate row in the journal.
        BadSpec{"case_with_an_empty_name",
                replace(g, "    from: baseline\n",
                        kFrom + "    cases: {cases: [{name: '', plant: {mass: 0.5}}, {name: b, "
                                "plant: {mass: 2.0}}]}\n    aggregate: mean\n"),
                15, "study[0].cases.cases[0].name", "a case's name is empty"},
        BadSpec{"compare_names_a_set_twice",
                replace(g, "controllers: [baseline, tuned]}", "controllers: [baseline, baseline]}"),
                20, "study[1].controllers", "controller set 'baseline' is named twice"},
        BadSpec{"tune_sequential_names_a_joint_twice",
                replace(replace(g, "  - stage: tune\n", "  - stage: tune_sequential\n"),
                        "joints: [x]", "joints: [x, x]"),
                15, "study[0].joints", "joint 'x' is named twice"},
        BadSpec{"case_override_unknown_parameter",
                replace(g, "    from: baseline\n",
                        kFrom + "    cases: {cases: [{name: a, plant: {mas: 2.0}}]}\n"),
                15, "study[0].cases[a].plant.mas", "unknown parameter"},
        BadSpec{
            "held_out_case_tuned_on",
            replace(replace(g, "    from: baseline\n", kFrom + kTwoCases + "    aggregate: mean\n"),
                    "{stage: compare, controllers: [baseline, tuned]}",
                    "{stage: compare, controllers: [baseline, tuned], cases: {held_out: "
                    "{cases: [{name: again, plant: {mass: 2.0}}]}}}"),
            22, "study[1].cases.held_out",
            "held-out case 'again' is the same plant as training case 'heavy' of study[0]"},
        BadSpec{"held_out_case_is_the_tuned_plant",
                replace(g, "{stage: compare, controllers: [baseline, tuned]}",
                        "{stage: compare, controllers: [baseline, tuned], cases: {held_out: "
                        "{cases: [{name: base, plant: {stiffness: 4.0}}]}}}"),
                20, "study[1].cases.held_out", "is the same plant as the spec's plant"},
        BadSpec{"controller_parameter_combo",
                replace(g, "kp: 5.0, kd: 1.0", "kp: [5.0, 1.0], kd: 1.0"), 10,
                "controllers.baseline[0].kd", "kd must have as many values as kp"}),
    [](const ::testing::TestParamInfo<BadSpec>& info) { return info.param.name; });

// Only validation makes a ValidatedSpec, and what builds plugins from a spec takes nothing else:
// a plain Spec does not compile into a trial factory or a study.
static_assert(!std::is_constructible_v<ValidatedSpec, Spec>);
static_assert(!std::is_default_constructible_v<ValidatedSpec>);
static_assert(!std::is_constructible_v<TrialFactory, const Spec&, const Registry&>);
static_assert(!std::is_constructible_v<TrialFactories, const Spec&, const Registry&>);
static_assert(!std::is_constructible_v<Study, const Spec&, const Registry&, RunOptions>);
static_assert(std::is_constructible_v<Study, const ValidatedSpec&, const Registry&, RunOptions>);

// What validate_spec gives back has every plugin record its consumers read, the tune stage's
// candidate and optimizer included, and keeps them when reseeded.
TEST(Spec, AValidatedSpecHasTheRecordsItsConsumersRead) {
  testing::TempDir tmp;
  const auto file = tmp.write("spec.yaml", kGoodSpec);
  auto registry = testing::test_registry();
  ValidatedSpec spec = validate_spec(load_spec(file), *registry);
  spec.reseed(11);
  EXPECT_EQ(spec->seed, 11u);
  EXPECT_EQ(spec->plant.plugin_record().name, "test.oscillator");
  EXPECT_EQ(spec->objective.plugin_record().name, "test.iae");
  EXPECT_EQ(spec->controllers.at(0).entries.at(0).component.plugin_record().name, "test.pd");
  const TuneStageSpec& tune = spec->study.at(0).as<TuneStageSpec>();
  EXPECT_EQ(tune.candidate.plugin_record().name, "test.pd");
  EXPECT_EQ(tune.optimizer.plugin_record().name, "test.random");
}

TEST(Spec, GoodSpecValidatesAndResolvesPathsRelativeToTheSpec) {
  testing::TempDir tmp;
  const auto file = tmp.write("spec.yaml", kGoodSpec);
  auto registry = testing::test_registry();
  const ValidatedSpec spec = validate_spec(load_spec(file), *registry);
  EXPECT_EQ(spec->name, "good");
  EXPECT_EQ(spec->seed, 3u);
  EXPECT_DOUBLE_EQ(spec->plant.params.real("stiffness"), 4.0);
  EXPECT_DOUBLE_EQ(spec->plant.params.real("mass"), 1.0);  // default filled
  EXPECT_TRUE(spec->plant.params.entry("mass").defaulted);
  ASSERT_EQ(spec->study.size(), 2u);
  EXPECT_EQ(spec->study[0].as<TuneStageSpec>().search[1].log, true);
  EXPECT_EQ(spec->study[0].as<TuneStageSpec>().output, "tuned");
}

// Errors come in phases (docs/spec.md): the structure first, then every component's parameters.
// Within a phase every error is reported together; a later phase runs once the earlier is clean.
TEST(Spec, ReportsEveryErrorOfAPhaseTogether) {
  testing::TempDir tmp;
  std::string text = replace(kGoodSpec, "stiffness: 4.0", "stiffness: soft");
  text = replace(text, "duration: 2.0", "duration: -1");
  text = replace(text, "stage: compare", "stage: comparee");
  text = replace(text, "name: good", "name: [good]");
  const auto file = tmp.write("spec.yaml", text);
  auto registry = testing::test_registry();
  auto check = [&] { (void)validate_spec(load_spec(file), *registry); };
  // Structure: the listed name and the unknown stage, both; the parameters are not looked at yet.
  const auto structure = testing::thrown<InputError>(check, "unknown stage 'comparee'");
  ASSERT_TRUE(structure);
  ASSERT_EQ(structure->diagnostics().size(), 2u) << structure->what();
  EXPECT_EQ(structure->diagnostics()[0].key_path, "name");
  EXPECT_EQ(structure->diagnostics()[0].mark.line, 2);
  EXPECT_EQ(structure->diagnostics()[1].key_path, "study[1].stage");
  // Parameters: with the structure fixed, the two bad plant parameters come together.
  text = replace(text, "stage: comparee", "stage: compare");
  text = replace(text, "name: [good]", "name: good");
  tmp.write("spec.yaml", text);
  const auto parameters = testing::thrown<InputError>(check, "plant\\.stiffness");
  ASSERT_TRUE(parameters);
  ASSERT_EQ(parameters->diagnostics().size(), 2u) << parameters->what();
  std::set<std::pair<std::string, int>> found;
  for (const auto& d : parameters->diagnostics()) found.insert({d.key_path, d.mark.line});
  const std::set<std::pair<std::string, int>> expected{{"plant.stiffness", 6},
                                                       {"plant.duration", 7}};
  EXPECT_EQ(found, expected);
}

}  // namespace
}  // namespace simtune
