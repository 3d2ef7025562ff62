// facet/bsdf/brdf_file.cpp — see brdf_file.h.
#include "facet/bsdf/brdf_file.h"

#include <cctype>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/file.h"
#include "facet/math/from_chars.h"

namespace facet {

namespace {

constexpr size_t kMaxBrdfFileBytes = size_t(4) << 20;  // a shader; BRDF Explorer's are < 10 kB

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> tokens(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    const size_t start = i;
    while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

bool is_identifier(std::string_view s) {
  if (s.empty() || s.size() > 64 || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  // GLSL reserves names beginning gl_ and names with two underscores; facet's wrapper uses facet_.
  return s.rfind("gl_", 0) != 0 && s.find("__") == std::string_view::npos && s.rfind("facet_", 0) != 0;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& path) : text_(text), path_(path) {}

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", path_, line, what));
  }

  float number(std::string_view t, int line, std::string_view what) const {
    double v = 0;
    const char* b = t.data();
    if (!t.empty() && *b == '+') ++b;
    const auto [ptr, ec] = from_chars_double(b, t.data() + t.size(), v);
    if (ec != std::errc() || ptr != t.data() + t.size() || !std::isfinite(v) || std::abs(v) > 3.4e38)
      fail(line, fmt::format("{} '{}' is not a finite number", what, printable(t)));
    return static_cast<float>(v);
  }

  BrdfFile parse() {
    BrdfFile f;
    f.path = path_;
    f.name = std::filesystem::path(path_).stem().string();
    std::vector<std::string_view> lines;
    for (size_t start = 0; start <= text_.size();) {
      size_t end = text_.find('\n', start);
      if (end == std::string_view::npos) end = text_.size();
      std::string_view l = text_.substr(start, end - start);
      if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
      lines.push_back(l);
      start = end + 1;
    }
    if (text_.find('\0') != std::string_view::npos) {
      int line = 1;
      for (size_t i = 0; i < text_.find('\0'); ++i) line += text_[i] == '\n';
      fail(line, "a NUL byte: not a text file");
    }
    bool seen_analytic = false, seen_params = false, seen_shader = false;
    std::string section;  // "" outside
    int section_line = 0;
    std::string body;
    int body_line = 0;
    for (size_t i = 0; i < lines.size(); ++i) {
      const int line = int(i) + 1;
      const std::string_view raw = lines[i];
      const std::string_view t = trim(raw);
      if (t.rfind("::begin", 0) == 0 || t.rfind("::end", 0) == 0) {
        const auto tk = tokens(t);
        const bool begin = tk[0] == "::begin";
        if (tk[0] != "::begin" && tk[0] != "::end") fail(line, fmt::format("unknown directive '{}' (::begin NAME or ::end NAME)", printable(tk[0])));
        if (tk.size() != 2) fail(line, fmt::format("'{}' needs one section name", tk[0]));
        const std::string name(tk[1]);
        if (!seen_analytic) fail(line, "the file must begin with 'analytic'");
        if (begin) {
          if (!section.empty()) fail(line, fmt::format("'::begin {}' inside section '{}' (opened on line {})", printable(name), section, section_line));
          if (name != "parameters" && name != "shader" && name != "isFunc")
            fail(line, fmt::format("unknown section '{}' (parameters, shader or isFunc)", printable(name)));
          if ((name == "parameters" && seen_params) || (name == "shader" && seen_shader) || (name == "isFunc" && !f.is_func.empty()))
            fail(line, fmt::format("a second '{}' section", name));
          section = name, section_line = line, body.clear(), body_line = line + 1;
        } else {
          if (section.empty()) fail(line, fmt::format("'::end {}' without '::begin {}'", printable(name), printable(name)));
          if (name != section) fail(line, fmt::format("'::end {}' closes section '{}' (opened on line {})", printable(name), section, section_line));
          if (section == "parameters") seen_params = true;
          if (section == "shader") {
            seen_shader = true;
            if (trim(body).empty()) fail(section_line, "the shader section is empty");
            f.shader = body, f.shader_line = body_line;
          }
          if (section == "isFunc") {
            if (trim(body).empty()) fail(section_line, "the isFunc section is empty");
            f.is_func = body, f.is_func_line = body_line;
          }
          section.clear();
        }
        continue;
      }
      if (section == "shader" || section == "isFunc") {
        body.append(raw).append("\n");
        continue;
      }
      if (t.empty() || t[0] == '#') continue;
      if (!seen_analytic) {
        const auto tk = tokens(t);
        if (tk[0] != "analytic")
          fail(line, fmt::format("the first token is '{}', not 'analytic' (a BRDF Explorer .brdf file)", printable(tk[0], 40)));
        if (tk.size() > 1) fail(line, fmt::format("unexpected '{}' after 'analytic'", printable(tk[1], 40)));
        seen_analytic = true;
        continue;
      }
      if (section == "parameters") {
        param_line(f, t, line);
        continue;
      }
      fail(line, fmt::format("'{}' outside a section (comments begin with '#')", printable(t, 40)));
    }
    if (!seen_analytic) fail(1, "empty file: the first token must be 'analytic'");
    if (!section.empty()) fail(section_line, fmt::format("section '{}' is not closed ('::end {}')", section, section));
    if (!seen_shader) fail(int(lines.size()), "no shader section ('::begin shader' ... '::end shader')");
    if (f.shader.find("BRDF") == std::string::npos)
      fail(f.shader_line, "the shader section defines no function BRDF: vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y)");
    return f;
  }

 private:
  void param_line(BrdfFile& f, std::string_view t, int line) {
    // A comment may follow the values.
    if (const size_t hash = t.find('#'); hash != std::string_view::npos) t = trim(t.substr(0, hash));
    const auto tk = tokens(t);
    BrdfParam p;
    p.line = line;
    const std::string_view type = tk[0];
    size_t want = 0;
    if (type == "float") p.type = BrdfParam::Type::scalar, want = 5;
    else if (type == "bool") p.type = BrdfParam::Type::boolean, want = 3;
    else if (type == "color") p.type = BrdfParam::Type::color, want = 5;
    else fail(line, fmt::format("unknown parameter type '{}' (float, bool or color)", printable(type, 40)));
    if (tk.size() < 2) fail(line, fmt::format("a {} parameter needs a name", type));
    p.name = std::string(tk[1]);
    if (!is_identifier(p.name)) fail(line, fmt::format("parameter name '{}' is not a GLSL identifier", printable(p.name, 40)));
    if (tk.size() != want) {
      const char* form = type == "float" ? "float NAME MIN MAX DEFAULT" : type == "bool" ? "bool NAME 0|1" : "color NAME R G B";
      fail(line, fmt::format("parameter '{}': {} values where '{}' has {}", p.name, tk.size() - 2, form, want - 2));
    }
    if (f.find(p.name)) fail(line, fmt::format("parameter '{}' is declared twice (first on line {})", p.name, f.find(p.name)->line));
    switch (p.type) {
      case BrdfParam::Type::scalar: {
        p.min = number(tk[2], line, "minimum"), p.max = number(tk[3], line, "maximum");
        const float d = number(tk[4], line, "default");
        if (p.min > p.max) fail(line, fmt::format("parameter '{}': minimum {} is above maximum {}", p.name, p.min, p.max));
        if (d < p.min || d > p.max) fail(line, fmt::format("parameter '{}': default {} is outside [{}, {}]", p.name, d, p.min, p.max));
        p.value = Rgb(d, 0, 0);
        break;
      }
      case BrdfParam::Type::boolean: {
        if (tk[2] != "0" && tk[2] != "1") fail(line, fmt::format("bool parameter '{}': default '{}' is not 0 or 1", p.name, printable(tk[2], 40)));
        p.value = Rgb(tk[2] == "1" ? 1.0f : 0.0f, 0, 0);
        break;
      }
      case BrdfParam::Type::color: {
        float c[3];
        for (int k = 0; k < 3; ++k) {
          c[k] = number(tk[size_t(2 + k)], line, "colour component");
          if (c[k] < 0 || c[k] > 1) fail(line, fmt::format("color parameter '{}': component {} is outside [0, 1]", p.name, c[k]));
        }
        p.value = Rgb(c[0], c[1], c[2]);
        break;
      }
    }
    f.params.push_back(p);
  }

  std::string_view text_;
  std::string path_;
};

}  // namespace

const BrdfParam* BrdfFile::find(std::string_view param) const {
  for (const BrdfParam& p : params)
    if (p.name == param) return &p;
  return nullptr;
}

BrdfFile parse_brdf_file(std::string_view text, const std::string& path) { return Parser(text, path).parse(); }

BrdfFile load_brdf_file(const std::string& path) {
  return parse_brdf_file(read_input_file(path, "BRDF Explorer file", kMaxBrdfFileBytes), path);
}

void set_param(BrdfFile& file, std::string_view name, float value) {
  BrdfParam* p = const_cast<BrdfParam*>(file.find(name));
  if (!p) {
    std::string known;
    for (const BrdfParam& q : file.params) known += (known.empty() ? "" : ", ") + q.name;
    throw InputError(fmt::format("{}: no parameter '{}' (it has: {})", file.path, printable(name, 40), known.empty() ? "none" : known));
  }
  if (!std::isfinite(value)) throw InputError(fmt::format("{}: parameter '{}' = {} is not finite", file.path, p->name, value));
  switch (p->type) {
    case BrdfParam::Type::scalar:
      if (value < p->min || value > p->max)
        throw InputError(fmt::format("{}: parameter '{}' = {} is outside its range [{}, {}] (line {})", file.path, p->name, value, p->min, p->max, p->line));
      p->value = Rgb(value, 0, 0);
      break;
    case BrdfParam::Type::boolean:
      if (value != 0 && value != 1) throw InputError(fmt::format("{}: bool parameter '{}' = {} is not 0 or 1", file.path, p->name, value));
      p->value = Rgb(value, 0, 0);
      break;
    case BrdfParam::Type::color:
      if (value < 0 || value > 1) throw InputError(fmt::format("{}: color parameter '{}' = {} is outside [0, 1]", file.path, p->name, value));
      p->value = Rgb(value);
      break;
  }
}

void set_param(BrdfFile& file, std::string_view name, std::string_view text) {
  const BrdfParam* p = file.find(name);
  if (!p) set_param(file, name, 0.0f);  // throws, listing the parameters
  const auto parse = [&](std::string_view t) {
    t = trim(t);
    double v = 0;
    const char* b = t.data();
    if (!t.empty() && *b == '+') ++b;
    const auto [ptr, ec] = from_chars_double(b, t.data() + t.size(), v);
    if (ec != std::errc() || ptr != t.data() + t.size() || t.empty())
      throw InputError(fmt::format("{}: parameter '{}': '{}' is not a number", file.path, p->name, printable(t, 40)));
    return static_cast<float>(v);
  };
  if (p->type == BrdfParam::Type::boolean && (trim(text) == "true" || trim(text) == "false")) {
    set_param(file, name, trim(text) == "true" ? 1.0f : 0.0f);
    return;
  }
  if (p->type != BrdfParam::Type::color || text.find(',') == std::string_view::npos) {
    set_param(file, name, parse(text));
    return;
  }
  float c[3];
  size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const size_t comma = text.find(',', start);
    if ((k < 2) != (comma != std::string_view::npos))
      throw InputError(fmt::format("{}: color parameter '{}': '{}' is not R,G,B", file.path, p->name, printable(text, 40)));
    c[k] = parse(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (!(c[k] >= 0 && c[k] <= 1))
      throw InputError(fmt::format("{}: color parameter '{}': component {} is outside [0, 1]", file.path, p->name, c[k]));
    start = comma + 1;
  }
  const_cast<BrdfParam*>(p)->value = Rgb(c[0], c[1], c[2]);
}

std::string param_value_text(const BrdfParam& p) {
  // fmt's "{}" of a float: the shortest text that reads back as the same float.
  if (p.type == BrdfParam::Type::color) return fmt::format("{},{},{}", p.value.r, p.value.g, p.value.b);
  return fmt::format("{}", p.value.r);
}

std::string describe_params(const BrdfFile& file) {
  std::string out;
  for (const BrdfParam& p : file.params) {
    if (!out.empty()) out += ", ";
    if (p.type == BrdfParam::Type::color) out += fmt::format("{}={:g},{:g},{:g}", p.name, p.value.r, p.value.g, p.value.b);
    else out += fmt::format("{}={:g}", p.name, p.value.r);
  }
  return out;
}

}  // namespace facet
