// report.json as users' scripts read it: valid JSON whatever the text in it, and a realtime factor
// of the flight itself.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "omni/fly/fly_session.hpp"

namespace omni::fly {
namespace {

// A service's reason or a path with a tab or a newline in it broke the file for every reader.
TEST(ReportJson, TextWithControlCharactersStaysOneString) {
  FlyOptions o;
  o.scenario = "/tmp/a\tb";
  o.allocator = "quoted \"name\" \\ here";
  FlyResult r;
  r.failure = "mission refused: line one\nline two\r";
  const YAML::Node report = YAML::Load(report_json(o, r));
  EXPECT_EQ(report["failure"].as<std::string>(), r.failure);
  EXPECT_EQ(report["allocator"].as<std::string>(), o.allocator);
  EXPECT_EQ(report["scenario"].as<std::string>(), o.scenario);
}

TEST(ReportJson, StringsAreEscapedAsJsonAsks) {
  EXPECT_EQ(json_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(json_string("tab\there\n"), "\"tab\\u0009here\\u000a\"");
  EXPECT_EQ(json_string("\x7f"), "\"\x7f\"");
  // UTF-8 stays as it is; a character cut short, or a byte that begins none, is U+FFFD.
  EXPECT_EQ(json_string("15\xc2\xb0 ok"), "\"15\xc2\xb0 ok\"");
  EXPECT_EQ(json_string("cut \xe2\x82"), "\"cut \\ufffd\\ufffd\"");
  EXPECT_EQ(json_string("\xff"), "\"\\ufffd\"");
  // What strict parsers refuse: an overlong form, a surrogate, past U+10FFFF, a lead of F5.
  EXPECT_EQ(json_string("\xe0\x80\x80"), "\"\\ufffd\\ufffd\\ufffd\"");
  EXPECT_EQ(json_string("\xed\xa0\x80"), "\"\\ufffd\\ufffd\\ufffd\"");
  EXPECT_EQ(json_string("\xf4\x90\x80\x80"), "\"\\ufffd\\ufffd\\ufffd\\ufffd\"");
  EXPECT_EQ(json_string("\xf5\x80\x80"), "\"\\ufffd\\ufffd\\ufffd\"");
  EXPECT_EQ(json_string("\xf0\x9f\x9a\x81"), "\"\xf0\x9f\x9a\x81\"");
}

// The graph's start-up and stop (tens of seconds on a loaded machine) are no part of how fast it
// flies: the factor is the flight's sim time over the flight's own wall time.
TEST(ReportJson, TheRealtimeFactorIsTakenOverTheFlightsOwnSpan) {
  FlyResult r;
  r.sim_time_s = 40.0;
  r.flight_wall_time_s = 10.0;
  r.wall_time_s = 30.0;
  const YAML::Node report = YAML::Load(report_json(FlyOptions{}, r));
  EXPECT_DOUBLE_EQ(report["realtime_factor"].as<double>(), 4.0);
  EXPECT_DOUBLE_EQ(report["wall_time_s"].as<double>(), 30.0);
  EXPECT_DOUBLE_EQ(report["flight_wall_time_s"].as<double>(), 10.0);
}

}  // namespace
}  // namespace omni::fly
