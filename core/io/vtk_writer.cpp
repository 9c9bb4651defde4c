#include "core/io/vtk_writer.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "core/config/errors.hpp"
#include "core/io/partial_file.hpp"

namespace sph::io {

namespace {

struct Block {
  const void* data;
  std::uint64_t bytes;
};

}  // namespace

void write_text_atomic(const std::filesystem::path& path, const std::string& text) {
  PartialFile tmp(path.string() + ".tmp");
  {
    std::ofstream out(tmp.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError(fmt::format("cannot write {}: {}", tmp.path(), std::strerror(errno)));
    out << text;
    out.flush();
    if (!out) throw OutputError(fmt::format("write to {} failed (disk full or file size limit)", tmp.path()));
  }
  std::filesystem::rename(tmp.path(), path);
  tmp.commit();
}

void write_vtu(const std::filesystem::path& path, const Frame& frame) {
  const std::size_t n = frame.count();
  std::vector<std::int64_t> connectivity(n), offsets(n);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  std::vector<Block> blocks;
  std::uint64_t offset = 0;
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  xml += fmt::format("<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  auto array = [&](const std::string& type, const std::string& name, int comps, const void* data, std::uint64_t bytes) {
    xml += fmt::format(
        "<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{}\"/>\n", type,
        name, comps, offset);
    blocks.push_back({data, bytes});
    offset += sizeof(std::uint64_t) + bytes;
  };
  xml += "<PointData>\n";
  for (const auto& f : frame.fields) {
    if (f.is_int)
      array("Int32", f.name, f.components, f.i32.data(), f.i32.size() * sizeof(std::int32_t));
    else
      array("Float64", f.name, f.components, f.f64.data(), f.f64.size() * sizeof(double));
  }
  xml += "</PointData>\n<Points>\n";
  array("Float64", "Points", 3, frame.points.data(), frame.points.size() * sizeof(double));
  xml += "</Points>\n<Cells>\n";
  array("Int64", "connectivity", 1, connectivity.data(), n * sizeof(std::int64_t));
  array("Int64", "offsets", 1, offsets.data(), n * sizeof(std::int64_t));
  array("UInt8", "types", 1, types.data(), n);
  xml += "</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";

  PartialFile tmp(path.string() + ".tmp");
  {
    std::ofstream out(tmp.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError(fmt::format("cannot write {}: {}", tmp.path(), std::strerror(errno)));
    out.write(xml.data(), static_cast<std::streamsize>(xml.size()));
    for (const auto& b : blocks) {
      out.write(reinterpret_cast<const char*>(&b.bytes), sizeof(b.bytes));
      out.write(static_cast<const char*>(b.data), static_cast<std::streamsize>(b.bytes));
    }
    const std::string tail = "\n</AppendedData>\n</VTKFile>\n";
    out.write(tail.data(), static_cast<std::streamsize>(tail.size()));
    out.flush();
    if (!out) throw OutputError(fmt::format("write to {} failed (disk full or file size limit)", tmp.path()));
  }
  std::filesystem::rename(tmp.path(), path);
  tmp.commit();
}

void PvdIndex::add(double time, const std::string& relative_file) {
  entries_.emplace_back(time, relative_file);
  write();
}

void PvdIndex::reset(std::vector<std::pair<double, std::string>> entries) {
  entries_ = std::move(entries);
  write();
}

void PvdIndex::write() const {
  std::string xml =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
      "byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& [t, f] : entries_)
    xml += fmt::format("  <DataSet timestep=\"{:.9g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, f);
  xml += "</Collection>\n</VTKFile>\n";
  write_text_atomic(path_, xml);
}

}  // namespace sph::io
