#pragma once
// A text file that grows by whole lines (series.csv): rows are buffered and written with
// one write() each flush, so a killed run leaves complete lines, never half a row; a
// resumed run cuts the file back to the length its checkpoint recorded and goes on.
#include <filesystem>
#include <string>

namespace sph::io {

class AppendFile {
 public:
  AppendFile() = default;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  ~AppendFile();

  // Creates (truncates) the file, or, with keep_bytes >= 0, opens it cut back to that
  // many bytes (throws std::runtime_error if it is shorter: the checkpoint does not
  // belong to it).
  void open(const std::filesystem::path& path, long long keep_bytes = -1);
  void append(const std::string& text) { buffer_ += text; }
  // Writes the buffered lines; throws OutputError if the disk refuses them, leaving the
  // file as the last whole flush left it.
  void flush();
  std::size_t buffered() const { return buffer_.size(); }
  void discard() { buffer_.clear(); }          // rows that cannot be written (after flush threw)
  long long size() const { return written_; }  // bytes on disk after the last flush

 private:
  int fd_ = -1;
  std::filesystem::path path_;
  std::string buffer_;
  long long written_ = 0;
};

}  // namespace sph::io
