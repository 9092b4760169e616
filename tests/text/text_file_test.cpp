// Bounded reading of input files, checked integer parsing and UTF-8 validation: each test is the
// failure it prevents (a file read whole without bound, an integer that overflows, a name that
// breaks the JSON writer).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include "rotorftc/text/error.hpp"
#include "rotorftc/text/text_file.hpp"

namespace rotorftc::text {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("rotorftc_text_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  }
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseInteger, AcceptsWholeNumbersWithinTheTypeAndTheBounds) {
  long long v = 0;
  EXPECT_TRUE(parse_integer(" +42 ", &v));
  EXPECT_EQ(v, 42);
  EXPECT_TRUE(parse_integer("-9223372036854775808", &v));
  EXPECT_EQ(v, std::numeric_limits<long long>::min());
  int i = 0;
  EXPECT_TRUE(parse_integer("8", &i, 1, 8));
  EXPECT_EQ(i, 8);
}

TEST(ParseInteger, RefusesOverflowFractionsExponentsAndJunkWithoutTouchingTheOutput) {
  long long v = 7;
  for (const char* s : {"9223372036854775808", "-9223372036854775809",
                        "99999999999999999999999999", "1.0", "1e3", "0x10", "12abc", "", " ",
                        "+", "++1", "+-1", "- 1"})
    EXPECT_FALSE(parse_integer(s, &v)) << s;
  EXPECT_EQ(v, 7);
  int i = 0;
  EXPECT_FALSE(parse_integer("2147483648", &i));
  EXPECT_FALSE(parse_integer("9", &i, 1, 8));
  EXPECT_FALSE(parse_integer("0", &i, 1, 8));
  unsigned u = 0;
  EXPECT_FALSE(parse_integer("-1", &u));
}

TEST(Utf8, AcceptsValidTextAndRefusesEveryMalformedForm) {
  EXPECT_TRUE(valid_utf8("plain ascii"));
  EXPECT_TRUE(valid_utf8("\xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x81"));  // été € 🚁
  EXPECT_TRUE(valid_utf8("\xf4\x8f\xbf\xbf"));                                // U+10FFFF
  for (const char* bad : {"\xff", "\xfe\xff", "\xc0\x80", "\xc1\xbf",  // overlong 2-byte
                          "\xe0\x80\x80",                              // overlong 3-byte
                          "\xed\xa0\x80",                              // a surrogate
                          "\xf0\x80\x80\x80",                          // overlong 4-byte
                          "\xf4\x90\x80\x80",                          // past U+10FFFF
                          "\xc3", "\xe2\x82", "a\x80", "\xc3\x28"})
    EXPECT_FALSE(valid_utf8(bad)) << bad;
  EXPECT_EQ(invalid_utf8_at("ab\xff"), 2u);
  const std::string msg = error_of([] { require_utf8("ab\xff", "name"); });
  EXPECT_NE(msg.find("name = 'ab\\xff': not valid UTF-8 (byte 0xff at offset 2)"),
            std::string::npos)
      << msg;
}

TEST(ReadTextFile, ReadsUpToTheCapAndRefusesOneByteMore) {
  Scratch s;
  const std::string at_cap = s.write("a.yaml", std::string(1000, 'x'));
  EXPECT_EQ(read_text_file(at_cap, 1000).size(), 1000u);
  const std::string over = s.write("b.yaml", std::string(1001, 'x'));
  EXPECT_NE(error_of([&] { read_text_file(over, 1000); }).find("larger than the limit"),
            std::string::npos);
}

TEST(ReadTextFile, NamesTheLineOfBinaryOrNonUtf8Content) {
  Scratch s;
  const std::string bin = s.write("bin.yaml", "a: 1\nb: 2\n\x01\n");
  EXPECT_NE(error_of([&] { read_text_file(bin); }).find("bin.yaml:3: binary content"),
            std::string::npos);
  const std::string latin1 = s.write("l1.yaml", "a: 1\nname: caf\xe9\n");
  EXPECT_NE(error_of([&] { read_text_file(latin1); }).find("l1.yaml:2: not valid UTF-8"),
            std::string::npos);
}

TEST(ReadTextFile, RefusesDirectoriesMissingFilesAndEndlessDevices) {
  Scratch s;
  EXPECT_NE(error_of([&] { read_text_file(s.dir.string()); }).find("is a directory"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_text_file((s.dir / "none").string()); }).find("no such file"),
            std::string::npos);
  EXPECT_NE(error_of([] { read_text_file("/dev/zero"); }).find("binary content"),
            std::string::npos);
  // /dev/urandom soon has a control byte; a text device that never ends would hit the cap.
  EXPECT_NE(error_of([] { read_text_file("/dev/urandom"); }), "");
}

TEST(LineReader, GivesLinesAndTellsWhetherTheLastWasCutShort) {
  Scratch s;
  const std::string f = s.write("r.csv", "h\r\nrow1\n\nrow3");
  LineReader in(f, 100, 1000);
  std::string line;
  bool term = false;
  ASSERT_TRUE(in.next(&line, &term));
  EXPECT_EQ(line, "h\r");
  EXPECT_TRUE(term);
  ASSERT_TRUE(in.next(&line, &term));
  EXPECT_EQ(line, "row1");
  ASSERT_TRUE(in.next(&line, &term));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(in.next(&line, &term));
  EXPECT_EQ(line, "row3");
  EXPECT_FALSE(term);
  EXPECT_EQ(in.line_number(), 4);
  EXPECT_FALSE(in.next(&line, &term));
}

TEST(LineReader, RefusesALineLongerThanItsCapAndAFileLongerThanItsCap) {
  Scratch s;
  const std::string f = s.write("long.csv", "ok\n" + std::string(200 * 1024, 'x') + "\n");
  LineReader in(f, 64 * 1024, 1u << 30);
  std::string line;
  bool term = false;
  ASSERT_TRUE(in.next(&line, &term));
  std::string msg;
  try {
    in.next(&line, &term);
  } catch (const InputError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("long.csv:2: a line longer than 65536 bytes"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { LineReader big(f, 1u << 20, 1000); }).find("larger than the limit"),
            std::string::npos);
  // /dev/zero: refused on its first chunk, never read to the end.
  EXPECT_NE(error_of([] {
              LineReader z("/dev/zero", 1u << 20, std::uint64_t{1} << 40);
              std::string l;
              bool t = false;
              while (z.next(&l, &t)) {
              }
            }).find("binary content"),
            std::string::npos);
}


// The sanitizer build compiles at -O1 with -Werror, where GCC 12 warns (-Wmaybe-uninitialized)
// inside libstdc++'s <regex>: a file that includes it builds in release and breaks CI's second
// configuration. This walks every C++ file of the tree so the release build catches it too.
TEST(TextFiles, NoSourceIncludesRegex) {
  const fs::path root = ROTORFTC_SOURCE_DIR;
  int files = 0;
  for (const char* dir : {"src", "tests", "bench", "fuzz", "python", "examples"}) {
    if (!fs::exists(root / dir)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
      const auto ext = entry.path().extension();
      if (!entry.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".h")) continue;
      ++files;
      std::ifstream in(entry.path());
      std::string line;
      for (int n = 1; std::getline(in, line); ++n) {
        const auto hash = line.find_first_not_of(" \t");
        if (hash == std::string::npos || line[hash] != '#') continue;
        EXPECT_EQ(line.find("<regex>"), std::string::npos) << entry.path() << ":" << n;
      }
    }
  }
  EXPECT_GT(files, 100);  // the walk found the tree
}

}  // namespace
}  // namespace rotorftc::text
