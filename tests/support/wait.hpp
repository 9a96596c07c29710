#ifndef OMNI_TESTS_SUPPORT_WAIT_HPP
#define OMNI_TESTS_SUPPORT_WAIT_HPP

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "omni/bus/node.hpp"
#include "omni/msg/command.hpp"

namespace omni::test {

// Spins the nodes until `done` holds or the timeout passes; returns done().
template <class Pred, class... Nodes>
bool spin_until(Pred done, std::chrono::milliseconds timeout, Nodes&... nodes) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    (nodes.spin_once(std::chrono::milliseconds(2)), ...);
  }
  return true;
}

// Spins the nodes for `d`, serving whatever comes.
template <class... Nodes>
void spin_for(std::chrono::milliseconds d, Nodes&... nodes) {
  spin_until([] { return false; }, d, nodes...);
}

template <class Pred>
bool wait_until(Pred done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// Commands and their acks are volatile (qos::kCommand): a command written before the
// service's reader matched is lost for good, as with any operator tool. So `say` it again
// every `each` until `answered()` holds, for at most `timeout`; `wait(pred, each)` spins
// whatever delivers the answer and returns pred().
template <class Say, class Answered, class Wait>
bool say_until_answered(Say say, Answered answered, Wait wait, std::chrono::milliseconds each,
                        std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  do {
    say();
    if (wait(answered, each)) return true;
  } while (std::chrono::steady_clock::now() < deadline);
  return false;
}

// Whether each of `from` has accepted, among one command's answers.
inline bool accepted_by_all(const std::vector<msg::CommandAck>& answers,
                            const std::vector<std::string>& from) {
  return std::all_of(from.begin(), from.end(), [&](const std::string& who) {
    return std::any_of(answers.begin(), answers.end(), [&](const msg::CommandAck& a) {
      return a.responder.view() == who && a.result == msg::ACK_ACCEPTED;
    });
  });
}

}  // namespace omni::test

#endif  // OMNI_TESTS_SUPPORT_WAIT_HPP
