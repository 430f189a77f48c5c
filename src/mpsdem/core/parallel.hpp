#pragma once
// Threaded loops over vector entries for the solvers, with reductions summed in a fixed order
// (per-thread partial sums over static chunks, added in thread order), so that a run is
// reproducible bit for bit at a given thread count (restart equals the uninterrupted run).
#include <omp.h>

#include <cstddef>
#include <vector>

namespace mpsdem {

// Below this many entries a loop runs on one thread (a parallel region costs microseconds).
inline constexpr std::ptrdiff_t kParallelEntries = 1024;

// Sum of term(i) over [0, n).
template <class Term>
double ordered_sum(std::ptrdiff_t n, Term&& term) {
  const int threads = n > kParallelEntries ? omp_get_max_threads() : 1;
  std::vector<double> partial(static_cast<std::size_t>(threads), 0.0);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int count = omp_get_num_threads();
    const std::ptrdiff_t begin = n * t / count;
    const std::ptrdiff_t end = n * (t + 1) / count;
    double s = 0.0;
    for (std::ptrdiff_t i = begin; i < end; ++i) s += term(i);
    partial[static_cast<std::size_t>(t)] = s;
  }
  double total = 0.0;
  for (const double s : partial) total += s;
  return total;
}

// body(i) for i in [0, n).
template <class Body>
void parallel_for(std::ptrdiff_t n, Body&& body) {
#pragma omp parallel for schedule(static) if (n > kParallelEntries)
  for (std::ptrdiff_t i = 0; i < n; ++i) body(i);
}

}  // namespace mpsdem
