#pragma once
// Bad input, named where it is: the file, line and column (0 where it came from the command
// line) and the dotted key. Raised by scene loading and validation (engine/setup/), by the
// builder's geometric checks and by a checkpoint that does not fit its run (engine/io/); the
// CLI turns it into exit status 2.
#include <stdexcept>
#include <string>

namespace shatter {

struct SourcePos {
  std::string file;
  int line = 0, column = 0;          // 0 = not from the file (a --set override)
};

class SceneError : public std::runtime_error {
 public:
  SceneError(const SourcePos& pos, const std::string& key, const std::string& message);
  const SourcePos pos;
  const std::string key;
};

}  // namespace shatter
