// tp::params::Registry: declaration, bounds, typed parsing, YAML loading (nested -> dotted names,
// unknown keys, non-scalars, ignore prefixes, files), the table, and load_config_files.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "params/params.hpp"

using tp::params::ParamError;
using tp::params::Registry;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/tp_params_" + name;
  std::ofstream(path) << text;
  return path;
}

/// The message of the ParamError `f` throws; fails the test when it throws nothing.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ParamError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ParamError thrown";
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct Sample {
  double gain = 1.5;
  int count = 3;
  bool enabled = false;
  std::string mode = "fast";
  std::string label = "free";

  void declare(Registry& r, const std::string& p) {
    r.add(p + "gain", &gain, "1/s", 0.0, 10.0, "a gain")
        .add(p + "count", &count, "-", 1, 5, "a count")
        .add(p + "enabled", &enabled, "a switch")
        .add(p + "mode", &mode, "a choice", {"fast", "slow"})
        .add(p + "label", &label, "free text");
  }
};

}  // namespace

TEST(Registry, DeclaresEveryNameOnceInOrder) {
  Registry r;
  Sample s;
  s.declare(r, "a.");
  EXPECT_EQ(r.names(),
            (std::vector<std::string>{"a.gain", "a.count", "a.enabled", "a.mode", "a.label"}));
  EXPECT_TRUE(r.has("a.gain"));
  EXPECT_FALSE(r.has("a.missing"));
  EXPECT_FALSE(r.has("a"));
}

TEST(Registry, DoubleBoundsAreInclusive) {
  Registry r;
  Sample s;
  s.declare(r, "");
  r.set("gain", "0");
  EXPECT_EQ(s.gain, 0.0);
  r.set("gain", "10");
  EXPECT_EQ(s.gain, 10.0);
  r.set("gain", "2.25");
  EXPECT_EQ(s.gain, 2.25);
  EXPECT_TRUE(contains(error_of([&] { r.set("gain", "10.000001"); }), "gain"));
  EXPECT_TRUE(contains(error_of([&] { r.set("gain", "-1e-9"); }), "outside [0, 10]"));
  EXPECT_EQ(s.gain, 2.25) << "a rejected value must leave the member unchanged";
}

TEST(Registry, IntBoundsAreInclusiveAndOnlyIntegersParse) {
  Registry r;
  Sample s;
  s.declare(r, "");
  r.set("count", "1");
  EXPECT_EQ(s.count, 1);
  r.set("count", "5");
  EXPECT_EQ(s.count, 5);
  EXPECT_TRUE(contains(error_of([&] { r.set("count", "6"); }), "outside [1, 5]"));
  EXPECT_TRUE(contains(error_of([&] { r.set("count", "0"); }), "count"));
  EXPECT_TRUE(contains(error_of([&] { r.set("count", "2.5"); }), "not an integer"));
  EXPECT_TRUE(contains(error_of([&] { r.set("count", "three"); }), "not an integer"));
  EXPECT_TRUE(contains(error_of([&] { r.set("count", "99999999999999999999"); }), "count"));
  EXPECT_EQ(s.count, 5);
}

TEST(Registry, BoolAcceptsTheUsualSpellingsOnly) {
  Registry r;
  Sample s;
  s.declare(r, "");
  for (const char* t : {"true", "1", "yes", "on"}) {
    s.enabled = false;
    r.set("enabled", t);
    EXPECT_TRUE(s.enabled) << t;
  }
  for (const char* t : {"false", "0", "no", "off"}) {
    s.enabled = true;
    r.set("enabled", t);
    EXPECT_FALSE(s.enabled) << t;
  }
  EXPECT_TRUE(contains(error_of([&] { r.set("enabled", "maybe"); }), "not a boolean"));
  EXPECT_TRUE(contains(error_of([&] { r.set("enabled", "2"); }), "enabled"));
}

TEST(Registry, StringChoicesAreEnforcedAndFreeTextIsNot) {
  Registry r;
  Sample s;
  s.declare(r, "");
  r.set("mode", "slow");
  EXPECT_EQ(s.mode, "slow");
  const auto why = error_of([&] { r.set("mode", "medium"); });
  EXPECT_TRUE(contains(why, "mode")) << why;
  EXPECT_TRUE(contains(why, "fast|slow")) << why;
  EXPECT_EQ(s.mode, "slow");
  r.set("label", "anything at all");
  EXPECT_EQ(s.label, "anything at all");
}

