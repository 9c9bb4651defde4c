#pragma once
// ParaView output: VTK XML UnstructuredGrid (.vtu) frames with raw binary appended
// data (little-endian, UInt64 headers), one vertex cell per particle, and a .pvd
// collection that indexes the frames by time. 2D runs are written in the x-z plane
// (y = 0), as DualSPHysics does, so "z up" holds in both dimensions.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sph::io {

struct FrameField {
  std::string name;
  int components = 1;             // 1 or 3
  std::vector<double> f64;        // used when !is_int
  std::vector<std::int32_t> i32;  // used when is_int
  bool is_int = false;
};

struct Frame {
  std::vector<double> points;  // 3 per particle
  std::vector<FrameField> fields;
  std::size_t count() const { return points.size() / 3; }
};

// Writes `frame` to `path` atomically (temporary file, then rename).
void write_vtu(const std::filesystem::path& path, const Frame& frame);

// The .pvd index; rewritten (atomically) after each frame so it is always valid.
class PvdIndex {
 public:
  explicit PvdIndex(std::filesystem::path path) : path_(std::move(path)) {}
  void add(double time, const std::string& relative_file);
  // The index as a checkpoint recorded it (a resumed run), rewritten.
  void reset(std::vector<std::pair<double, std::string>> entries);
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void write() const;
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

// Writes text to path via a temporary file and a rename: readers never see half a file.
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace sph::io
