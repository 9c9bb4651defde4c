#include "core/io/run_summary.hpp"

#include <fmt/format.h>

#include "sph_git_commit.hpp"  // generated at build time (cmake/git_commit.cmake)

namespace sph::io {

namespace {

// The length of the valid UTF-8 sequence at s[i], 0 if it is not one.
std::size_t utf8_length(const std::string& s, std::size_t i) {
  const auto b = static_cast<unsigned char>(s[i]);
  const std::size_t n = b >= 0xF0 && b <= 0xF4 ? 4 : (b >= 0xE0 ? 3 : (b >= 0xC2 && b <= 0xDF ? 2 : 0));
  if (n == 0 || b > 0xF4 || i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
  return n;
}

// A JSON string's contents: quotes, backslashes and control characters escaped, and a
// byte that is not UTF-8 (a file name in another encoding) as U+FFFD.
std::string esc(const std::string& s) {
  std::string o;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (static_cast<unsigned char>(c) >= 0x80) {
      const std::size_t n = utf8_length(s, i);
      if (n == 0) {
        o += "\\ufffd";
      } else {
        o.append(s, i, n);
        i += n - 1;
      }
      continue;
    }
    switch (c) {
      case '"':
        o += "\\\"";
        break;
      case '\\':
        o += "\\\\";
        break;
      case '\n':
        o += "\\n";
        break;
      case '\t':
        o += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          o += fmt::format("\\u{:04x}", static_cast<int>(c));
        else
          o += c;
    }
  }
  return o;
}

}  // namespace

std::string git_commit() {
  return SPH_GIT_COMMIT;
}
std::string compiler() {
  return SPH_COMPILER;
}
std::string compile_flags() {
  return SPH_CXX_FLAGS;
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

std::string RunSummary::to_json() const {
  std::string j = "{\n";
  auto str = [&](const char* k, const std::string& v) { j += fmt::format("  \"{}\": \"{}\",\n", k, esc(v)); };
  auto raw = [&](const char* k, const std::string& v) { j += fmt::format("  \"{}\": {},\n", k, v); };
  str("status", status);
  raw("exit_code", std::to_string(exit_code));
  str("message", message);
  str("failure_cause", failure_cause);
  str("scene_file", scene_file);
  str("scene_name", scene_name);
  str("scene_hash", scene_hash);
  raw("dimension", std::to_string(dimension));
  raw("end_time", fmt::format("{:.9g}", end_time));
  raw("t", fmt::format("{:.9g}", t));
  raw("steps", std::to_string(steps));
  raw("fluid_particles", std::to_string(fluid_particles));
  raw("wall_particles", std::to_string(wall_particles));
  raw("particles_out", std::to_string(particles_out));
  raw("wall_seconds", fmt::format("{:.6g}", wall_seconds));
  raw("particle_steps_per_second", fmt::format("{:.6g}", particle_steps_per_second));
  raw("bytes_per_particle", std::to_string(bytes_per_particle));
  raw("threads", std::to_string(threads));
  for (const auto& [k, v] : notes) j += fmt::format("  \"{}\": \"{}\",\n", esc(k), esc(v));
  j += "  \"provenance\": {\n";
  j += fmt::format("    \"git_commit\": \"{}\",\n    \"compiler\": \"{}\",\n    \"flags\": \"{}\"\n  }}\n}}\n",
                   esc(git_commit()), esc(compiler()), esc(compile_flags()));
  return j;
}

}  // namespace sph::io
