#include "core/recognition/triplet_sampling.hpp"

namespace haptoscope::recognition {

std::optional<Triplet> sample_triplet(const geometry::Cloud& cloud, std::span<const int> eligible,
                                      double min_dist, Rng& rng, int attempts) {
  if (eligible.size() < 3) return std::nullopt;
  std::uniform_int_distribution<std::size_t> pick(0, eligible.size() - 1);
  const double min_sq = min_dist * min_dist;
  const auto far = [&](int a, int b) { return (cloud[a] - cloud[b]).squaredNorm() > min_sq; };
  for (int first = 0; first < attempts; ++first) {
    const int i1 = eligible[pick(rng)];
    int i2 = -1;
    for (int t = 0; t < attempts && i2 < 0; ++t) {
      const int c = eligible[pick(rng)];
      if (far(i1, c)) i2 = c;
    }
    if (i2 < 0) continue;
    for (int t = 0; t < attempts; ++t) {
      const int c = eligible[pick(rng)];
      if (far(i1, c) && far(i2, c)) return Triplet{i1, i2, c};
    }
  }
  return std::nullopt;
}

}  // namespace haptoscope::recognition
