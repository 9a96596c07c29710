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
  o.out = "/tmp/a\tb";
  o.allocator = "quoted \"name\" \\ here";
  FlyResult r;
  r.failure = "mission refused: line one\nline two\r";
  const YAML::Node report = YAML::Load(report_json(o, r));
  EXPECT_EQ(report["failure"].as<std::string>(), r.failure);
  EXPECT_EQ(report["allocator"].as<std::string>(), o.allocator);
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
