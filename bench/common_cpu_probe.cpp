#include "common_cpu_probe.hpp"

#include <chrono>
#include <cstdio>

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif

namespace rb::bench {

namespace {

// Additions per ns of a chain where each depends on the last (the compiler may not fold it:
// the empty asm makes every step opaque).
double dependent_adds_per_ns() {
  constexpr long kAdds = 100'000'000;
  unsigned long x = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < kAdds; ++i) {
    ++x;
    asm volatile("" : "+r"(x));
  }
  const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  return x == static_cast<unsigned long>(kAdds) ? kAdds / ns : 0.0;
}

}  // namespace

std::string cpu_probe() {
  std::string out;
#if defined(__linux__)
  cpu_set_t allowed;
  if (pthread_getaffinity_np(pthread_self(), sizeof allowed, &allowed) != 0) return out;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &allowed)) continue;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(c, &one);
    if (pthread_setaffinity_np(pthread_self(), sizeof one, &one) != 0) continue;
    char buf[48];
    std::snprintf(buf, sizeof buf, "%scpu%d %.2f", out.empty() ? "" : ", ", c,
                  dependent_adds_per_ns());
    out += buf;
  }
  pthread_setaffinity_np(pthread_self(), sizeof allowed, &allowed);
#endif
  return out;
}

}  // namespace rb::bench
