// tests/fuzz/harness.h — what every libFuzzer harness shares (tests/fuzz/README.md).
//
//   as_file(data, size, name)   the input as a file NAME in a per-process temporary folder: the
//                               loaders take paths and resolve references next to them
//   expect_clean(fn)            runs fn; an InputError whose message is one line is the expected
//                               answer to bad input; any other exception, or a message with a
//                               line break, is a finding (abort, so libFuzzer keeps the input)
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include "facet/error.h"

namespace facet::fuzz {

inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string d = std::string(base && *base ? base : "/tmp") + "/facet-fuzz-" + std::to_string(getpid());
    ::mkdir(d.c_str(), 0700);
    return d;
  }();
  return dir;
}

inline std::string as_file(const uint8_t* data, size_t size, const std::string& name) {
  const std::string path = scratch_dir() + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

template <typename F>
void expect_clean(F&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    if (msg.find('\n') != std::string::npos || msg.find('\r') != std::string::npos) {
      std::fprintf(stderr, "facet fuzz: an error message spans lines: %s\n", msg.c_str());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "facet fuzz: not an InputError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace facet::fuzz
