#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace shatter {

struct Bodies {
  std::vector<std::string> name;             // scene name (n_body)
  std::vector<uint32_t> material;            // material id (n_body)
  std::size_t size() const { return name.size(); }
};

}  // namespace shatter
