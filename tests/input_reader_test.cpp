// The diagnosing reader a plugin gets (simtune/input_reader.hpp), used through the public header
// only: places (line, column, key path) of present and missing values, every problem of a pass
// together, typed values and their ranges, and the same file checks as simtune's own inputs.
#include "simtune/input_reader.hpp"

#include <gtest/gtest.h>

#include <string>

#include "expect_throws.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

// A plugin's data file as a third-party plant might have one.
constexpr const char* kGainTable = R"(table_version: 1
name: arm gains
rows:
  - {joint: elbow, kp: 120, kd: 8.5, enabled: yes}
  - joint: wrist_1
    kp: -3
    kd: lots
    colour: red
limits: {torque: [150, 150, 28]}
)";

std::string dump(const std::vector<Diagnostic>& problems) {
  std::string out;
  for (const auto& d : problems) out += d.str() + "\n";
  return out;
}

TEST(InputNodes, KnowTheirLineColumnAndKeyPath) {
  InputReader r("gain table");
  const InputNode root = r.parse(kGainTable, "gains.yaml");
  ASSERT_TRUE(root.is_map());
  EXPECT_EQ(root.path(), "");
  const InputNode kd = root["rows"][1]["kd"];
  EXPECT_EQ(kd.path(), "rows[1].kd");
  EXPECT_EQ(kd.mark().file, "gains.yaml");
  EXPECT_EQ(kd.mark().line, 7);
  EXPECT_EQ(kd.mark().column, 9);
  EXPECT_EQ(kd.text(), "lots");
  EXPECT_EQ(kd.shown(), "'lots'");
  EXPECT_EQ(root["rows"][0].shown(), "{joint: elbow, kp: 120, kd: 8.5, enabled: yes}");
  EXPECT_EQ(root["limits"]["torque"].size(), 3u);
  EXPECT_EQ(root["limits"]["torque"][2].as_number(), 28.0);
  // A missing key keeps the path it would have and points at the map it is missing from.
  const InputNode gone = root["rows"][0]["ki"];
  EXPECT_TRUE(gone.missing());
  EXPECT_EQ(gone.path(), "rows[0].ki");
  EXPECT_EQ(gone.mark().line, 4);
  EXPECT_EQ(gone.shown(), "nothing");
  // Indexing what is not a map or a list never throws (yaml-cpp's own subscript does).
  EXPECT_TRUE(root["name"]["x"][3].missing());
  EXPECT_TRUE(root["rows"][7].missing());
  EXPECT_EQ(root["rows"][7].path(), "rows[7]");
  std::vector<std::string> keys;
  for (const auto& e : root.entries()) keys.push_back(e.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"table_version", "name", "rows", "limits"}));
}

TEST(InputNodes, ReadScalarsAsYamlWritesThem) {
  InputReader r("values");
  const InputNode v =
      r.parse("a: 1.5e3\nb: .inf\nc: 7\nd: 7.5\ne: off\nf: maybe\ng: ~\n", "v.yaml");
  EXPECT_EQ(v["a"].as_number(), 1500.0);
  EXPECT_EQ(v["b"].as_number(), std::numeric_limits<double>::infinity());
  EXPECT_EQ(v["c"].as_integer(), 7);
  EXPECT_FALSE(v["d"].as_integer().has_value());
  EXPECT_EQ(v["e"].as_boolean(), false);
  EXPECT_FALSE(v["f"].as_boolean().has_value());
  EXPECT_FALSE(v["f"].as_number().has_value());
  EXPECT_TRUE(v["g"].is_null());
  EXPECT_EQ(v["g"].shown(), "null");
}

TEST(InputReaders, CollectEveryProblemOfAPassWithItsPlace) {
  InputReader r("gain table");
  const InputNode root = r.parse(kGainTable, "gains.yaml");
  r.only_keys(root, {"table_version", "name", "rows"});
  EXPECT_EQ(r.integer(root, "table_version", kRequired, 1, 1), 1);
  EXPECT_FALSE(r.number(root, "period", kOptional).has_value());  // optional: no problem
  for (const InputNode& row : r.list(root["rows"], "a list of rows")) {
    r.only_keys(row, {"joint", "kp", "kd", "enabled"});
    (void)r.choice(row, "joint", kRequired, {"elbow", "wrist_1"});
    (void)r.number(row, "kp", kRequired, NumberRange{0, 1e4, "N m/rad"});
    (void)r.number(row, "kd", kRequired);
    (void)r.boolean(row, "enabled", kOptional);
    (void)r.number(row, "ki", kRequired);
  }
  const auto& p = r.problems();
  ASSERT_EQ(p.size(), 6u) << dump(p);
  EXPECT_EQ(p[0].str(),
            "gains.yaml:9:1: limits: unknown key 'limits'; allowed: table_version, "
            "name, rows");
  EXPECT_EQ(p[1].str(), "gains.yaml:4:5: rows[0].ki: required key 'ki' is missing (a number)");
  EXPECT_EQ(p[2].str(),
            "gains.yaml:8:5: rows[1].colour: unknown key 'colour'; allowed: joint, "
            "kp, kd, enabled");
  EXPECT_EQ(p[3].str(),
            "gains.yaml:6:9: rows[1].kp: value -3 N m/rad is out of range; allowed: "
            "[0, 10000] N m/rad");
  EXPECT_EQ(p[4].str(), "gains.yaml:7:9: rows[1].kd: expected a number, found 'lots'");
  EXPECT_EQ(p[5].str(), "gains.yaml:5:5: rows[1].ki: required key 'ki' is missing (a number)");
  SIMTUNE_EXPECT_THROWS_MESSAGE(r.throw_if_problems(), InputError,
                                "gains\\.yaml:9:1: limits: unknown key(.|\n)*rows\\[1\\]\\.ki");
}

