#include "omni/launch/cpu_list.hpp"

#include <sched.h>

#include <algorithm>
#include <charconv>
#include <set>
#include <stdexcept>

namespace omni::launch {

namespace {

int parse_cpu(std::string_view text, const std::string& whole) {
  int v = -1;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || v < 0) {
    throw std::invalid_argument("expected a CPU list like 1, 0,2 or 2-3, got '" + whole + "'");
  }
  if (v >= CPU_SETSIZE) {
    throw std::invalid_argument("CPU " + std::to_string(v) + " is beyond the " +
                                std::to_string(CPU_SETSIZE) + " a CPU set holds");
  }
  return v;
}

}  // namespace

std::vector<int> parse_cpu_list(const std::string& text) {
  std::set<int> cpus;
  std::string_view rest(text);
  if (rest.empty()) throw std::invalid_argument("expected a CPU list like 1, 0,2 or 2-3, got ''");
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    const std::size_t dash = item.find('-');
    const int first = parse_cpu(item.substr(0, dash), text);
    const int last =
        dash == std::string_view::npos ? first : parse_cpu(item.substr(dash + 1), text);
    if (last < first) {
      throw std::invalid_argument("range '" + std::string(item) + "' runs backwards");
    }
    for (int c = first; c <= last; ++c) cpus.insert(c);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return {cpus.begin(), cpus.end()};
}

std::string format_cpu_list(const std::vector<int>& cpus) {
  std::string out;
  for (std::size_t i = 0; i < cpus.size();) {
    std::size_t j = i;
    while (j + 1 < cpus.size() && cpus[j + 1] == cpus[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(cpus[i]);
    if (j > i) out += '-' + std::to_string(cpus[j]);
    i = j + 1;
  }
  return out;
}

std::vector<int> allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> out;
  if (::sched_getaffinity(0, sizeof set, &set) != 0) return out;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) out.push_back(c);
  }
  return out;
}

void check_cpus(const GraphSpec& graph, const std::vector<int>& allowed) {
  for (const ServiceSpec& s : graph.services) {
    for (const int c : s.cpus) {
      if (!std::binary_search(allowed.begin(), allowed.end(), c)) {
        throw std::invalid_argument(s.name + ": cpus " + format_cpu_list(s.cpus) + ": CPU " +
                                    std::to_string(c) + " is not one this launcher may use (" +
                                    format_cpu_list(allowed) + ")");
      }
    }
  }
}

}  // namespace omni::launch
