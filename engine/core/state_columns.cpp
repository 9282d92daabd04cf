#include "engine/core/state_columns.h"

#include <type_traits>
#include <vector>

namespace shatter {
namespace {

std::size_t entries(const Model& m, Extent e) {
  const std::size_t nt = m.triangles.size(), nj = m.joints.size();
  switch (e) {
    case Extent::none: return 0;
    case Extent::nodes: return m.nodes.size();
    case Extent::nodes_and_one: return m.nodes.size() + 1;
    case Extent::triangles: return nt;
    case Extent::joints: return nj;
    case Extent::interface_joints: return m.xn_end - m.xn_begin;
    case Extent::slots: return 3 * nt + 4 * nj;
    case Extent::bodies: return m.bodies.size();
    case Extent::supports: return m.supports.size();
    case Extent::probes: return m.contact.probe_name.size();
    case Extent::section_filters: return 9 * m.sensors.sections();
    case Extent::flawless_joints: return m.joints.flawless.empty() ? 0 : nj;
    case Extent::release_watch: return m.stop_probe == UINT32_MAX ? 0 : 3;
  }
  return 0;
}

}  // namespace

void allocate_state(const Model& model, State& s) {
  visit_state_shaped(s, [&](const std::string&, auto& x, Shape shape) {
    using X = std::decay_t<decltype(x)>;
    if constexpr (requires { x.assign(std::size_t{0}, typename X::value_type{}); })
      x.assign(entries(model, shape.extent), static_cast<typename X::value_type>(shape.initial));
    else
      x = static_cast<X>(shape.initial);
  });
}

}  // namespace shatter
