#pragma once
// Locality: a Morton (Z-order) permutation of points, so that entities close in space are
// close in memory. Ties are broken by the original index, so the order is deterministic.
#include <cstdint>
#include <vector>

namespace shatter {

// order[k] = the old index placed at new position k.
std::vector<uint32_t> morton_order(const std::vector<double>& x, const std::vector<double>& y);

// Morton key of a point in the box [x0, x1] x [y0, y1], 32 bits per axis.
uint64_t morton_key(double x, double y, double x0, double y0, double x1, double y1);

}  // namespace shatter
