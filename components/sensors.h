#pragma once
// Sensors: a point, resolved at build time to the element that contains it and the
// nearest node of that element.
#include <cstdint>
#include <string>
#include <vector>

namespace shatter {

enum SensorQuantity : uint8_t {
  kStress = 1, kMaxPrincipalStress = 2, kVelocity = 4, kAcceleration = 8,
};

struct Sensors {
  std::vector<std::string> name;             // scene name (n_sensor)
  std::vector<double> px, py;                // requested point, m (n_sensor)
  std::vector<uint32_t> triangle;            // containing triangle (n_sensor)
  std::vector<uint32_t> node;                // nearest node (n_sensor)
  std::vector<uint8_t> quantities;           // bit set of SensorQuantity (n_sensor)
  // Section-force probes (a [[probes]] of kind "section_force"): each section's nodes, the
  // nodes of its body at or above its height, ascending, in CSR form; its low-pass cutoff.
  std::vector<std::string> section_name;     // (n_section)
  std::vector<uint32_t> section_offsets;     // (n_section + 1)
  std::vector<uint32_t> section_nodes;
  std::vector<double> section_cutoff;        // Hz, 0 = no filtered output (n_section)
  std::size_t size() const { return name.size(); }
  std::size_t sections() const { return section_name.size(); }
};

}  // namespace shatter
