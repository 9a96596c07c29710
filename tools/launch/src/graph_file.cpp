#include "omni/launch/graph_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "omni/launch/cpu_list.hpp"
#include "omni/launch/start_order.hpp"
#include "omni/model/field_reader.hpp"

namespace omni::launch {

const char* to_string(RestartPolicy policy) {
  switch (policy) {
    case RestartPolicy::kNever:
      return "never";
    case RestartPolicy::kOnFailure:
      return "on-failure";
    case RestartPolicy::kAlways:
      return "always";
  }
  return "?";
}

EnvLookup process_env() {
  return [](const std::string& name) -> std::optional<std::string> {
    const char* v = std::getenv(name.c_str());
    if (v == nullptr) return std::nullopt;
    return std::string(v);
  };
}

std::string expand_variables(const std::string& text, const std::string& field,
                             const EnvLookup& env) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '$') {
      out += text[i];
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '$') {
      out += '$';
      ++i;
      continue;
    }
    if (i + 1 >= text.size() || text[i + 1] != '{') {
      out += '$';
      continue;
    }
    const std::size_t close = text.find('}', i + 2);
    if (close == std::string::npos) {
      throw GraphFileError(field + ": unterminated ${ in '" + text + "'");
    }
    const std::string inner = text.substr(i + 2, close - i - 2);
    const std::size_t dflt = inner.find(":-");
    const std::string name = inner.substr(0, dflt);
    static const std::regex kName("[A-Za-z_][A-Za-z0-9_]*");
    if (!std::regex_match(name, kName)) {
      throw GraphFileError(field + ": bad variable name '" + name + "' in '" + text + "'");
    }
    const auto value = env(name);
    if (value && !(value->empty() && dflt != std::string::npos)) {
      out += *value;
    } else if (dflt != std::string::npos) {
      out += inner.substr(dflt + 2);
    } else {
      throw GraphFileError(field + ": variable " + name + " is not set (write ${" + name +
                           ":-default} for a default)");
    }
    i = close;
  }
  return out;
}

namespace {

// Reads one mapping, naming each field by its path, and refuses keys it does
// not know, so a typo fails loudly instead of being ignored.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string path, const EnvLookup& env)
      : node_(node), path_(std::move(path)), env_(env) {
    if (!node.IsMap()) throw error("", "expected a mapping");
  }

  std::string field(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  GraphFileError error(const std::string& key, const std::string& what) const {
    const std::string where = key.empty() ? path_ : field(key);
    return GraphFileError((where.empty() ? "" : where + ": ") + what);
  }

  YAML::Node get(const std::string& key) {
    known_.insert(key);
    return node_[key];
  }

  std::optional<std::string> string(const std::string& key) {
    const YAML::Node n = get(key);
    if (!n) return std::nullopt;
    if (!n.IsScalar()) throw error(key, "expected a string");
    return expand_variables(n.Scalar(), field(key), env_);
  }
  std::string required_string(const std::string& key) {
    auto s = string(key);
    if (!s || s->empty()) throw error(key, "missing (required)");
    return *s;
  }
  void number(const std::string& key, double& out, double lo, double hi) {
    const YAML::Node n = get(key);
    if (!n) return;
    const std::optional<double> read = model::detail::plain_number(n);
    if (!read || !std::isfinite(*read)) {
      throw error(key, "expected a number, got " + model::detail::describe_node(n));
    }
    const double v = *read;
    if (v < lo || v > hi) {
      std::ostringstream s;
      s << "must be in [" << lo << ", " << hi << "], got " << v;
      throw error(key, s.str());
    }
    out = v;
  }
  void integer(const std::string& key, int& out, int lo, int hi) {
    const YAML::Node n = get(key);
    if (!n) return;
    const std::optional<long long> v = model::detail::plain_integer(n);
    if (!v) throw error(key, "expected an integer, got " + model::detail::describe_node(n));
    if (*v < lo || *v > hi) {
      throw error(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                           std::to_string(*v));
    }
    out = static_cast<int>(*v);
  }
  void boolean(const std::string& key, bool& out) {
    const YAML::Node n = get(key);
    if (!n) return;
    if (!n.IsScalar() || model::detail::is_quoted_string(n) ||
        !YAML::convert<bool>::decode(n, out)) {
      throw error(key, "expected true or false, got " + model::detail::describe_node(n));
    }
  }
  void one_of(const std::string& key, std::string& out, const std::set<std::string>& allowed) {
    auto s = string(key);
    if (!s) return;
    if (!allowed.contains(*s)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw error(key, "expected one of " + list + ", got '" + *s + "'");
    }
    out = *s;
  }
  std::vector<std::string> string_list(const std::string& key) {
    const YAML::Node n = get(key);
    std::vector<std::string> out;
    if (!n) return out;
    if (!n.IsSequence()) throw error(key, "expected a list");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string item = field(key) + "[" + std::to_string(i) + "]";
      if (!n[i].IsScalar()) throw GraphFileError(item + ": expected a string");
      out.push_back(expand_variables(n[i].Scalar(), item, env_));
    }
    return out;
  }
  std::map<std::string, std::string> string_map(const std::string& key) {
    const YAML::Node n = get(key);
    std::map<std::string, std::string> out;
    if (!n) return out;
    if (!n.IsMap()) throw error(key, "expected a mapping of NAME: value");
    static const std::regex kName("[A-Za-z_][A-Za-z0-9_]*");
    for (const auto& kv : n) {
      const std::string name = kv.first.as<std::string>();
      const std::string item = field(key) + "." + name;
      if (out.contains(name)) throw GraphFileError(item + ": duplicate variable");
      if (!std::regex_match(name, kName)) {
        throw GraphFileError(item + ": not a valid environment variable name");
      }
      if (!kv.second.IsScalar()) throw GraphFileError(item + ": expected a string");
      out[name] = expand_variables(kv.second.Scalar(), item, env_);
    }
    return out;
  }