TEST(Registry, DefaultOutsideBoundsIsRejectedAtDeclaration) {
  Registry r;
  double d = 11.0;
  auto why = error_of([&] { r.add("d", &d, "m", 0.0, 10.0, "doc"); });
  EXPECT_TRUE(contains(why, "d: default 11 outside [0, 10]")) << why;
  double nan = std::nan("");
  why = error_of([&] { r.add("nan", &nan, "m", 0.0, 10.0, "doc"); });
  EXPECT_TRUE(contains(why, "nan")) << why;
  int i = 0;
  why = error_of([&] { r.add("i", &i, "-", 1, 4, "doc"); });
  EXPECT_TRUE(contains(why, "i: default")) << why;
  EXPECT_FALSE(r.has("d"));
  EXPECT_FALSE(r.has("nan"));
  EXPECT_FALSE(r.has("i"));
}

// The string overload checks its default against the choices, like the double and int ones.
TEST(Registry, StringDefaultNotAmongChoicesIsRejectedAtDeclaration) {
  Registry r;
  std::string c = "red";
  const auto why = error_of([&] { r.add("c", &c, "doc", {"green", "blue"}); });
  EXPECT_TRUE(contains(why, "c")) << why;
  EXPECT_FALSE(r.has("c"));
}

TEST(Registry, DeclaredTwiceIsAnError) {
  Registry r;
  double a = 1, b = 2;
  r.add("x.a", &a, "m", 0, 10, "first");
  const auto why = error_of([&] { r.add("x.a", &b, "m", 0, 10, "second"); });
  EXPECT_EQ(why, "x.a: declared twice");
  bool f = false;
  EXPECT_THROW(r.add("x.a", &f, "again, another type"), ParamError);
}

TEST(Registry, SetUnknownNameIsAnError) {
  Registry r;
  Sample s;
  s.declare(r, "");
  EXPECT_EQ(error_of([&] { r.set("gian", "1"); }), "gian: unknown parameter");
}

TEST(Registry, NanAndInfinityTextIsRejected) {
  Registry r;
  Sample s;
  s.declare(r, "");
  for (const char* t : {"nan", "NaN", "inf", "-inf", "infinity", "1e999", "", "1.0x", "1,5"}) {
    const auto why = error_of([&] { r.set("gain", t); });
    EXPECT_TRUE(contains(why, "gain")) << t << ": " << why;
  }
  EXPECT_EQ(s.gain, 1.5);
  const auto why = error_of([&] { r.load_yaml(YAML::Load("gain: .nan")); });
  EXPECT_TRUE(contains(why, "not a finite number")) << why;
  EXPECT_THROW(r.load_yaml(YAML::Load("gain: .inf")), ParamError);
  EXPECT_EQ(s.gain, 1.5);
}

TEST(Registry, SetAssignment) {
  Registry r;
  Sample s;
  s.declare(r, "c.");
  r.set_assignment("c.gain=4.5");
  EXPECT_EQ(s.gain, 4.5);
  r.set_assignment("c.label=a=b");  // the first '=' splits
  EXPECT_EQ(s.label, "a=b");
  EXPECT_TRUE(contains(error_of([&] { r.set_assignment("c.gain"); }), "expected name=value"));
  EXPECT_TRUE(contains(error_of([&] { r.set_assignment("=4"); }), "expected name=value"));
  EXPECT_TRUE(contains(error_of([&] { r.set_assignment("c.gain="); }), "c.gain"));
  EXPECT_EQ(error_of([&] { r.set_assignment("c.nope=1"); }), "c.nope: unknown parameter");
  EXPECT_EQ(s.gain, 4.5);
}

