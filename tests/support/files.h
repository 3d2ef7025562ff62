// Test helpers for files: write a text file, base64 for glTF data URIs, the shared test data.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace facet::test {

inline std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  return path;
}

inline std::string read_text_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

inline std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8 | (unsigned char)bytes[i + 2];
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = (unsigned char)bytes[i] << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8;
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

// ../shared/data beside the project, or "" where it is absent.
inline std::string shared_data() {
  const std::filesystem::path p = std::filesystem::path(FACET_SOURCE_DIR) / ".." / "shared" / "data";
  return std::filesystem::is_directory(p) ? p.string() : std::string();
}

// A fresh directory under the test temp dir.
inline std::string temp_dir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(testing::TempDir()) / ("facet-" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string() + "/";
}

}  // namespace facet::test
