// Data-parallel groups for the learn tests: a free loopback port, and two ranks of a Gloo group
// run as two threads of the test process (each its own Distributed, as two processes would be).
#pragma once

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <exception>
#include <functional>
#include <thread>

#include "learn/distributed.h"

namespace deepcap::testing {

// A TCP port free on 127.0.0.1 now (the kernel's pick for port 0).
inline int FreeLoopbackPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof(address);
  int port = 0;
  if (fd >= 0 && bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0)
    port = ntohs(address.sin_port);
  if (fd >= 0) close(fd);
  return port;
}

// Runs body(group) as ranks 0 and 1 of a group on the loopback, concurrently; an exception of
// either fails the test.
inline void RunTwoRanks(const std::function<void(const Distributed&)>& body) {
  const int port = FreeLoopbackPort();
  ASSERT_GT(port, 0);
  std::exception_ptr errors[2];
  std::thread ranks[2];
  for (int r = 0; r < 2; ++r) {
    ranks[r] = std::thread([&, r] {
      try {
        DistributedEnvironment environment;
        environment.rank = r;
        environment.size = 2;
        environment.master_port = port;
        environment.timeout_s = 30;
        const Distributed group(environment);
        body(group);
      } catch (...) {
        errors[r] = std::current_exception();
      }
    });
  }
  for (std::thread& t : ranks) t.join();
  for (int r = 0; r < 2; ++r) {
    if (!errors[r]) continue;
    try {
      std::rethrow_exception(errors[r]);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "rank " << r << ": " << e.what();
    }
  }
}

}  // namespace deepcap::testing
