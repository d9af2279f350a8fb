// Per-sample work of the fit spread over the cores: the samples cut into fixed ranges, each
// range computed by one task (oneTBB, in the caller's task arena, so `mocap batch -j N` and
// a cleanup's markers in parallel still bound the threads). Only for maps whose every
// result is computed from its own sample alone: the results are then the same, to the bit,
// whatever the number of threads.
#pragma once

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>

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

}  // namespace mocap::internal
