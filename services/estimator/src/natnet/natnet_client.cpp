#include "omni/estimator/natnet/natnet_client.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "omni/estimator/natnet/natnet_packets.hpp"

namespace omni::estimator::natnet {
namespace {

std::uint64_t monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ull +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

in_addr parse_address(const std::string& text, const char* field) {
  in_addr addr{};
  if (inet_pton(AF_INET, text.c_str(), &addr) != 1) {
    throw std::runtime_error(std::string(field) + ": not an IPv4 address: '" + text + "'");
  }
  return addr;
}

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

}  // namespace

NatNetClient::NatNetClient(ClientConfig config, Sink sink)
    : config_(std::move(config)), sink_(std::move(sink)) {
  const in_addr iface =
      parse_address(config_.interface_address, "natnet.interface_address (--natnet-interface)");
  data_fd_ = socket(AF_INET, SOCK_DGRAM, 0);
  if (data_fd_ < 0) fail("natnet: data socket");
  const int one = 1;
  setsockopt(data_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  const int rcvbuf = 1 << 20;
  setsockopt(data_fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf));
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(config_.data_port);
  local.sin_addr.s_addr = config_.multicast_group.empty() ? iface.s_addr : htonl(INADDR_ANY);
  if (bind(data_fd_, reinterpret_cast<sockaddr*>(&local), sizeof(local)) != 0) {
    fail("natnet.data_port (--natnet-data-port) " + std::to_string(config_.data_port) + ": bind");
  }
  socklen_t len = sizeof(local);
  getsockname(data_fd_, reinterpret_cast<sockaddr*>(&local), &len);
  bound_data_port_ = ntohs(local.sin_port);
  if (!config_.multicast_group.empty()) {
    ip_mreq mreq{};
    mreq.imr_multiaddr =
        parse_address(config_.multicast_group, "natnet.multicast_group (--natnet-multicast)");
    mreq.imr_interface = iface;
    if (setsockopt(data_fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof(mreq)) != 0) {
      fail("natnet.multicast_group (--natnet-multicast) " + config_.multicast_group + ": join");
    }
  }
  if (!config_.server_address.empty()) {
    parse_address(config_.server_address, "natnet.server_address (--natnet-server)");
    command_fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    if (command_fd_ < 0) fail("natnet: command socket");
  }
}

NatNetClient::~NatNetClient() {
  stop();
  if (data_fd_ >= 0) close(data_fd_);
  if (command_fd_ >= 0) close(command_fd_);
}

void NatNetClient::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { run(); });
}

void NatNetClient::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void NatNetClient::send_command(std::span<const std::uint8_t> bytes) {
  if (command_fd_ < 0) return;
  sockaddr_in server{};
  server.sin_family = AF_INET;
  server.sin_port = htons(config_.command_port);
  server.sin_addr =
      parse_address(config_.server_address, "natnet.server_address (--natnet-server)");
  // A lost request is repeated by the loop; nothing to do on failure here.
  (void)sendto(command_fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&server),
               sizeof(server));
}

void NatNetClient::run() {
  std::array<std::uint8_t, 65536> buf{};
  const auto connect = connect_request(Version{3, 0});
  const auto model_defs = model_def_request();
  const auto alive = keep_alive();
  std::uint64_t next_request_ns = 0;
  std::uint64_t next_keep_alive_ns = 0;
  while (running_) {
    const std::uint64_t now = monotonic_now_ns();
    if (command_fd_ >= 0 && !satisfied_ && now >= next_request_ns) {
      send_command(connect);
      send_command(model_defs);
      next_request_ns = now + 2'000'000'000ull;
    }
    if (command_fd_ >= 0 && config_.multicast_group.empty() && now >= next_keep_alive_ns) {
      send_command(alive);
      next_keep_alive_ns = now + 1'000'000'000ull;
    }
    std::array<pollfd, 2> fds{};
    fds[0] = {data_fd_, POLLIN, 0};
    fds[1] = {command_fd_, POLLIN, 0};
    const nfds_t n = command_fd_ >= 0 ? 2 : 1;
    if (poll(fds.data(), n, 100) <= 0) continue;
    for (nfds_t i = 0; i < n; ++i) {
      if ((fds[i].revents & POLLIN) == 0) continue;
      const ssize_t got = recv(fds[i].fd, buf.data(), buf.size(), 0);
      if (got <= 0) continue;
      ++datagrams_;
      sink_(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(got)),
            monotonic_now_ns());
    }
  }
}

}  // namespace omni::estimator::natnet
