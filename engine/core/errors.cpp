#include "engine/core/errors.h"

#include <sstream>

namespace shatter {

namespace {
std::string format_error(const SourcePos& pos, const std::string& key, const std::string& msg) {
  std::ostringstream os;
  os << pos.file;
  if (pos.line > 0) os << ':' << pos.line << ':' << pos.column;
  os << ": " << (key.empty() ? std::string("(scene)") : key) << ": " << msg;
  return os.str();
}
}  // namespace

SceneError::SceneError(const SourcePos& p, const std::string& k, const std::string& message)
    : std::runtime_error(format_error(p, k, message)), pos(p), key(k) {}

}  // namespace shatter
