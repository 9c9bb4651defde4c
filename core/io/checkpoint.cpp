#include "core/io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/config/errors.hpp"
#include "core/io/partial_file.hpp"

namespace sph::io {

namespace {
constexpr char kMagic[8] = {'S', 'P', 'H', 'C', 'K', 'P', 'T', '\0'};
}

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

void write_checkpoint(const std::filesystem::path& path, int dimension, const std::string& payload) {
  ByteWriter head;
  for (char c : kMagic) head.put(c);
  head.put<std::uint32_t>(kCheckpointVersion);
  head.put<std::uint32_t>(static_cast<std::uint32_t>(dimension));
  head.put<std::uint64_t>(payload.size());
  ByteWriter tail;
  tail.put<std::uint64_t>(fnv1a(payload));
  PartialFile partial(path.string() + ".tmp");
  const std::string& tmp = partial.path();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(fmt::format("cannot write the checkpoint {}: {}", tmp, std::strerror(errno)));
  auto write_all = [&](const std::string& s) {
    std::size_t done = 0;
    while (done < s.size()) {
      const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  };
  const bool ok = write_all(head.bytes()) && write_all(payload) && write_all(tail.bytes()) && ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok) throw OutputError(fmt::format("cannot write the checkpoint {}: {}", tmp, std::strerror(err)));
  std::filesystem::rename(tmp, path);
  partial.commit();
}

std::optional<std::string> read_checkpoint(const std::filesystem::path& path, int dimension, std::string& why) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    why = "cannot be opened";
    return std::nullopt;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string all = ss.str();
  try {
    ByteReader r(all);
    for (char c : kMagic)
      if (r.get<char>() != c) {
        why = "is not a checkpoint of this program";
        return std::nullopt;
      }
    const auto version = r.get<std::uint32_t>();
    if (version != kCheckpointVersion) {
      why = fmt::format("has format version {}, this program reads version {}", version, kCheckpointVersion);
      return std::nullopt;
    }
    const auto dim = r.get<std::uint32_t>();
    if (static_cast<int>(dim) != dimension) {
      why = fmt::format("is of a {}D run, the scene is {}D", dim, dimension);
      return std::nullopt;
    }
    const auto bytes = r.get<std::uint64_t>();
    const std::size_t start = 8 + 4 + 4 + 8;
    if (all.size() != start + bytes + 8) {
      why = fmt::format("is truncated or padded ({} bytes, {} expected)", all.size(), start + bytes + 8);
      return std::nullopt;
    }
    std::string payload = all.substr(start, bytes);
    std::uint64_t sum = 0;
    std::memcpy(&sum, all.data() + start + bytes, sizeof(sum));
    if (sum != fnv1a(payload)) {
      why = "fails its checksum (damaged)";
      return std::nullopt;
    }
    return payload;
  } catch (const std::exception& e) {
    why = e.what();
    return std::nullopt;
  }
}

}  // namespace sph::io
