// Each IDL file in idl/px4_msgs/msg is checked against the PX4 .msg it was
// transcribed from (idl/px4_msgs/upstream): the same fields in the same order
// with the same types and array sizes, and the same constants. An older or
// newer PX4 decodes as garbage without any error, so a changed .msg must fail
// here, naming the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kIdlDir = fs::path(OMNI_SOURCE_DIR) / "idl/px4_msgs/msg";
const fs::path kMsgDir = fs::path(OMNI_SOURCE_DIR) / "idl/px4_msgs/upstream";

struct Field {
  std::string type;  // in .msg spelling
  std::string name;
  int size = 0;  // 0: not an array
  bool operator==(const Field&) const = default;
};
struct Constant {
  std::string type;
  std::string name;
  long long value = 0;
  bool operator==(const Constant&) const = default;
};
struct Definition {
  std::vector<Field> fields;
  std::vector<Constant> constants;
};

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Definition parse_msg(const fs::path& p) {
  Definition d;
  std::istringstream in(read(p));
  const std::regex line_re(R"(^\s*(\w+)(?:\[(\d+)\])?\s+(\w+)\s*(?:=\s*(-?\d+))?\s*$)");
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::smatch m;
    if (!std::regex_match(line, m, line_re)) {
      ADD_FAILURE() << p << ": cannot read line '" << line << "'";
      continue;
    }
    if (m[4].matched) {
      d.constants.push_back({m[1], m[3], std::stoll(m[4])});
    } else {
      d.fields.push_back({m[1], m[3], m[2].matched ? std::stoi(m[2]) : 0});
    }
  }
  return d;
}

// rosidl's mapping of .msg types onto IDL.
std::optional<std::string> msg_type(const std::string& idl) {
  static const std::map<std::string, std::string> map{
      {"boolean", "bool"},  {"float", "float32"}, {"double", "float64"}, {"int8", "int8"},
      {"uint8", "uint8"},   {"int16", "int16"},   {"uint16", "uint16"},  {"int32", "int32"},
      {"uint32", "uint32"}, {"int64", "int64"},   {"uint64", "uint64"}};
  auto it = map.find(idl);
  if (it == map.end()) return std::nullopt;
  return it->second;
}

Definition parse_idl(const fs::path& p, const std::string& name) {
  Definition d;
  const std::string text = read(p);
  const std::regex const_re(R"(const\s+(\w+)\s+(\w+)\s*=\s*(-?\d+)\s*;)");
  for (std::sregex_iterator it(text.begin(), text.end(), const_re), end; it != end; ++it) {
    const auto type = msg_type((*it)[1]);
    EXPECT_TRUE(type) << p << ": constant type " << (*it)[1];
    d.constants.push_back({type.value_or("?"), (*it)[2], std::stoll((*it)[3])});
  }
  const std::regex struct_re("struct\\s+" + name + "_\\s*\\{([^}]*)\\}");
  std::smatch body;
  if (!std::regex_search(text, body, struct_re)) {
    ADD_FAILURE() << p << ": no struct " << name << "_";
    return d;
  }
  const std::string members = body[1];
  const std::regex member_re(R"((\w+)\s+(\w+)\s*(?:\[(\d+)\])?\s*;)");
  for (std::sregex_iterator it(members.begin(), members.end(), member_re), end; it != end; ++it) {
    const auto type = msg_type((*it)[1]);
    EXPECT_TRUE(type) << p << ": member type " << (*it)[1];
    d.fields.push_back({type.value_or("?"), (*it)[2], (*it)[3].matched ? std::stoi((*it)[3]) : 0});
  }
  return d;
}

std::string describe(const Field& f) {
  return f.type + (f.size ? "[" + std::to_string(f.size) + "]" : "") + " " + f.name;
}

class Px4IdlConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(Px4IdlConformance, IdlMatchesMsgFieldByField) {
  const std::string name = GetParam();
  const Definition msg = parse_msg(kMsgDir / (name + ".msg"));
  const Definition idl = parse_idl(kIdlDir / (name + ".idl"), name);
  ASSERT_FALSE(msg.fields.empty()) << name << ".msg has no fields";
  for (std::size_t i = 0; i < std::max(msg.fields.size(), idl.fields.size()); ++i) {
    const std::string want = i < msg.fields.size() ? describe(msg.fields[i]) : "(nothing)";
    const std::string have = i < idl.fields.size() ? describe(idl.fields[i]) : "(nothing)";
    EXPECT_EQ(have, want) << name << " field " << i;
  }
  ASSERT_EQ(idl.constants.size(), msg.constants.size()) << name << " constants";
  for (std::size_t i = 0; i < msg.constants.size(); ++i) {
    EXPECT_EQ(idl.constants[i], msg.constants[i]) << name << " constant " << msg.constants[i].name;
  }
}

// The set issue 8 names; every IDL file present must be one of them and have its .msg.
const std::vector<std::string> kTypes{"ActuatorMotors",      "ActuatorServos",    "BatteryStatus",
                                      "OffboardControlMode", "SensorCombined",    "TimesyncStatus",
                                      "VehicleCommand",      "VehicleCommandAck", "VehicleOdometry",
                                      "VehicleStatus"};

INSTANTIATE_TEST_SUITE_P(Px4_1_16, Px4IdlConformance, ::testing::ValuesIn(kTypes));

TEST(Px4IdlSet, EveryIdlFileHasItsMsg) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(kIdlDir)) {
    if (e.path().extension() == ".idl") found.push_back(e.path().stem().string());
  }
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, kTypes);
}

// The conformance check itself must catch a transcription slip.
TEST(Px4IdlSet, CheckerSeesASwappedField) {
  const fs::path tmp = fs::temp_directory_path() / "omni_px4_idl_check.idl";
  std::string text = read(kIdlDir / "ActuatorMotors.idl");
  const auto a = text.find("uint64 timestamp;");
  ASSERT_NE(a, std::string::npos);
  text.replace(a, std::string("uint64 timestamp;").size(), "uint32 timestamp;");
  std::ofstream(tmp) << text;
  const Definition idl = parse_idl(tmp, "ActuatorMotors");
  const Definition msg = parse_msg(kMsgDir / "ActuatorMotors.msg");
  fs::remove(tmp);
  ASSERT_FALSE(idl.fields.empty());
  EXPECT_NE(idl.fields[0], msg.fields[0]);
}

}  // namespace
