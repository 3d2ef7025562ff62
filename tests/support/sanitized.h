// The sanitizers' build runs the long statistical tests on a part of their cases.
//
// Under ASan + UBSan the code runs about ten times slower. What that build is for is memory and
// undefined behaviour, which every case of a sweep reaches through the same code; the release build
// runs every case and holds the statistics. So, under FACET_SANITIZED_TESTS, a sweep keeps a fixed
// quarter of its cases, chosen by a hash of the case's name (the same quarter in every run, and
// independent of the order and number of the other cases).
#pragma once

#include <cstdint>
#include <string_view>

namespace facet::test {

#ifdef FACET_SANITIZED_TESTS
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

// FNV-1a of a case's name: a fixed choice of cases, independent of their order.
inline std::uint32_t name_hash(std::string_view name) {
  std::uint32_t h = 2166136261u;
  for (char c : name) h = (h ^ std::uint8_t(c)) * 16777619u;
  return h;
}

// True for every case in the release build, for a fixed quarter of them under the sanitizers.
inline bool sanitizer_keeps(std::string_view name) { return !kSanitized || name_hash(name) % 4 == 0; }

}  // namespace facet::test
