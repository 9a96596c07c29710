#include "omni/launch/child_process.hpp"

#include "omni/launch/cpu_list.hpp"

#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

namespace omni::launch {
namespace {

// Everything the child wrote, until it closes its end.
std::string read_all(int fd) {
  std::string out;
  char buf[4096];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 10'000) <= 0) break;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

// A launcher's (or omni-fly's) DDS sockets are opened without close-on-exec; a service that
// inherited them kept its launcher's port bound and its receive buffer filling.
TEST(SpawnChild, TheChildKeepsNoDescriptorOfItsParentButTheStandardThree) {
  const int sock = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(sock, 3);
  const int dup = ::dup(sock);
  ASSERT_GE(dup, 3);
  SpawnRequest req{"/bin/sh", {"/bin/sh", "-c", "ls /proc/$$/fd"}, current_environment(), {}};
  const SpawnedChild child = spawn_child(req);
  const std::string out = read_all(child.output_fd);
  int status = 0;
  ASSERT_EQ(::waitpid(child.pid, &status, 0), child.pid);
  ::close(child.output_fd);
  ::close(dup);
  ::close(sock);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  std::set<int> fds;
  std::istringstream in(out);
  for (int fd = 0; in >> fd;) fds.insert(fd);
  EXPECT_EQ(fds, (std::set<int>{0, 1, 2})) << out;
}

// The launcher pins before exec, so even the service's first thread starts where it was put.
TEST(SpawnChild, TheChildRunsOnlyOnTheCpusAskedFor) {
  const std::vector<int> mine = allowed_cpus();
  ASSERT_FALSE(mine.empty());
  const int last = mine.back();
  SpawnRequest req{"/bin/sh",
                   {"/bin/sh", "-c", "grep Cpus_allowed_list /proc/self/status"},
                   current_environment(),
                   {last}};
  const SpawnedChild child = spawn_child(req);
  const std::string out = read_all(child.output_fd);
  int status = 0;
  ASSERT_EQ(::waitpid(child.pid, &status, 0), child.pid);
  ::close(child.output_fd);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  EXPECT_EQ(out, "Cpus_allowed_list:\t" + std::to_string(last) + "\n");
}

TEST(SpawnChild, ACpuThatIsNotThereFailsTheSpawnSaysWhy) {
  SpawnRequest req{"/bin/true", {"/bin/true"}, current_environment(), {1000}};
  try {
    spawn_child(req);
    FAIL() << "spawned a child pinned to CPU 1000";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/bin/true: cannot pin it to its cpus"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace omni::launch
