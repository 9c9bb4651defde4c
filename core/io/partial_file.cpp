#include "core/io/partial_file.hpp"

#include <unistd.h>

#include <atomic>
#include <cstring>

namespace sph::io {

namespace {

// Fixed slots (no allocation), readable from a signal handler: the writers are the run
// loop's, one at a time, and the sweep's; a few slots are plenty.
constexpr int kSlots = 8;
constexpr std::size_t kPathMax = 4096;
char g_paths[kSlots][kPathMax];
std::atomic<bool> g_used[kSlots];

}  // namespace

PartialFile::PartialFile(std::string tmp_path) : path_(std::move(tmp_path)) {
  if (path_.size() >= kPathMax) return;
  for (int k = 0; k < kSlots; ++k) {
    bool expected = false;
    if (g_used[k].load() || !g_used[k].compare_exchange_strong(expected, true)) continue;
    std::memcpy(g_paths[k], path_.c_str(), path_.size() + 1);
    slot_ = k;
    return;
  }
}

PartialFile::~PartialFile() {
  if (slot_ < 0 && path_.empty()) return;
  if (!path_.empty()) ::unlink(path_.c_str());
  if (slot_ >= 0) g_used[slot_].store(false);
}

void PartialFile::commit() {
  path_.clear();
  if (slot_ >= 0) g_used[slot_].store(false);
  slot_ = -1;
}

void remove_partial_files() noexcept {
  for (int k = 0; k < kSlots; ++k)
    if (g_used[k].load()) ::unlink(g_paths[k]);
}

}  // namespace sph::io
