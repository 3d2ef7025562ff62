// facet/bsdf/glsl_es.h — a `.brdf` file's desktop GLSL as GLSL ES 3.00, for WebGL2 (the explorer)
// and GLSL ES 3.10 compute (the native check that the translation changes no value).
//
// BRDF Explorer's files are desktop GLSL, which converts int to float implicitly: `1 - f0`,
// `pow(1 - u, 5)`, `NdotH < 0`, `return 0;` in a float function. GLSL ES has no implicit
// conversions, so WebGL2 refuses most of the files as written. The translation types every
// expression (declarations, parameters, the file's uniforms, user functions and their overloads,
// the built-in functions, swizzles, struct fields, arrays) and makes each conversion desktop GLSL
// would make explicit, where it makes it and nowhere else:
//   an int operand of an arithmetic or relational operator whose other operand is float,
//   an int value assigned, initialised, returned or passed where a float is declared,
//   an int branch of ?: whose other branch is float, an int argument of a float-only built-in
//   (pow, mix, step, …) or of abs/min/max/clamp/sign beside a float argument.
// A literal made of digits and + - * ( ) only is rewritten as float literals (`1 - f0` →
// `1.0 - f0`); any other int expression is wrapped (`1/2` → `float(1/2)`, which keeps desktop
// GLSL's integer division). Text, comments and lines are otherwise kept as they are (the compiler's
// line numbers stay the file's), and a `lf` suffix (desktop double literals) loses its suffix.
//
//   glsl_es_from_desktop(source, globals)   the translated text; `globals` are variables declared
//                                           outside `source` (the file's parameters as uniforms)
//   GlslEsTranslation::conversions          how many conversions were made explicit
//   What it cannot parse is left as written (the ES compiler then names it); it never throws.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace facet {

struct GlslEsTranslation {
  std::string text;
  int conversions = 0;
  bool parsed = true;  // false: a construct the translator does not know stopped it (text as far as typed)
};

// (type, name) pairs: "float", "vec3", "bool", "int", …
using GlslGlobals = std::vector<std::pair<std::string, std::string>>;
GlslEsTranslation glsl_es_from_desktop(std::string_view source, const GlslGlobals& globals = {});

}  // namespace facet
