// The validators of numeric flags (src/app/cli_support.hpp): a floating-point flag takes
// a finite number within its bounds, an integer flag a whole decimal number within its range; the
// message says what was expected and what came. Through CLI11 as well: the error names the flag.

#include "app/cli_support.hpp"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace softplan::app {
namespace {

TEST(FiniteNumber, AcceptsFiniteNumbersWithinTheBounds) {
  for (const char* text : {"1", "0.5", "1e3", "-0", "+2", "0x1p3", "1e-300"}) {
    EXPECT_EQ(check_finite_number(text, NumberBounds::any()), "") << text;
  }
  EXPECT_EQ(check_finite_number("30", NumberBounds::positive()), "");
  EXPECT_EQ(check_finite_number("0", NumberBounds::non_negative()), "");
  EXPECT_EQ(check_finite_number("179", NumberBounds::closed(1, 179)), "");
  EXPECT_EQ(check_finite_number("1", NumberBounds::closed(1, 179)), "");
}

TEST(FiniteNumber, RejectsNanInfOverflowAndOutOfRange) {
  for (const char* text : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e400", "-1e400"}) {
    const std::string message = check_finite_number(text, NumberBounds::any());
    EXPECT_NE(message.find("(not finite)"), std::string::npos) << text << ": " << message;
  }
  EXPECT_EQ(check_finite_number("nan", NumberBounds::positive()),
            "expected a finite number > 0, got nan (not finite)");
  EXPECT_EQ(check_finite_number("0", NumberBounds::positive()),
            "expected a finite number > 0, got 0");
  EXPECT_EQ(check_finite_number("-1", NumberBounds::non_negative()),
            "expected a finite number >= 0, got -1");
  EXPECT_EQ(check_finite_number("180", NumberBounds::closed(1, 179)),
            "expected a finite number in [1, 179], got 180");
  EXPECT_EQ(check_finite_number("0", NumberBounds::open(0, 1)),
            "expected a finite number in (0, 1), got 0");
  EXPECT_EQ(check_finite_number("", NumberBounds::any()),
            "expected a finite number, got an empty value");
  EXPECT_EQ(check_finite_number("12abc", NumberBounds::any()),
            "expected a finite number, got `12abc`");
  EXPECT_NE(check_finite_number("1,2", NumberBounds::any()), "");
}

TEST(WholeNumber, AcceptsDecimalIntegersAndRewritesThem) {
  std::string text = "010";  // decimal ten, not octal eight
  EXPECT_EQ(check_whole_number(text, 0, 100), "");
  EXPECT_EQ(text, "10");
  text = "+7";
  EXPECT_EQ(check_whole_number(text, 0, 100), "");
  EXPECT_EQ(text, "7");
  text = "-5";
  EXPECT_EQ(check_whole_number(text, -10, 10), "");
  EXPECT_EQ(text, "-5");
  text = "4294967295";
  EXPECT_EQ(check_whole_number(text, 0, 4294967295LL), "");
  text = "-9223372036854775808";
  EXPECT_EQ(check_whole_number(text, std::numeric_limits<std::int64_t>::min(), 0), "");
  EXPECT_EQ(text, "-9223372036854775808");
}

TEST(WholeNumber, RejectsNegativeOverflowAndNonIntegers) {
  const std::int64_t max = 4294967295LL;
  auto check = [max](std::string text) { return check_whole_number(text, 0, max); };
  EXPECT_EQ(check("-1"), "expected a whole number in [0, 4294967295], got -1");
  EXPECT_EQ(check("4294967296"), "expected a whole number in [0, 4294967295], got 4294967296");
  EXPECT_EQ(check("99999999999"), "expected a whole number in [0, 4294967295], got 99999999999");
  EXPECT_EQ(check("99999999999999999999999"),
            "expected a whole number in [0, 4294967295], got 99999999999999999999999");
  EXPECT_EQ(check("9223372036854775808"),
            "expected a whole number in [0, 4294967295], got 9223372036854775808");
  for (const char* text : {"1.5", "1e3", "0x10", "nan", "inf", " 1", "1 ", "--1", "+", ""}) {
    EXPECT_NE(check(text), "") << text;
  }
  EXPECT_EQ(check(""), "expected a whole number in [0, 4294967295], got an empty value");
}

// Through CLI11: the error names the flag, and a good value arrives converted.
struct Parsed {
  std::string error;  // "" when the command line parsed
  double fps = 0.0;
  unsigned seed = 0;
  std::vector<double> camera;
};

Parsed parse(std::vector<std::string> args) {
  CLI::App app;
  Parsed p;
  app.add_option("--fps", p.fps)->check(finite_number(NumberBounds::positive()));
  app.add_option("--seed", p.seed)
      ->transform(whole_number(0, std::numeric_limits<unsigned>::max()));
  app.add_option("--camera", p.camera)->expected(3)->delimiter(',')->check(finite_number());
  std::vector<char*> argv;
  std::string name = "softplan";
  argv.push_back(name.data());
  for (std::string& a : args) argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    p.error = e.what();
  }
  return p;
}

TEST(NumericFlags, CliElevenReportsTheFlag) {
  EXPECT_EQ(parse({"--fps", "nan"}).error,
            "--fps: expected a finite number > 0, got nan (not finite)");
  EXPECT_EQ(parse({"--fps=-3"}).error, "--fps: expected a finite number > 0, got -3");
  EXPECT_EQ(parse({"--seed=-1"}).error,
            "--seed: expected a whole number in [0, 4294967295], got -1");
  EXPECT_EQ(parse({"--camera", "1,nan,2"}).error,
            "--camera: expected a finite number, got nan (not finite)");
  const Parsed good = parse({"--fps", "24", "--seed", "010", "--camera", "1,2,3"});
  EXPECT_EQ(good.error, "");
  EXPECT_EQ(good.fps, 24.0);
  EXPECT_EQ(good.seed, 10u);
  EXPECT_EQ(good.camera, (std::vector<double>{1, 2, 3}));
}

}  // namespace
}  // namespace softplan::app
