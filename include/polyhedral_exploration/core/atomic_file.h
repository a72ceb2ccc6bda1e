// Output files written all or nothing. The content goes to a temporary file beside the target,
// which commit() renames over it; an AtomicFile destroyed without commit() (an error on the way)
// removes its temporary file, and the target stays as it was: absent, or the old file.
#pragma once

#include <fstream>
#include <string>

namespace polyhedral_exploration {

class AtomicFile {
 public:
  // Opens the temporary file (binary). Throws std::runtime_error naming `path` and the reason.
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  // Flushes, checks that every write succeeded and renames the temporary file over the target.
  // Throws std::runtime_error naming the path (the temporary file is then removed).
  void commit();

 private:
  std::string path_, temporary_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes `content` to `path` through an AtomicFile.
void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace polyhedral_exploration
