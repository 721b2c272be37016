// The compact documents behind InputReader::load() and parse(): read against yaml-cpp's own tree
// (what the reader used before, and what the spec loaders still use) node by node, and the memory
// they take against the text they come from.
#include "spec/yaml_document.hpp"

#include <gtest/gtest.h>

#include <string>

#include "simtune/input_reader.hpp"
#include "spec/input_node_yaml.hpp"

namespace simtune {
namespace {

// Everything InputNode answers about `n` and, recursively, its children, as one text.
std::string walk(const InputNode& n) {
  // Appended piece by piece: GCC 12 at -O3 warns (-Wrestrict, falsely) on one long '+' chain.
  std::string out = "<";
  for (const std::string& piece :
       {std::to_string(static_cast<int>(n.kind())), n.path(), std::to_string(n.mark().line),
        std::to_string(n.mark().column), n.shown(), std::to_string(n.size())})
    out += piece + " ";
  if (auto v = n.as_number()) out += " number " + std::to_string(*v);
  if (auto v = n.as_integer()) out += " integer " + std::to_string(*v);
  if (auto v = n.as_boolean()) out += std::string(" boolean ") + (*v ? "true" : "false");
  out += " text '" + n.text() + "'";
  for (const InputNode::Entry& e : n.entries()) {
    out += " key[" + e.key + "]" + walk(e.key_node) + walk(e.value);
    out += " lookup" + walk(n[e.key]);
  }
  for (const InputNode& item : n.items()) out += walk(item);
  // A missing key or item keeps the path it would have and the place of the nearest node.
  if (!n.missing()) {
    for (const InputNode& absent : {n["no_such_key"], n[n.size() + 3]})
      out += " absent " + absent.path() + " @" + std::to_string(absent.mark().line) + ":" +
             std::to_string(absent.mark().column) + " " + absent.shown();
  }
  return out + ">";
}

TEST(YamlDocument, AnswersAsYamlCppsTreeOnEveryKindOfNode) {
  const char* texts[] = {
      "",
      "~\n",
      "just text\n",
      "a: 1\nb: [1, 2.5, -3e2, .inf, -.nan, 0x1f]\nc: {d: yes, e: off, f: maybe}\n",
      "list:\n  - {joint: elbow, kp: 120}\n  - joint: 'wrist 1'\n    kp: \"-3\"\n    kd:\n"
      "  - []\n  - {}\n",
      "base: &b {mass: 2, inertia: [1, 2, 3]}\narm: *b\nboth: [*b, *b]\n",
      "tagged: !custom 5\nseq: !!seq [a, b]\nempty_key: {? [x, y] : 1, '': 2}\n",
      "text: |\n  line one\n  line two\nfolded: >\n  a\n  b\nq: 'it''s'\n",
      "[1, [2, [3, [4]]], {a: {b: {c: ~}}}]\n",
      "--- {first: 1}\n--- {second: 2}\n",
  };
  for (const char* text : texts) {
    SCOPED_TRACE(text);
    InputReader r("test input");
    const InputNode compact = r.parse(text, "in.yaml");
    const InputNode tree = parse_yaml_tree(text, "in.yaml");
    EXPECT_EQ(walk(compact), walk(tree));
    // The core's yaml_node() of a compact node is the same document (emitted alike).
    YAML::Emitter a;
    a << YAML::Flow << yaml_node(compact);
    YAML::Emitter b;
    b << YAML::Flow << yaml_node(tree);
    EXPECT_STREQ(a.c_str(), b.c_str());
  }
}

TEST(YamlDocument, KeepsAnAliasAsAReferenceNotACopy) {
  // Ten levels of "each list holds the previous one twice" (2^10 copies when expanded); the
  // document holds each list once, and the walk still reaches the innermost value.
  std::string text = "l0: &a0 [x]\n";
  for (int i = 1; i <= 10; ++i) {
    const std::string self = std::to_string(i);
    const std::string previous = std::to_string(i - 1);
    text += "l" + self + ": &a" + self;
    text += " [*a" + previous + ", *a" + previous + "]\n";
  }
  const auto doc = YamlDocument::parse(text);
  EXPECT_LT(doc->memory_bytes(), 2000u);
  InputReader r("test input");
  InputNode n = r.parse(text, "in.yaml")["l10"];
  for (int i = 0; i < 10; ++i) n = n[1];
  EXPECT_EQ(n[0].text(), "x");
  EXPECT_EQ(n[0].path(), "l10[1][1][1][1][1][1][1][1][1][1][0]");
}

TEST(YamlDocument, TakesMemoryInProportionToItsText) {
  // A scenario of many short moves, the shape that took yaml-cpp's tree 80 times the text (a
  // node costs 20 bytes here, 4 more as a child, plus its text).
  for (int moves : {1000, 30000}) {
    std::string text = "scenario_version: 1\njoints:\n  moves:\n";
    for (int i = 0; i < moves; ++i)
      text += "    - {time: " + std::to_string(i) +
              ", duration: 0.5, shape: cubic, target: {elbow: " + std::to_string(i % 7) + "}}\n";
    const auto doc = YamlDocument::parse(text);
    SCOPED_TRACE(moves);
    EXPECT_LE(doc->memory_bytes(), 6 * text.size());
    InputReader r("scenario");
    const InputNode list = r.parse(text, "s.yaml")["joints"]["moves"];
    ASSERT_EQ(list.size(), static_cast<std::size_t>(moves));
    const InputNode last = list[static_cast<std::size_t>(moves - 1)];
    EXPECT_EQ(last["target"]["elbow"].as_number(), (moves - 1) % 7);
    EXPECT_EQ(last.mark().line, moves + 3);
    EXPECT_EQ(last["target"]["elbow"].path(),
              "joints.moves[" + std::to_string(moves - 1) + "].target.elbow");
  }
}

}  // namespace
}  // namespace simtune