  void refuse_unknown() const {
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!seen.insert(key).second) throw error(key, "duplicate field");
      if (!known_.contains(key)) throw error(key, "unknown field");
    }
  }

  const EnvLookup& env() const { return env_; }

 private:
  YAML::Node node_;
  std::string path_;
  const EnvLookup& env_;
  std::set<std::string> known_;
};

const std::set<std::string> kBackends{"fastdds", "cyclonedds"};

RestartPolicy parse_restart(Fields& f, RestartPolicy fallback) {
  std::string s = to_string(fallback);
  f.one_of("restart", s, {"always", "on-failure", "never"});
  if (s == "always") return RestartPolicy::kAlways;
  if (s == "never") return RestartPolicy::kNever;
  return RestartPolicy::kOnFailure;
}

void parse_backoff(Fields& f, Backoff& b) {
  const YAML::Node n = f.get("backoff");
  if (!n) return;
  Fields bf(n, f.field("backoff"), f.env());
  bf.number("initial_s", b.initial_s, 0.0, 3600.0);
  bf.number("max_s", b.max_s, 0.0, 3600.0);
  bf.number("reset_after_s", b.reset_after_s, 0.0, 86400.0);
  bf.refuse_unknown();
  if (b.max_s < b.initial_s) {
    // The error names a value this mapping set: the other may have come from `defaults:`.
    std::ostringstream why;
    if (n["max_s"]) {
      why << "must not be below initial_s (" << b.initial_s << ")";
      throw bf.error("max_s", why.str());
    }
    why << "must not be above max_s (" << b.max_s << ", which this mapping does not set)";
    throw bf.error("initial_s", why.str());
  }
}

// The per-service fields that `defaults:` may also set.
void parse_service_tunables(Fields& f, ServiceSpec& s) {
  s.restart = parse_restart(f, s.restart);
  parse_backoff(f, s.backoff);
  f.integer("max_restarts", s.max_restarts, -1, 1000000);
  f.number("health_timeout_s", s.health_timeout_s, 0.1, 3600.0);
  f.number("stop_timeout_s", s.stop_timeout_s, 0.1, 600.0);
  f.number("ready_after_s", s.ready_after_s, 0.0, 3600.0);
  if (const auto cpus = f.string("cpus")) {
    try {
      s.cpus = parse_cpu_list(*cpus);
    } catch (const std::invalid_argument& e) {
      throw f.error("cpus", e.what());
    }
  }
}

}  // namespace

GraphSpec parse_graph(const std::string& yaml_text, const std::string& origin,
                      const EnvLookup& env) {
  try {
    YAML::Node root;
    try {
      root = YAML::Load(yaml_text);
    } catch (const YAML::Exception& e) {
      throw GraphFileError(std::string("not valid YAML: ") + e.what());
    }
    if (!root || root.IsNull()) throw GraphFileError("the file is empty");
    Fields top(root, "", env);
    GraphSpec graph;
    graph.name = top.required_string("graph");
    top.one_of("dds", graph.dds, kBackends);
    top.integer("domain", graph.domain, 0, 232);
    top.one_of("qos_profile", graph.qos_profile, {"realtime", "lockstep"});
    top.one_of("log_level", graph.log_level,
               {"trace", "debug", "info", "warn", "error", "critical", "off"});
    graph.env = top.string_map("env");

    ServiceSpec defaults;
    if (const YAML::Node d = top.get("defaults")) {
      Fields df(d, "defaults", env);
      parse_service_tunables(df, defaults);
      df.refuse_unknown();
    }

    const YAML::Node list = top.get("services");
    if (!list) throw top.error("services", "missing (required)");
    if (!list.IsSequence() || list.size() == 0) {
      throw top.error("services", "expected a non-empty list of services");
    }
    std::set<std::string> names;
    static const std::regex kServiceName("[a-z0-9][a-z0-9_-]{0,31}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      Fields f(list[i], "services[" + std::to_string(i) + "]", env);
      ServiceSpec s = defaults;
      s.name = f.required_string("name");
      if (!std::regex_match(s.name, kServiceName)) {
        throw f.error("name", "'" + s.name +
                                  "' must be 1-32 of a-z, 0-9, '-', '_' (it names the process "
                                  "in logs, health and systemd)");
      }
      if (!names.insert(s.name).second) throw f.error("name", "'" + s.name + "' appears twice");
      s.binary = f.required_string("binary");
      s.args = f.string_list("args");
      s.env = f.string_map("env");
      s.after = f.string_list("after");
      f.boolean("health", s.health);
      f.one_of("dds", s.dds, kBackends);
      parse_service_tunables(f, s);
      f.refuse_unknown();
      graph.services.push_back(std::move(s));
    }
    top.refuse_unknown();
    start_order(graph);  // refuses unknown names and cycles now, not at launch
    return graph;
  } catch (const GraphFileError& e) {
    throw GraphFileError(origin + ": " + e.what());
  }
}

GraphSpec load_graph_file(const std::string& path, const EnvLookup& env) {
  std::ifstream in(path);
  if (!in) throw GraphFileError(path + ": cannot open the graph file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_graph(text.str(), path, env);
}

}  // namespace omni::launch