TEST(Registry, LoadYamlNestedMappingsGiveDottedNames) {
  Registry r;
  Sample s;
  s.declare(r, "outer.inner.");
  r.load_yaml(YAML::Load(
      "outer:\n  inner:\n    gain: 7.5\n    count: 2\n    enabled: true\n    mode: slow\n"));
  EXPECT_EQ(s.gain, 7.5);
  EXPECT_EQ(s.count, 2);
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.mode, "slow");
  // A flow mapping and an already-dotted key mean the same names.
  r.load_yaml(YAML::Load("outer: {inner: {gain: 0.5}}\nouter.inner.count: 4\n"));
  EXPECT_EQ(s.gain, 0.5);
  EXPECT_EQ(s.count, 4);
}

TEST(Registry, LoadYamlEmptyDocumentChangesNothingAndNonMappingIsAnError) {
  Registry r;
  Sample s;
  s.declare(r, "");
  r.load_yaml(YAML::Load(""));
  EXPECT_EQ(s.gain, 1.5);
  EXPECT_THROW(r.load_yaml(YAML::Load("[1, 2]")), ParamError);
  EXPECT_THROW(r.load_yaml(YAML::Load("just text")), ParamError);
}

TEST(Registry, LoadYamlUnknownKeyNamesTheKey) {
  Registry r;
  Sample s;
  s.declare(r, "ctl.");
  const auto why = error_of([&] { r.load_yaml(YAML::Load("ctl:\n  gain: 2\n  gainn: 3\n")); });
  EXPECT_EQ(why, "ctl.gainn: unknown parameter");
}

TEST(Registry, LoadYamlNonScalarValueIsAnError) {
  Registry r;
  Sample s;
  s.declare(r, "");
  auto why = error_of([&] { r.load_yaml(YAML::Load("gain: [1, 2]")); });
  EXPECT_EQ(why, "gain: expected a single value");
  why = error_of([&] { r.load_yaml(YAML::Load("gain: ~")); });
  EXPECT_EQ(why, "gain: expected a single value");
  // A mapping under a declared leaf name flattens into an unknown deeper name.
  why = error_of([&] { r.load_yaml(YAML::Load("gain: {x: 1}")); });
  EXPECT_EQ(why, "gain.x: unknown parameter");
  EXPECT_EQ(s.gain, 1.5);
}

TEST(Registry, LoadYamlOutOfBoundsNamesTheKey) {
  Registry r;
  Sample s;
  s.declare(r, "v.");
  const auto why = error_of([&] { r.load_yaml(YAML::Load("v: {count: 9}")); });
  EXPECT_EQ(why, "v.count: 9 is outside [1, 5]");
}

TEST(Registry, IgnorePrefixesSkipOnlyUndeclaredKeysUnderThem) {
  Registry r;
  Sample s;
  s.declare(r, "mine.");
  r.load_yaml(YAML::Load("mine: {gain: 3}\nother:\n  x: 1\n  y: [1, 2]\n"), {"other."});
  EXPECT_EQ(s.gain, 3.0);
  // "others." does not start with "other.": still unknown.
  EXPECT_EQ(error_of([&] { r.load_yaml(YAML::Load("others: {x: 1}"), {"other."}); }),
            "others.x: unknown parameter");
  // A declared key under an ignored prefix is still set (and still checked).
  r.load_yaml(YAML::Load("mine: {gain: 4}"), {"mine."});
  EXPECT_EQ(s.gain, 4.0);
  EXPECT_THROW(r.load_yaml(YAML::Load("mine: {gain: 40}"), {"mine."}), ParamError);
  // An undeclared key under "mine." with "mine." ignored is skipped.
  r.load_yaml(YAML::Load("mine: {typo: 4}"), {"mine."});
}

TEST(Registry, LoadYamlFileMissingFileNamesTheFile) {
  Registry r;
  Sample s;
  s.declare(r, "");
  const std::string path = ::testing::TempDir() + "/tp_params_does_not_exist.yaml";
  const auto why = error_of([&] { r.load_yaml_file(path); });
  EXPECT_EQ(why.rfind(path + ": ", 0), 0u) << why;
}

TEST(Registry, LoadYamlFileMalformedYamlNamesTheFile) {
  Registry r;
  Sample s;
  s.declare(r, "");
  const auto path = write_file("malformed.yaml", "gain: [1, 2\ncount: 3\n");
  const auto why = error_of([&] { r.load_yaml_file(path); });
  EXPECT_EQ(why.rfind(path + ": ", 0), 0u) << why;
  EXPECT_EQ(s.gain, 1.5);
}

