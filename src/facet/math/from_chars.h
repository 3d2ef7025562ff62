// facet/math/from_chars.h — std::from_chars for a double, where the standard library has it
// (GCC's libstdc++), and an equivalent on strtod where it does not (the libc++ of Debian's
// emscripten 3.1.6, which the WebAssembly explorer is built with: web/). The same contract either
// way: the whole of [first, last) or a prefix of it in the C locale's syntax, no leading '+' or
// whitespace, result_out_of_range beyond a double's range.
#pragma once

#include <cerrno>
#include <cmath>
#include <charconv>
#include <cstdlib>
#include <string>
#include <system_error>

namespace facet {

inline std::from_chars_result from_chars_double(const char* first, const char* last, double& value) {
#if defined(__cpp_lib_to_chars) || defined(__GLIBCXX__)
  return std::from_chars(first, last, value);
#else
  // strtod accepts more than from_chars: leading whitespace and a '+' (refused here, as
  // from_chars refuses them) and hexadecimal with "0x" (left accepted: a number either way).
  if (first == last || *first == '+' || *first == ' ' || *first == '\t' || *first == '\n' || *first == '\r')
    return {first, std::errc::invalid_argument};
  const std::string copy(first, last);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(copy.c_str(), &end);
  if (end == copy.c_str()) return {first, std::errc::invalid_argument};
  const char* ptr = first + (end - copy.c_str());
  if (errno == ERANGE && (v == HUGE_VAL || v == -HUGE_VAL || v == 0)) return {ptr, std::errc::result_out_of_range};
  value = v;
  return {ptr, std::errc()};
#endif
}

}  // namespace facet
