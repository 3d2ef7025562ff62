// facet/suggest.cpp — see suggest.h.
#include "facet/suggest.h"

#include <algorithm>

#include <fmt/format.h>

#include "facet/error.h"

namespace facet {

size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

std::string closest(std::string_view word, std::span<const std::string> names) {
  const auto bare = [](std::string_view s) {
    const size_t at = s.find_first_not_of('-');
    return at == std::string_view::npos ? s : s.substr(at);
  };
  const std::string_view w = bare(word.substr(0, 200));
  std::string best;
  size_t best_d = std::string::npos;
  for (const std::string& n : names) {
    const std::string_view b = bare(n);
    size_t d = edit_distance(w, b);
    const bool prefix = std::min(w.size(), b.size()) >= 3 && (w.starts_with(b) || b.starts_with(w));
    if (prefix) d = std::min(d, size_t(1));
    if (d < best_d && (prefix || d <= std::max<size_t>(1, w.size() / 3))) best = n, best_d = d;
  }
  return best;
}

std::string unknown_word(std::string_view what, std::string_view word, std::span<const std::string> names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::string c = closest(word, names);
  return fmt::format("unknown {} \"{}\" ({}known: {})", what, printable(word, 60), c.empty() ? "" : fmt::format("did you mean \"{}\"? ", c), list);
}

}  // namespace facet
