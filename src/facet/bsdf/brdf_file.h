// facet/bsdf/brdf_file.h — Disney BRDF Explorer's `.brdf` file format, as BRDF Explorer reads it:
// the user's own analytic BRDF as a parameter table and a GLSL function. Parsing only; the GLSL is
// compiled and evaluated by GlslBrdf (glsl_brdf.h), never re-typed.
//
//   analytic                              the first token
//   # ...                                 comments, anywhere outside the shader's own text
//   ::begin parameters ... ::end parameters
//     float NAME MIN MAX DEFAULT          a slider (MIN ≤ DEFAULT ≤ MAX)
//     bool NAME 0|1                       a checkbox
//     color NAME R G B                    a colour (linear, each in [0, 1])
//   ::begin shader ... ::end shader       desktop GLSL defining
//                                         vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y)
//                                         (L, V unit, towards the light and the viewer; N, X, Y
//                                         the normal, tangent and bitangent)
//   ::begin isFunc ... ::end isFunc       optional: the file's own importance sampler (kept as
//                                         text; facet samples with its own tabulated sampler)
//
//   parse_brdf_file(text, path)   a BrdfFile, or InputError "<path>:<line>: <what is wrong>" for an
//                                 unknown first token, type or section, min > max, a default out
//                                 of range, a duplicate or malformed name, a missing section, text
//                                 outside a section, an unclosed section
//   load_brdf_file(path)          reads the file (InputError naming it when it cannot) and parses
//   set_param(file, name, value)  a parameter's value: float in [MIN, MAX], bool 0/1/true/false,
//                                 color "R,G,B"; InputError naming the file and the parameter
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "facet/math/color.h"

namespace facet {

struct BrdfParam {
  enum class Type { scalar, boolean, color };
  Type type = Type::scalar;
  std::string name;
  float min = 0, max = 1;  // scalar: the slider's range; colour: [0, 1]
  Rgb value;               // scalar: value.r; boolean: 0 or 1; colour: the colour
  int line = 0;            // where the file declares it
};

struct BrdfFile {
  std::string path;          // as given
  std::string name;          // the file name without folder and extension
  std::vector<BrdfParam> params;
  std::string shader;        // the shader section's text, verbatim
  int shader_line = 0;       // the file's line of the shader text's first line
  std::string is_func;       // the isFunc section's text, or empty
  int is_func_line = 0;

  const BrdfParam* find(std::string_view param) const;
};

BrdfFile parse_brdf_file(std::string_view text, const std::string& path);
BrdfFile load_brdf_file(const std::string& path);
// `value` as text (the CLI's --param NAME=VALUE, a scene's "params"); throws InputError.
void set_param(BrdfFile& file, std::string_view name, std::string_view value);
void set_param(BrdfFile& file, std::string_view name, float value);
// A parameter's value as set_param reads it back exactly ("0.25", "1", "0.5,0.5,0.5").
std::string param_value_text(const BrdfParam& p);
// "alphaX=0.2, useFresnel=1, color=0.5,0.5,0.5": the current values, in the file's order.
std::string describe_params(const BrdfFile& file);

}  // namespace facet
