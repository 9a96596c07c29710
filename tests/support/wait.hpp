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

template <class Pred>
bool wait_until(Pred done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace omni::test

#endif
