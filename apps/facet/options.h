// apps/facet/options.h — the options every subcommand spells alike, so that a user can guess one
// from another's: -o/--out, --in, -j/--threads, -s/--seed, -m/--model, --measured FILE,
// -q/--quiet. Old spellings (brdf's --input/--output) stay as hidden aliases for one release.
// Also the one-line form of parser errors with a "did you mean" for near-miss options.
#pragma once

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "facet/bsdf/disney.h"
#include "facet/error.h"

namespace facet::cli {

// A hidden alias: an option of its own (CLI11 cannot hide one name of an option) bound to the
// same variable, left out of --help.
template <typename T>
void add_hidden_alias(CLI::App* sub, const std::string& names, T& value) {
  sub->add_option(names, value)->group("");
}

inline CLI::Option* add_out_option(CLI::App* sub, std::string& out, const std::string& help) {
  return sub->add_option("-o,--out", out, help);
}

inline CLI::Option* add_threads_option(CLI::App* sub, int& threads, const std::string& help = "threads (0: all cores); the result does not depend on it") {
  return sub->add_option("-j,--threads", threads, help)->capture_default_str()->check(CLI::Range(0, 1024));
}

inline CLI::Option* add_seed_option(CLI::App* sub, uint64_t& seed, const std::string& help = "random seed") {
  return sub->add_option("-s,--seed", seed, help)->capture_default_str();
}

inline CLI::Option* add_model_option(CLI::App* sub, std::string& model, const std::string& help) {
  return sub->add_option("-m,--model", model, help);
}

// The model an -m/--model value names, or an InputError saying which exist.
inline Model model_option(const std::string& name) {
  const auto m = parse_model(name);
  if (!m) throw InputError(fmt::format("--model: unknown model '{}' (disney2012 or principled)", name));
  return *m;
}

inline CLI::Option* add_quiet_flag(CLI::App* sub, bool& quiet) {
  return sub->add_flag("-q,--quiet", quiet, "print no progress");
}

// The message of a CLI11 parse error as one line, with a suggestion for each unknown option that
// is close to one `app` (the subcommand being parsed) knows: "--outfile" → "--out".
std::string one_line_parse_error(const CLI::ParseError& e, const CLI::App& app);

}  // namespace facet::cli
