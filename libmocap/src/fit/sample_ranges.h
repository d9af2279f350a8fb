// Per-sample work of the fit spread over the cores: the samples cut into fixed ranges, each
// range computed by one task (oneTBB, in the caller's task arena, so `mocap batch -j N` and
// a cleanup's markers in parallel still bound the threads). Only for maps whose every
// result is computed from its own sample alone: the results are then the same, to the bit,
// whatever the number of threads.
#pragma once

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace mocap::internal {

// Samples per task: large enough that a task costs far more than its scheduling, small
// enough that two cores share a 600,000-sample fit evenly.
constexpr size_t kSampleGrain = 16384;

// The number of ranges of `count` samples: [r G, min((r + 1) G, count)) for the grain G.
inline size_t SampleRangeCount(size_t count) { return (count + kSampleGrain - 1) / kSampleGrain; }

// body(first, last) for each of those ranges (range r = first / kSampleGrain), in parallel
// when there is more than one.
template <typename Body>
void ForEachSampleRange(size_t count, const Body& body) {
  const size_t ranges = SampleRangeCount(count);
  if (ranges <= 1) {
    if (count > 0) body(size_t{0}, count);
    return;
  }
  oneapi::tbb::parallel_for(size_t{0}, ranges, [&](size_t r) {
    body(r * kSampleGrain, std::min(count, (r + 1) * kSampleGrain));
  });
}

// What a check over the samples finds: the largest measure, and the samples it flags, in
// order.
struct RangeFindings {
  double largest = 0.0;
  std::vector<int> flagged;
};

// check(first, last, &largest, &flagged) for each range, in parallel as ForEachSampleRange,
// each range keeping its own largest measure and flagged samples; then joined in range order,
// so that the result does not depend on the number of threads either.
template <typename Check>
RangeFindings FindInSampleRanges(size_t count, const Check& check) {
  const size_t ranges = SampleRangeCount(count);
  std::vector<double> largest(ranges, 0.0);
  std::vector<std::vector<int>> flagged(ranges);
  ForEachSampleRange(count, [&](size_t first, size_t last) {
    const size_t r = first / kSampleGrain;
    check(first, last, &largest[r], &flagged[r]);
  });
  RangeFindings out;
  for (size_t r = 0; r < ranges; ++r) {
    out.largest = std::max(out.largest, largest[r]);
    out.flagged.insert(out.flagged.end(), flagged[r].begin(), flagged[r].end());
  }
  return out;
}

}  // namespace mocap::internal
