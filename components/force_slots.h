#pragma once
// Per-entity force slots and the node incidence list that gathers them.
// Every force system writes only its own slots (triangle t owns slots 3t, 3t+1, 3t+2 in
// the order of its nodes). The gather sums, for each node, its slots in the fixed order
// of `node_slots`, so the result is bitwise independent of the thread count.
#include <cstdint>
#include <vector>

namespace shatter {

struct Incidence {
  std::vector<uint32_t> offsets;             // CSR row starts (n_nodes + 1)
  std::vector<uint32_t> slots;               // slot ids, ascending per node (n_slots)
};

struct ForceSlots {
  std::vector<double> fx, fy;                // force on the slot's node, N/m (n_slots)
};

}  // namespace shatter
