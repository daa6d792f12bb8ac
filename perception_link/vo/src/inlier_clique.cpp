#include "legato/vo/inlier_clique.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

namespace legato::vo {

std::vector<int> maximal_consistent_clique(const std::vector<CliqueInput>& in,
                                           double base_tolerance_m) {
  const int n = static_cast<int>(in.size());
  std::vector<int> clique;
  if (n < 2) return clique;
  const int words = (n + 63) / 64;
  std::vector<std::uint64_t> adj(static_cast<std::size_t>(n * words), 0);
  auto row = [&](int i) { return adj.data() + static_cast<std::ptrdiff_t>(i) * words; };
  for (int i = 0; i < n; ++i) {
    const CliqueInput& a = in[static_cast<std::size_t>(i)];
    for (int j = i + 1; j < n; ++j) {
      const CliqueInput& b = in[static_cast<std::size_t>(j)];
      const double d_ref = (a.p_ref - b.p_ref).norm();
      const double d_cur = (a.p_cur - b.p_cur).norm();
      const double tol = base_tolerance_m + 3.0 * std::sqrt(a.sigma * a.sigma + b.sigma * b.sigma);
      if (std::abs(d_ref - d_cur) <= tol) {
        row(i)[j / 64] |= 1ULL << (j % 64);
        row(j)[i / 64] |= 1ULL << (i % 64);
      }
    }
  }
  auto count_and = [&](const std::uint64_t* x, const std::vector<std::uint64_t>& y) {
    int c = 0;
    for (int w = 0; w < words; ++w) c += std::popcount(x[w] & y[static_cast<std::size_t>(w)]);
    return c;
  };
  // Seed: the most connected match.
  std::vector<std::uint64_t> all(static_cast<std::size_t>(words), ~0ULL);
  if (n % 64 != 0) all.back() = (1ULL << (n % 64)) - 1;
  int seed = 0, seed_degree = -1;
  for (int i = 0; i < n; ++i) {
    const int d = count_and(row(i), all);
    if (d > seed_degree) {
      seed_degree = d;
      seed = i;
    }
  }
  clique.push_back(seed);
  std::vector<std::uint64_t> candidates(row(seed), row(seed) + words);
  // Grow: add the candidate consistent with the most other candidates, then keep only the
  // candidates consistent with it.
  for (;;) {
    int best = -1, best_count = -1;
    for (int w = 0; w < words; ++w) {
      std::uint64_t bits = candidates[static_cast<std::size_t>(w)];
      while (bits != 0) {
        const int i = w * 64 + std::countr_zero(bits);
        bits &= bits - 1;
        const int c = count_and(row(i), candidates);
        if (c > best_count) {
          best_count = c;
          best = i;
        }
      }
    }
    if (best < 0) break;
    clique.push_back(best);
    for (int w = 0; w < words; ++w) candidates[static_cast<std::size_t>(w)] &= row(best)[w];
  }
  return clique;
}

}  // namespace legato::vo
