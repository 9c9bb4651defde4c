#pragma once
// Checkpoint files: a versioned binary container for a run's state, so that a run
// killed at any moment resumes from its last checkpoint to the same bits
// (docs/reliability.md). Layout (little-endian):
//   "SPHCKPT\0"  u32 format version  u32 dimension  u64 payload bytes  payload  u64 FNV-1a of payload
// The payload is whatever the writer put (Simulation<D>::save_state and the run loop's
// counters), read back in the same order. Files are written to a temporary name, synced
// and renamed: a reader sees a whole checkpoint or none.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace sph::io {

inline constexpr std::uint32_t kCheckpointVersion = 1;

// Appends plain values and arrays of them to a byte buffer.
class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.append(p, sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what a ByteWriter wrote; throws std::runtime_error past the end.
class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    need(sizeof(T));
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - at_) / sizeof(T)) throw std::runtime_error("checkpoint: an array runs past the end");
    std::vector<T> v(n);
    std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - at_) throw std::runtime_error("checkpoint: the data ends early");
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

std::uint64_t fnv1a(const std::string& bytes);

// Writes payload as a checkpoint file at `path` (temporary file, fsync, rename).
// Throws std::runtime_error if it cannot.
void write_checkpoint(const std::filesystem::path& path, int dimension, const std::string& payload);

// The payload of the checkpoint at `path`, or nullopt with `why` set if the file is
// missing, truncated, of another format version or dimension, or fails its checksum.
std::optional<std::string> read_checkpoint(const std::filesystem::path& path, int dimension, std::string& why);

}  // namespace sph::io
