#ifndef OMNI_TESTS_SUPPORT_WAIT_HPP
#define OMNI_TESTS_SUPPORT_WAIT_HPP

#include <chrono>
#include <thread>

#include "omni/bus/node.hpp"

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

}  // namespace omni::test

#endif
