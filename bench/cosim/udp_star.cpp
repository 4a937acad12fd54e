// udp_star: the machine's floor for one lock-step step of N processes, without DDS. A hub sends
// one UDP datagram (100 bytes, loopback) to each of N child processes, each child answers with
// one, and a round ends when every answer is in: the least any co-simulation with one process
// per turbine exchanges per step (a measurement out, a command back). Each child touches
// --touch-kib of its own memory per round, standing in for the working set an agent brings back
// into the caches when it wakes (a Cyclone DDS agent's receive, control and send path). Rounds
// per second at a 0.05 s step give the real-time factor ceiling (bench/README.md).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr std::size_t kDatagramBytes = 100;
constexpr double kControlStepS = 0.05;

int bound_loopback_socket(sockaddr_in& address) {
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) throw std::runtime_error("socket() failed");
  address = {};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  if (::bind(s, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::getsockname(s, reinterpret_cast<sockaddr*>(&address), &length) != 0)
    throw std::runtime_error("bind() on 127.0.0.1 failed");
  return s;
}

// Answers every datagram until a 1-byte one says stop.
[[noreturn]] void child(int s, const sockaddr_in& hub, std::size_t touch_bytes) {
  std::vector<char> working_set(touch_bytes);
  char buffer[256];
  for (;;) {
    const ssize_t n = ::recv(s, buffer, sizeof buffer, 0);
    if (n <= 1) ::_exit(0);
    for (std::size_t i = 0; i < working_set.size(); i += 64) ++working_set[i];
    ::sendto(s, buffer, kDatagramBytes, 0, reinterpret_cast<const sockaddr*>(&hub), sizeof hub);
  }
}

struct Result {
  int processes;
  double round_ms;
};

Result measure(int n, int rounds, std::size_t touch_bytes) {
  sockaddr_in hub;
  const int hub_socket = bound_loopback_socket(hub);
  std::vector<sockaddr_in> children(n);
  std::vector<int> sockets(n);
  for (int i = 0; i < n; ++i) sockets[i] = bound_loopback_socket(children[i]);
  std::vector<pid_t> pids;
  for (int i = 0; i < n; ++i) {
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork() failed");
    if (pid == 0) child(sockets[i], hub, touch_bytes);
    pids.push_back(pid);
  }
  char buffer[256] = {};
  auto round = [&] {
    for (int i = 0; i < n; ++i)
      ::sendto(hub_socket, buffer, kDatagramBytes, 0,
               reinterpret_cast<const sockaddr*>(&children[i]), sizeof children[i]);
    for (int got = 0; got < n; ++got) ::recv(hub_socket, buffer, sizeof buffer, 0);
  };
  for (int r = 0; r < 50; ++r) round();  // every child has run and touched its memory
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < rounds; ++r) round();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (int i = 0; i < n; ++i)
    ::sendto(hub_socket, buffer, 1, 0, reinterpret_cast<const sockaddr*>(&children[i]),
             sizeof children[i]);
  for (pid_t pid : pids) ::waitpid(pid, nullptr, 0);
  for (int fd : sockets) ::close(fd);
  ::close(hub_socket);
  return {n, 1e3 * s / rounds};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "udp_star: one UDP datagram to each of N processes and one back per round, the floor of "
      "a lock-step step with one process per turbine (bench/README.md)"};
  std::vector<int> counts = {1, 10, 30, 100};
  std::vector<int> touch_kib = {0, 256, 1024, 2048};
  int exchanges = 20000;
  app.add_option("--processes", counts, "process counts, comma separated")
      ->delimiter(',')
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--touch-kib", touch_kib, "memory each child touches per round, comma separated")
      ->delimiter(',')
      ->check(CLI::Range(0, 65536))
      ->capture_default_str();
  app.add_option("--exchanges", exchanges, "datagram pairs per measurement (rounds x processes)")
      ->check(CLI::Range(100, 10000000))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::printf("| processes | touched KiB per round | round ms | per process us | RTF ceiling |\n");
  std::printf("|---:|---:|---:|---:|---:|\n");
  for (int kib : touch_kib) {
    for (int n : counts) {
      const int rounds = std::max(50, exchanges / n);
      const Result r = measure(n, rounds, static_cast<std::size_t>(kib) * 1024);
      std::printf("| %d | %d | %.3f | %.1f | %.0f |\n", r.processes, kib, r.round_ms,
                  1e3 * r.round_ms / r.processes, kControlStepS * 1e3 / r.round_ms);
      std::fflush(stdout);
    }
  }
  return 0;
}
