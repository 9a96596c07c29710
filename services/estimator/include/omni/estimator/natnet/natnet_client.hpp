#ifndef OMNI_ESTIMATOR_NATNET_NATNET_CLIENT_HPP
#define OMNI_ESTIMATOR_NATNET_NATNET_CLIENT_HPP

// The UDP side of a Motive data stream: a data socket on the data port (joined to the multicast
// group, or plain unicast), and a command socket that asks the server for its info and model
// definitions (and, in unicast, keeps the stream alive). Received datagrams go to the sink
// with their CLOCK_MONOTONIC arrival time, on the client's own thread; decoding is the
// NatNetDecoder's job on the caller's side.

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <thread>

namespace omni::estimator::natnet {

struct ClientConfig {
  // Motive's address, for requests; empty listens only (multicast without server info then
  // needs the clock rate configured).
  std::string server_address;
  std::string multicast_group = "239.255.42.99";  // empty: unicast
  std::string interface_address = "0.0.0.0";      // the local interface to receive on
  std::uint16_t data_port = 1511;
  std::uint16_t command_port = 1510;
};

class NatNetClient {
 public:
  using Sink =
      std::function<void(std::span<const std::uint8_t> datagram, std::uint64_t arrival_ns)>;

  // Opens and binds the sockets; throws std::runtime_error naming the setting that failed.
  NatNetClient(ClientConfig config, Sink sink);
  ~NatNetClient();
  NatNetClient(const NatNetClient&) = delete;
  NatNetClient& operator=(const NatNetClient&) = delete;

  void start();
  void stop();
  // Set once the decoder has what it needs; until then the requests are repeated.
  void set_satisfied(bool satisfied) { satisfied_ = satisfied; }
  std::uint64_t datagrams() const { return datagrams_; }
  std::uint16_t bound_data_port() const { return bound_data_port_; }

 private:
  void run();
  void send_command(std::span<const std::uint8_t> bytes);

  ClientConfig config_;
  Sink sink_;
  int data_fd_ = -1;
  int command_fd_ = -1;
  std::uint16_t bound_data_port_ = 0;
  std::atomic<bool> running_{false};
  std::atomic<bool> satisfied_{false};
  std::atomic<std::uint64_t> datagrams_{0};
  std::thread thread_;
};

}  // namespace omni::estimator::natnet

#endif  // OMNI_ESTIMATOR_NATNET_NATNET_CLIENT_HPP
