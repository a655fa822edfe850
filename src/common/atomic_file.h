// Write-then-rename so that a failed write never destroys a good file (DESIGN.md rules).
#pragma once
#include <fstream>
#include <string>

namespace sigma {

class AtomicFile {
 public:
  // Opens "<path>.tmp.<pid>" for binary writing; throws std::runtime_error naming the path.
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();  // removes the temp file unless commit() succeeded
  std::ofstream& stream() { return out_; }
  // Flushes and renames the temp file over `path`; throws on any I/O error.
  void commit();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Replaces directory `dir` with `staged_dir` (both on the same file system): the old
// directory, if any, is moved aside and removed only after the rename succeeded.
void replaceDirectory(const std::string& staged_dir, const std::string& dir);

}  // namespace sigma