TEST(Registry, LoadYamlFileBadValueNamesFileAndKey) {
  Registry r;
  Sample s;
  s.declare(r, "");
  const auto path = write_file("badvalue.yaml", "gain: 2\nmode: warp\n");
  const auto why = error_of([&] { r.load_yaml_file(path); });
  EXPECT_EQ(why.rfind(path + ": mode: 'warp' is not one of fast|slow", 0), 0u) << why;
}

TEST(Registry, LoadYamlFileSetsValues) {
  Registry r;
  Sample s;
  s.declare(r, "g.");
  const auto path = write_file("good.yaml", "# comment\ng:\n  gain: 9.75\n  label: \"x y\"\n");
  r.load_yaml_file(path);
  EXPECT_EQ(s.gain, 9.75);
  EXPECT_EQ(s.label, "x y");
}

namespace {
/// The table line whose first field is `name` ("" when none).
std::string table_line(const std::string& table, const std::string& name) {
  std::size_t pos = 0;
  while (pos < table.size()) {
    const auto end = table.find('\n', pos);
    const std::string line = table.substr(pos, end == std::string::npos ? end : end - pos);
    if (line.rfind(name + " ", 0) == 0) return line;
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  return "";
}
}  // namespace

TEST(Registry, TableListsEveryNameWithUnitValueDefaultAndBounds) {
  Registry r;
  Sample s;
  s.declare(r, "t.");
  r.set("t.gain", "2.5");
  const std::string table = r.table();
  EXPECT_EQ(table.rfind("name", 0), 0u) << "header first:\n" << table;
  for (const auto& n : r.names()) {
    EXPECT_FALSE(table_line(table, n).empty()) << n << " missing from\n" << table;
  }
  const auto gain = table_line(table, "t.gain");
  EXPECT_TRUE(contains(gain, " 2.5 ")) << gain;  // value
  EXPECT_TRUE(contains(gain, " 1.5 ")) << gain;  // default
  EXPECT_TRUE(contains(gain, " 1/s ")) << gain;  // unit
  EXPECT_TRUE(contains(gain, "[0, 10]")) << gain;
  EXPECT_TRUE(contains(gain, "a gain")) << gain;
  EXPECT_TRUE(contains(table_line(table, "t.count"), "[1, 5]"));
  EXPECT_TRUE(contains(table_line(table, "t.enabled"), "true|false"));
  EXPECT_TRUE(contains(table_line(table, "t.mode"), "fast|slow"));
  // header + 5 parameters
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 6);
}

TEST(LoadConfigFiles, SkipsKnownSectionsTheRegistryDoesNotDeclare) {
  Registry r;
  Sample s;
  s.declare(r, "control.");
  const auto base = write_file("base.yaml",
                               "control: {gain: 2, count: 2}\n"
                               "guidance: {rate_hz: 20, anything: [1, 2]}\n"
                               "plant: {x: 1}\n");
  const auto over = write_file("over.yaml", "control: {gain: 3}\n");
  tp::params::load_config_files(r, {base, over}, {"control.", "guidance.", "plant."});
  EXPECT_EQ(s.gain, 3.0) << "later files win";
  EXPECT_EQ(s.count, 2) << "earlier values survive what later files do not set";
}

TEST(LoadConfigFiles, RejectsUnknownSectionsAndUnknownKeysInDeclaredSections) {
  Registry r;
  Sample s;
  s.declare(r, "control.");
  const auto unknown_section = write_file("unknown_section.yaml", "contrl: {gain: 2}\n");
  auto why = error_of([&] {
    tp::params::load_config_files(r, {unknown_section}, {"control.", "guidance."});
  });
  EXPECT_TRUE(contains(why, unknown_section)) << why;
  EXPECT_TRUE(contains(why, "contrl.gain: unknown parameter")) << why;
  // control. is declared, so a typo inside it is not skipped.
  const auto typo = write_file("typo.yaml", "control: {gian: 2}\n");
  why = error_of([&] { tp::params::load_config_files(r, {typo}, {"control.", "guidance."}); });
  EXPECT_TRUE(contains(why, "control.gian: unknown parameter")) << why;
}
