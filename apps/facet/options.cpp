// apps/facet/options.cpp — see options.h.
#include "options.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "facet/suggest.h"

namespace facet::cli {

namespace {

// A number as people write it: CLI11 prints a float range's ends as "89.900000".
std::string trim_number(const std::string& t) {
  if (t.find('.') == std::string::npos || t.find_first_of("eE") != std::string::npos) return t;
  std::string s = t;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s.empty() || s == "-" ? "0" : s;
}

bool is_number(const std::string& t) {
  if (t.empty()) return false;
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return end && *end == '\0';
}

// CLI11's "Value X not in range A to B": a word that is no number says so; the range's ends read
// as numbers ("0 to 89.9").
std::string reword_range(const std::string& msg) {
  const std::string value = "Value ", range = " not in range ", to = " to ";
  const size_t v = msg.find(value), r = msg.find(range);
  if (v == std::string::npos || r == std::string::npos || r < v) return msg;
  const size_t t = msg.find(to, r + range.size());
  if (t == std::string::npos) return msg;
  const std::string x = msg.substr(v + value.size(), r - v - value.size());
  const std::string lo = msg.substr(r + range.size(), t - r - range.size());
  size_t hi_end = msg.find_first_of(" ;(", t + to.size());
  if (hi_end == std::string::npos) hi_end = msg.size();
  const std::string hi = msg.substr(t + to.size(), hi_end - t - to.size());
  const std::string what = is_number(x) ? x + " is out of range " + trim_number(lo) + " to " + trim_number(hi)
                                        : "'" + x + "' is not a number (" + trim_number(lo) + " to " + trim_number(hi) + ")";
  return msg.substr(0, v) + what + msg.substr(hi_end);
}

}  // namespace

std::string one_line_parse_error(const CLI::ParseError& e, const CLI::App& root) {
  // The subcommand being parsed: the deepest one selected.
  const CLI::App* app = &root;
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (const CLI::App* sub : app->get_subcommands()) {
      app = sub, deeper = true;
      break;
    }
  }
  std::string msg = e.what();
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  msg = reword_range(msg);
  while (!msg.empty() && msg.back() == ' ') msg.pop_back();
  std::string where;
  for (const CLI::App* p = app; p && p != &root; p = p->get_parent()) where = p->get_name() + (where.empty() ? "" : " ") + where;
  where = where.empty() ? "facet" : "facet " + where;

  std::vector<std::string> names;
  for (const CLI::Option* o : app->get_options()) {
    if (o->get_group().empty()) continue;  // hidden aliases are not suggested
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
  }
  for (const CLI::App* sub : app->get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());

  // The words the parser did not take. When it stopped first for something missing (a required
  // option, a subcommand), they are what went wrong and are reported instead: `facet rendr` is an
  // unknown subcommand, not a missing one; `bake --lveels 2` an unknown option, not a missing --out.
  std::vector<std::string> words;
  const std::string marker = "not expected:";
  const size_t at = msg.find(marker);
  if (at != std::string::npos) {
    std::istringstream in(msg.substr(at + marker.size()));
    for (std::string w; in >> w;) words.push_back(w);
  } else if (const std::vector<std::string> extras = app->remaining(); !extras.empty()) {
    words = extras;
    const bool has_subcommands = !app->get_subcommands([](const CLI::App*) { return true; }).empty();
    if (has_subcommands && extras[0].rfind('-', 0) != 0) {
      msg = "unknown subcommand '" + extras[0] + "'";
      words = {extras[0]};
    } else {
      std::string list;
      for (const std::string& w : extras) list += (list.empty() ? "" : " ") + w;
      msg = std::string(extras.size() == 1 ? "The following argument was not expected: " : "The following arguments were not expected: ") + list;
    }
  }
  std::string hints;
  for (const std::string& w : words) {
    if (w.empty() || (w[0] != '-' && names.empty())) continue;
    const std::string option = w.substr(0, w.find('='));
    const std::string c = closest(option, names);
    if (!c.empty() && c != option) hints += "; did you mean " + c + " for " + option + "?";
  }
  return where + ": " + msg + hints + " (see " + where + " --help)";
}

}  // namespace facet::cli
