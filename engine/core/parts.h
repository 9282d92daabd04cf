#pragma once
// How a system's loop over its entities runs: the whole range as a parallel loop of its own,
// or one fixed part of it on the calling thread. The schedule uses parts: every step, thread p
// of P takes part p of every force system and of the node pass, so each thread keeps working
// on the same entities and the same nodes from step to step, and their cache lines stay in
// its core's caches. (On this project's 2-core machine a cache line passed between the cores
// costs a round trip of about 500 ns, `BM_CacheLineRoundTrip`; `docs/performance-history.md`, "Fixed
// parts per thread".) Which thread
// takes which entity never changes a result: each entity writes only its own slots.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "engine/core/step.h"

namespace shatter {

// Part `index` of `count` equal contiguous parts of a range [begin, end) (end - begin < 2^32).
template <class I>
I part_bound(I begin, I end, std::size_t index, std::size_t count) {
  const uint64_t n = static_cast<uint64_t>(end - begin);
  return begin + static_cast<I>(n * index / count);
}

// body(b, e) over [begin, end): over blocks of `grain` in parallel for Part{} (whole), or over
// the part's runs, or the blocks it takes off the shared counter, or its equal contiguous part,
// on this thread.
template <class I, class Body>
void for_part(I begin, I end, std::size_t grain, Part part, const Body& body) {
  if (part.whole()) {
    tbb::parallel_for(tbb::blocked_range<I>(begin, end, grain),
                      [&](const tbb::blocked_range<I>& r) { body(r.begin(), r.end()); });
    return;
  }
  if (part.runs) {
    for (const Run& r : *part.runs) body(static_cast<I>(r.begin), static_cast<I>(r.end));
    return;
  }
  if (part.next) {
    const std::size_t n = static_cast<std::size_t>(end - begin);
    for (std::size_t b = part.next->fetch_add(grain); b < n; b = part.next->fetch_add(grain))
      body(static_cast<I>(begin + b), static_cast<I>(begin + std::min(n, b + grain)));
    return;
  }
  const I b = part_bound(begin, end, part.index, part.count);
  const I e = part_bound(begin, end, part.index + 1, part.count);
  if (b != e) body(b, e);
}

}  // namespace shatter
