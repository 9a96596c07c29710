// The recorder writes every field under its IDL name and reads back exactly.
#include "omni/fly/csv_writer.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "omni/msg/all.hpp"

namespace omni::fly {
namespace {

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(CsvWriter, HeaderNamesEveryLeafFieldAndDoublesRoundTrip) {
  const std::string path = ::testing::TempDir() + "/truth.csv";
  {
    CsvWriter<msg::GroundTruth> w(path);
    msg::GroundTruth t;
    t.hdr = {123, 45, 6, 7};
    t.position_ned_m = {0.1, -1.0 / 3.0, 2e-17};
    t.on_ground = true;
    w.write(t);
    EXPECT_TRUE(w.flush());
    EXPECT_EQ(w.rows(), 1u);
  }
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].substr(0, 65),
            "hdr.stamp_ns,hdr.origin_ns,hdr.seq,hdr.clock_id,position_ned_m[0]");
  std::stringstream row(lines[1]);
  std::vector<std::string> cells;
  for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
  ASSERT_GE(cells.size(), 7u);
  EXPECT_EQ(cells[0], "123");
  EXPECT_EQ(std::stod(cells[5]), -1.0 / 3.0);
  EXPECT_EQ(std::stod(cells[6]), 2e-17);
  EXPECT_EQ(cells.back(), "1");
}

TEST(CsvWriter, StringsAreQuoted) {
  const std::string path = ::testing::TempDir() + "/ack.csv";
  {
    CsvWriter<msg::CommandAck> w(path);
    msg::CommandAck a;
    a.reason.assign("said \"no\", twice");
    w.write(a);
  }
  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[1].find("\"said \"\"no\"\", twice\""), std::string::npos) << lines[1];
}

}  // namespace
}  // namespace omni::fly
