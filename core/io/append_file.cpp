#include "core/io/append_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "core/config/errors.hpp"

namespace sph::io {

AppendFile::~AppendFile() {
  try {
    flush();
  } catch (...) {  // a destructor does not throw; run_scene flushes (and reports) first
  }
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::open(const std::filesystem::path& path, long long keep_bytes) {
  path_ = path;
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (keep_bytes < 0 ? O_TRUNC : 0);
  fd_ = ::open(path.c_str(), flags, 0644);
  if (fd_ < 0) throw OutputError(fmt::format("cannot open {}: {}", path.string(), std::strerror(errno)));
  written_ = 0;
  if (keep_bytes >= 0) {
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || st.st_size < keep_bytes)
      throw OutputError(fmt::format("{} holds {} bytes, fewer than the {} its checkpoint recorded", path.string(),
                                    static_cast<long long>(st.st_size), keep_bytes));
    if (::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0)
      throw OutputError(fmt::format("cannot cut {} back: {}", path.string(), std::strerror(errno)));
    written_ = keep_bytes;
  }
  if (::lseek(fd_, static_cast<off_t>(written_), SEEK_SET) < 0)
    throw OutputError(fmt::format("cannot seek in {}: {}", path.string(), std::strerror(errno)));
}

void AppendFile::flush() {
  std::size_t done = 0;
  while (fd_ >= 0 && done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // Disk full or the file size limit: the rows written whole stay, a partly written
      // one is cut back off; the rest stay buffered for a later flush or discard().
      const int err = n < 0 ? errno : ENOSPC;
      const std::size_t last_newline = done > 0 ? buffer_.rfind('\n', done - 1) : std::string::npos;
      const std::size_t whole = last_newline == std::string::npos ? 0 : last_newline + 1;
      if (whole < done && ::ftruncate(fd_, static_cast<off_t>(written_ + static_cast<long long>(whole))) == 0)
        ::lseek(fd_, static_cast<off_t>(written_ + static_cast<long long>(whole)), SEEK_SET);
      written_ += static_cast<long long>(whole);
      buffer_.erase(0, whole);
      throw OutputError(fmt::format("cannot write {}: {}", path_.string(), std::strerror(err)));
    }
    done += static_cast<std::size_t>(n);
  }
  written_ += static_cast<long long>(done);
  buffer_.clear();
}

}  // namespace sph::io