TEST(InputReaders, SayWhatWasFoundAndWhatIsAllowed) {
  InputReader r("settings");
  const InputNode root =
      r.parse("mode: fast\nn: 2.5\nm: 0\nxyz: [1, 2]\nw: [1, a, 3]\nlist: 3\nname: [a, {b: 1}]\n",
              "s.yaml");
  EXPECT_FALSE(r.choice(root, "mode", kRequired, {"slow", "exact"}, "mode of integration"));
  EXPECT_FALSE(r.integer(root, "n", kRequired));
  EXPECT_FALSE(r.integer(root, "m", kRequired, 1));
  EXPECT_FALSE(r.numbers(root["xyz"], 3));
  EXPECT_FALSE(r.numbers(root["w"], 3));
  EXPECT_TRUE(r.list(root["list"], "a list of steps").empty());
  EXPECT_EQ(r.names(root["name"]), std::vector<std::string>{"a"});
  EXPECT_FALSE(r.expect_map(root["xyz"], "the base's start pose"));
  const auto& p = r.problems();
  ASSERT_EQ(p.size(), 8u) << dump(p);
  EXPECT_EQ(p[0].message, "unknown mode of integration 'fast'; allowed: slow, exact");
  EXPECT_EQ(p[1].message, "expected an integer, found '2.5'");
  EXPECT_EQ(p[2].message, "value 0 is out of range; allowed: >= 1");
  EXPECT_EQ(p[3].message, "expected a list of 3 numbers, found [1, 2]");
  EXPECT_EQ(p[4].key_path, "w[1]");
  EXPECT_EQ(p[4].message, "expected a number, found 'a'");
  EXPECT_EQ(p[5].message, "expected a list of steps (a list), found '3'");
  EXPECT_EQ(p[6].key_path, "name[1]");
  EXPECT_EQ(p[6].message, "expected a name, found {b: 1}");
  EXPECT_EQ(p[7].message, "expected the base's start pose (a map), found [1, 2]");
}

TEST(InputReaders, NonFiniteNumbersAreRefused) {
  InputReader r("settings");
  const InputNode root = r.parse("a: .nan\nb: -.inf\n", "s.yaml");
  EXPECT_FALSE(r.number(root, "a", kRequired));
  EXPECT_FALSE(r.number(root, "b", kRequired));
  ASSERT_EQ(r.problems().size(), 2u);
  EXPECT_EQ(r.problems()[0].message, "expected a finite number, found '.nan'");
}

TEST(InputReaders, LoadAFileWithTheChecksOfSimtunesOwnInputs) {
  testing::TempDir tmp;
  InputReader r("gain table");
  // Duplicate keys, which yaml-cpp accepts silently, are refused with both lines.
  const auto twice = tmp.write("twice.yaml", "kp: 1\nkd: 2\nkp: 3\n");
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)r.load(twice.string()), InputError,
                                "twice\\.yaml:3:1: kp: key 'kp' given twice in one map: first at "
                                "line 1");
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)r.load("/dev/zero"), InputError,
                                "the gain table file is a character device");
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)r.parse("a: [1, 2\n", "broken.yaml"), InputError,
                                "broken\\.yaml:2:1: not valid YAML");
  const auto good = tmp.write("good.yaml", "kp: 4\n");
  EXPECT_EQ(r.number(r.load(good.string()), "kp", kRequired), 4.0);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.what(), "gain table");
}

TEST(InputReaders, NodesOutliveTheirReader) {
  InputNode kept;
  {
    InputReader r("values");
    kept = r.parse("a: {b: [1, 2, 3]}\n", "v.yaml")["a"]["b"];
  }
  ASSERT_TRUE(kept.is_list());
  EXPECT_EQ(kept[2].as_number(), 3.0);
  EXPECT_EQ(kept.path(), "a.b");
}

TEST(InputReaders, NumbersInMessagesAndRanges) {
  EXPECT_EQ(InputReader::number_text(0.0025), "0.0025");
  EXPECT_EQ(InputReader::number_text(1e6), "1e+06");
  EXPECT_EQ(InputReader::range_text(NumberRange{0, 1, "s"}), "[0, 1] s");
  EXPECT_EQ(InputReader::range_text(NumberRange{1, std::numeric_limits<double>::infinity(), ""}),
            ">= 1");
  EXPECT_EQ(InputReader::joined({"a", "b", "c"}), "a, b, c");
}

}  // namespace
}  // namespace simtune
