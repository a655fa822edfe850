#include "common/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace sigma {

AtomicFile::AtomicFile(const std::string& path)
    : path_(path), tmp_(path + ".tmp." + std::to_string(::getpid())) {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write '" + tmp_ + "' (for '" + path + "')");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok) throw std::runtime_error("error while writing '" + tmp_ + "'");
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error("cannot rename '" + tmp_ + "' to '" + path_ + "'");
  committed_ = true;
}

void replaceDirectory(const std::string& staged_dir, const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path old = fs::path(dir).string() + ".old." + std::to_string(::getpid());
  const bool had = fs::exists(dir);
  if (had) fs::rename(dir, old);
  try {
    fs::rename(staged_dir, dir);
  } catch (...) {
    if (had) fs::rename(old, dir);
    throw;
  }
  if (had) fs::remove_all(old);
}

}  // namespace sigma
