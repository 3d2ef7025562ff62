// facet/error.h — the one error type for bad input. Its message is a single line that names the
// source (a file name or "<stdin>") and the place in it, so the CLI can print it as it is.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace facet {

// Text from a file or an argument, fit to quote in a one-line message: control characters
// (line breaks, NUL, escape) become '?', and more than `max` bytes end in "...".
inline std::string printable(std::string_view text, size_t max = 80) {
  std::string s(text.substr(0, max));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  if (text.size() > max) s += "...";
  return s;
}

// The message is kept one line whatever it quotes: control characters become '?' and it is cut
// at 2000 bytes.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(printable(message, 2000)) {}
};

}  // namespace facet
