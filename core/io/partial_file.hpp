#pragma once
// Files being written under a temporary name (NAME.tmp, renamed when whole). While one
// is open its name is registered here, so that a failed write removes it and a signal
// that ends the process at once (a second Ctrl-C) can remove it too: no half-written
// file is ever left, under its own name or the temporary one.
#include <string>

namespace sph::io {

class PartialFile {
 public:
  explicit PartialFile(std::string tmp_path);
  PartialFile(const PartialFile&) = delete;
  PartialFile& operator=(const PartialFile&) = delete;
  ~PartialFile();  // removes the temporary file unless committed
  const std::string& path() const { return path_; }
  void commit();  // the file was renamed: nothing to remove

 private:
  std::string path_;
  int slot_ = -1;
};

// Removes every registered temporary file; async-signal-safe (unlink only), for a
// signal handler that then calls _exit.
void remove_partial_files() noexcept;

}  // namespace sph::io
