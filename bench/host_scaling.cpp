// host_scaling [THREADS] [REPEATS]: the machine's own speed-up from 1 to THREADS threads
// (default 2) on work with no memory traffic and nothing shared: each thread sums glibc cos
// (the call the clamping moments make most) over the same arguments into its own result, so
// every thread does exactly the 1-thread run's work and a perfect machine takes the same wall
// time at 1 and at THREADS threads. (The same arguments matter: glibc's cos costs ~15 % more
// on [4, 8) rad than on [0, 4), so giving each thread its own range would bound the speed-up
// at ~1.75x on a perfect machine; the first version of this program did.) Each
// repetition (default 10) times 1 thread, then THREADS, back to back, and prints their ratio
// scaled to a speed-up; the median and range follow. Compare with `servolife bench`'s
// speed-up: a pipeline cannot scale better than this. Reported in docs/performance.md, never
// asserted.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

double cos_sum(long n) {
  double s = 0.0;
  for (long i = 0; i < n; ++i) s += std::cos(1e-7 * static_cast<double>(i));
  return s;
}

double wall_seconds(int threads, long n) {
  std::vector<double> sums(static_cast<std::size_t>(threads), 0.0);
  std::vector<std::thread> pool;
  const auto t0 = std::chrono::steady_clock::now();
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&sums, t, n] { sums[static_cast<std::size_t>(t)] = cos_sum(n); });
  }
  for (std::thread& th : pool) th.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  volatile double sink = sums[0];  // keep the work
  (void)sink;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 10;
  if (threads < 1 || repeats < 1) {
    std::fprintf(stderr, "usage: host_scaling [THREADS >= 1] [REPEATS >= 1]\n");
    return 2;
  }
  constexpr long kCalls = 40'000'000;  // per thread, ~0.25 s at 6 ns a call
  std::vector<double> speedups;
  for (int r = 0; r < repeats; ++r) {
    const double one = wall_seconds(1, kCalls);
    const double many = wall_seconds(threads, kCalls);
    speedups.push_back(threads * one / many);
    std::printf("repeat %2d: 1 thread %.3f s, %d threads %.3f s: speed-up %.2fx\n", r + 1, one,
                threads, many, speedups.back());
  }
  std::sort(speedups.begin(), speedups.end());
  std::printf("speed-up over %d repeats: median %.2fx, range %.2f-%.2fx (perfect: %d.00x)\n",
              repeats, speedups[speedups.size() / 2], speedups.front(), speedups.back(), threads);
  return 0;
}
