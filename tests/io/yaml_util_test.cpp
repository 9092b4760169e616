// What every YAML input of rotorftc goes through (io::load_yaml_string, load_yaml_file): keys
// given twice and NUL characters in strings are refused with the line (issue 23, item 9), and
// aliases are checked once each, so a "billion laughs" document is checked in linear time.
#include "rotorftc/io/yaml_util.hpp"

#include <gtest/gtest.h>

#include <string>

#include "rotorftc/text/error.hpp"

namespace rotorftc::io {
namespace {

std::string error_of(const std::string& text) {
  try {
    load_yaml_string(text, "f.yaml");
  } catch (const text::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlChecks, AKeyGivenTwiceIsRefusedNamingBothLines) {
  const std::string e = error_of("duration_s: 2\nname: x\nduration_s: 3\n");
  EXPECT_NE(e.find("f.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("'duration_s'"), std::string::npos) << e;
  EXPECT_NE(e.find("lines 1 and 3"), std::string::npos) << e;
}

TEST(YamlChecks, ANestedOrFlowDuplicateIsNamedWithItsPath) {
  const std::string e = error_of("controller:\n  rate_hz: 500\n  type: ndi\n  rate_hz: 250\n");
  EXPECT_NE(e.find("'controller.rate_hz'"), std::string::npos) << e;
  EXPECT_NE(e.find("lines 2 and 4"), std::string::npos) << e;
  const std::string f = error_of("faults:\n  - {rotor: 1, loss: 0.5, rotor: 2}\n");
  EXPECT_NE(f.find("'faults[0].rotor'"), std::string::npos) << f;
  EXPECT_NE(f.find("lines 2 and 2"), std::string::npos) << f;
  // The same text written two ways is the same key.
  EXPECT_NE(error_of("1: a\n\"1\": b\n").find("appears twice"), std::string::npos);
}

TEST(YamlChecks, TheSameKeyInDifferentMappingsIsFine) {
  EXPECT_EQ(error_of("faults:\n  - {rotor: 1, loss: 0.5}\n  - {rotor: 2, loss: 0.5}\n"
                     "a: {x: 1}\nb: {x: 1}\n"),
            "");
}

TEST(YamlChecks, ANulInAStringIsRefusedAndShown) {
  const std::string e = error_of("name: ok\nvehicle: \"../vehicles/s500.yaml\\0junk\"\n");
  EXPECT_NE(e.find("f.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("vehicle = '../vehicles/s500.yaml\\0junk'"), std::string::npos) << e;
  EXPECT_NE(e.find("NUL"), std::string::npos) << e;
  EXPECT_NE(error_of("list: [a, \"b\\0\"]\n").find("list[1]"), std::string::npos);
  EXPECT_NE(error_of("\"k\\0ey\": 1\n").find("NUL"), std::string::npos);
  EXPECT_NE(error_of("\"a\\0b\"").find("NUL"), std::string::npos);  // a --set value
}

TEST(YamlChecks, AliasesAreCheckedOncePerNode) {
  // Nine levels of nine aliases: 9^9 (387 million) leaves if every alias were walked again.
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string n = std::to_string(i);
    const std::string prev = "*l" + std::to_string(i - 1);
    text.append("l").append(n).append(": &l").append(n).append(" [").append(prev);
    for (int k = 1; k < 9; ++k) text.append(", ").append(prev);
    text.append("]\n");
  }
  EXPECT_EQ(error_of(text), "");
  // A defect inside an aliased node is still found.
  EXPECT_NE(error_of("a: &a {k: 1, k: 2}\nb: *a\n").find("appears twice"), std::string::npos);
}

}  // namespace
}  // namespace rotorftc::io
