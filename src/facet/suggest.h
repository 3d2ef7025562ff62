// facet/suggest.h — "did you mean": the known name closest to a mistyped one, for every place that
// names an unknown word (the CLI's options and subcommands, scene and material keys).
//
//   edit_distance(a, b)     Damerau–Levenshtein (optimal string alignment): insertions, deletions,
//                           substitutions and transpositions of two adjacent characters each count
//                           one (--modle is one edit from --model)
//   closest(word, names)    the name closest to `word` if close — within a third of its length in
//                           edits, or one a prefix of the other (--outfile, --out) — else ""; leading
//                           dashes are not compared
//   unknown_word(what, word, names)   `unknown <what> "word" (did you mean "x"?; known: a, b, …)`
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace facet {

size_t edit_distance(std::string_view a, std::string_view b);
std::string closest(std::string_view word, std::span<const std::string> names);
std::string unknown_word(std::string_view what, std::string_view word, std::span<const std::string> names);

}  // namespace facet
