// Per-sample work of the fit spread over the cores: the samples cut into fixed ranges, each
// range computed by one task (oneTBB, in the caller's task arena, so `mocap batch -j N` and
// a cleanup's markers in parallel still bound the threads). Only for maps whose every
// result is computed from its own sample alone: the results are then the same, to the bit,
// whatever the number of threads.
#pragma once

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <cstddef>

namespace mocap::internal {

// Samples per task: large enough that a task costs far more than its scheduling, small
// enough that two cores share a 600,000-sample fit evenly.
constexpr size_t kSampleGrain = 16384;

// body(first, last) for consecutive ranges [first, last) that cover [0, count), in parallel
// for more than one grain.
template <typename Body>
void ForEachSampleRange(size_t count, const Body& body) {
  if (count <= kSampleGrain) {
    if (count > 0) body(size_t{0}, count);
    return;
  }
  oneapi::tbb::parallel_for(
      oneapi::tbb::blocked_range<size_t>(0, count, kSampleGrain),
      [&](const oneapi::tbb::blocked_range<size_t>& r) { body(r.begin(), r.end()); });
}

}  // namespace mocap::internal
