// facet/plot/table.cpp — Table::to_csv.
#include <fmt/format.h>

#include "facet/plot/views.h"

namespace facet::plot {

std::string Table::to_csv() const {
  std::string s;
  for (size_t i = 0; i < columns.size(); ++i) s += (i ? "," : "") + columns[i];
  s += "\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    std::string line;
    if (!labels.empty()) {  // RFC 4180: quote a label holding a comma or a quote
      const std::string& l = labels[r];
      if (l.find_first_of(",\"\n") == std::string::npos) {
        line = l;
      } else {
        line.push_back('"');  // (not `line = "\""`: GCC 12's -Wrestrict false positive, PR 105329)
        for (char ch : l) line += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        line.push_back('"');
      }
    }
    for (size_t i = 0; i < rows[r].size(); ++i)
      line += fmt::format("{}{:.9g}", (i == 0 && labels.empty()) ? "" : ",", rows[r][i]);
    s += line + "\n";
  }
  return s;
}

}  // namespace facet::plot
