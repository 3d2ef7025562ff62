// facet/bsdf/glsl_es.cpp — see glsl_es.h. A tokenizer, a symbol table with scopes and a
// recursive-descent parser of GLSL's statements and expressions (precedence climbing) that types
// each expression and records the conversions as text inserted around tokens.
#include "facet/bsdf/glsl_es.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <set>
#include <unordered_map>

#include <fmt/format.h>

namespace facet {

namespace {

// --- tokens ---------------------------------------------------------------------------------

struct Tok {
  enum Kind { ident, int_lit, float_lit, punct, end } kind = end;
  std::string text;
  std::string pre;  // whitespace, comments and preprocessor lines before the token, verbatim
};

bool ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool ident_char(char c) { return ident_start(c) || (c >= '0' && c <= '9'); }
bool digit(char c) { return c >= '0' && c <= '9'; }

// An object-like macro's name and its replacement text (#define NAME VALUE), typed by the translator
// where the replacement is one literal.
using Defines = std::vector<std::pair<std::string, std::string>>;

void note_define(std::string_view line, Defines* defines) {
  size_t i = line.find_first_not_of(" \t", 1);
  if (i == std::string_view::npos || line.compare(i, 6, "define") != 0) return;
  i = line.find_first_not_of(" \t", i + 6);
  if (i == std::string_view::npos || !ident_start(line[i])) return;
  size_t e = i;
  while (e < line.size() && ident_char(line[e])) ++e;
  if (e < line.size() && line[e] == '(') return;  // a function-like macro
  const size_t v = line.find_first_not_of(" \t", e);
  const size_t ve = line.find_last_not_of(" \t\r");
  defines->emplace_back(std::string(line.substr(i, e - i)), v == std::string_view::npos ? "" : std::string(line.substr(v, ve + 1 - v)));
}

std::vector<Tok> tokenize(std::string_view s, Defines* defines = nullptr) {
  std::vector<Tok> out;
  std::string pre;
  size_t i = 0;
  bool line_start = true;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      pre += c, ++i, line_start = true;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      pre += c, ++i;
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') pre += s[i++];
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      const size_t e = s.find("*/", i + 2);
      const size_t stop = e == std::string_view::npos ? s.size() : e + 2;
      pre.append(s.substr(i, stop - i)), i = stop;
      continue;
    }
    if (c == '#' && line_start) {  // a preprocessor line, with its continuations
      const size_t start = i;
      while (i < s.size() && s[i] != '\n') {
        if (s[i] == '\\' && i + 1 < s.size() && s[i + 1] == '\n') pre += s[i++];
        pre += s[i++];
      }
      if (defines) note_define(s.substr(start, i - start), defines);
      continue;
    }
    line_start = false;
    Tok t;
    t.pre = std::move(pre);
    pre.clear();
    const size_t start = i;
    if (ident_start(c)) {
      while (i < s.size() && ident_char(s[i])) ++i;
      t.kind = Tok::ident;
    } else if (digit(c) || (c == '.' && i + 1 < s.size() && digit(s[i + 1]))) {
      bool is_float = false;
      if (c == '0' && i + 1 < s.size() && (s[i + 1] == 'x' || s[i + 1] == 'X')) {
        i += 2;
        while (i < s.size() && std::isxdigit(static_cast<unsigned char>(s[i]))) ++i;
      } else {
        while (i < s.size() && digit(s[i])) ++i;
        if (i < s.size() && s[i] == '.') {
          is_float = true, ++i;
          while (i < s.size() && digit(s[i])) ++i;
        }
        if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
          size_t j = i + 1;
          if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
          if (j < s.size() && digit(s[j])) {
            is_float = true, i = j;
            while (i < s.size() && digit(s[i])) ++i;
          }
        }
        if (i < s.size() && (s[i] == 'f' || s[i] == 'F')) is_float = true, ++i;
        else if (i + 1 < s.size() && (s[i] == 'l' || s[i] == 'L') && (s[i + 1] == 'f' || s[i + 1] == 'F')) is_float = true, i += 2;
      }
      if (!is_float && i < s.size() && (s[i] == 'u' || s[i] == 'U')) ++i;
      t.kind = is_float ? Tok::float_lit : Tok::int_lit;
    } else {
      static const char* const kOps[] = {"<<=", ">>=", "++", "--", "<=", ">=", "==", "!=", "&&", "||", "^^", "+=", "-=",
                                         "*=",  "/=",  "%=", "&=", "|=", "^=", "<<", ">>"};
      t.kind = Tok::punct;
      size_t len = 1;
      for (const char* op : kOps)
        if (s.substr(i, std::char_traits<char>::length(op)) == op) {
          len = std::char_traits<char>::length(op);
          break;
        }
      i += len;
    }
    t.text = std::string(s.substr(start, i - start));
    out.push_back(std::move(t));
  }
  Tok end;
  end.pre = std::move(pre);
  out.push_back(std::move(end));
  return out;
}

// --- types ----------------------------------------------------------------------------------

struct Ty {
  enum Base { unknown, void_, boolean, int_, uint_, float_, struct_ } base = unknown;
  int n = 1;       // vector size (a matrix's rows)
  int cols = 0;    // a matrix's columns; 0 for scalars and vectors
  bool array = false;
  std::string name;  // a struct's
  bool numeric_int() const { return (base == int_ || base == uint_) && !array; }
  bool is_float() const { return base == float_ && !array; }
};

Ty scalar(Ty::Base b, int n = 1) {
  Ty t;
  t.base = b, t.n = n;
  return t;
}

// A built-in type's name as a Ty; unknown for anything else (samplers, user structs).
Ty builtin_type(const std::string& s) {
  if (s == "float") return scalar(Ty::float_);
  if (s == "int") return scalar(Ty::int_);
  if (s == "uint") return scalar(Ty::uint_);
  if (s == "bool") return scalar(Ty::boolean);
  if (s == "void") return scalar(Ty::void_);
  if (s == "double") return scalar(Ty::float_);
  const auto vec = [&](const char* prefix, Ty::Base b) -> Ty {
    const size_t k = std::char_traits<char>::length(prefix);
    if (s.size() == k + 1 && s.compare(0, k, prefix) == 0 && s[k] >= '2' && s[k] <= '4') return scalar(b, s[k] - '0');
    return {};
  };
  for (const auto& [prefix, b] : {std::pair{"vec", Ty::float_}, {"dvec", Ty::float_}, {"ivec", Ty::int_}, {"uvec", Ty::uint_}, {"bvec", Ty::boolean}})
    if (Ty t = vec(prefix, b); t.base != Ty::unknown) return t;
  if (s.size() >= 4 && (s.compare(0, 3, "mat") == 0 || s.compare(0, 4, "dmat") == 0)) {
    const std::string d = s.substr(s[0] == 'd' ? 4 : 3);
    if (d.size() == 1 && d[0] >= '2' && d[0] <= '4') {
      Ty t = scalar(Ty::float_, d[0] - '0');
      t.cols = t.n;
      return t;
    }
    if (d.size() == 3 && d[1] == 'x' && d[0] >= '2' && d[0] <= '4' && d[2] >= '2' && d[2] <= '4') {
      Ty t = scalar(Ty::float_, d[2] - '0');
      t.cols = d[0] - '0';
      return t;
    }
  }
  return {};
}

const std::set<std::string>& qualifiers() {
  static const std::set<std::string> q = {"const", "uniform", "in", "out", "inout", "highp", "mediump", "lowp", "flat", "smooth",
                                          "noperspective", "invariant", "centroid", "precise", "attribute", "varying"};
  return q;
}

struct Func {
  Ty ret;
  std::vector<Ty> params;
};

// Built-in functions by how their arguments convert.
enum class Builtin { none, float_generic, float_scalar, cross, bool_result, mixed, same };
Builtin builtin_kind(const std::string& f) {
  static const std::set<std::string> generic = {
      "radians", "degrees", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh", "acosh", "atanh",
      "pow", "exp", "log", "exp2", "log2", "sqrt", "inversesqrt", "floor", "ceil", "fract", "mod", "step", "smoothstep",
      "mix", "trunc", "round", "roundEven", "normalize", "reflect", "refract", "faceforward", "dFdx", "dFdy", "fwidth"};
  static const std::set<std::string> to_scalar = {"length", "distance", "dot", "determinant"};
  static const std::set<std::string> mixed = {"abs", "sign", "min", "max", "clamp"};
  if (generic.count(f)) return Builtin::float_generic;
  if (to_scalar.count(f)) return Builtin::float_scalar;
  if (f == "cross") return Builtin::cross;
  if (f == "isnan" || f == "isinf") return Builtin::bool_result;
  if (mixed.count(f)) return Builtin::mixed;
  if (f == "transpose" || f == "inverse" || f == "matrixCompMult") return Builtin::same;
  return Builtin::none;
}

std::string float_literal(const std::string& int_text) {
  long long v = 0;
  std::string digits = int_text;
  if (!digits.empty() && (digits.back() == 'u' || digits.back() == 'U')) digits.pop_back();
  if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) v = std::strtoll(digits.c_str() + 2, nullptr, 16);
  else if (digits.size() > 1 && digits[0] == '0') v = std::strtoll(digits.c_str(), nullptr, 8);
  else return digits + ".0";
  return fmt::format("{}.0", v);
}

// GLSL ES 3.00's built-in functions: a shader may not redefine or overload them (desktop GLSL may:
// a user's `reflect` hides the built-in), so a file's function of one of these names is renamed.
bool es_builtin_function(const std::string& f) {
  static const std::set<std::string> names = {
      "radians", "degrees", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "asinh", "acosh", "atanh", "pow",
      "exp", "log", "exp2", "log2", "sqrt", "inversesqrt", "abs", "sign", "floor", "trunc", "round", "roundEven", "ceil", "fract",
      "mod", "modf", "min", "max", "clamp", "mix", "step", "smoothstep", "isnan", "isinf", "floatBitsToInt", "floatBitsToUint",
      "intBitsToFloat", "uintBitsToFloat", "packSnorm2x16", "unpackSnorm2x16", "packUnorm2x16", "unpackUnorm2x16",
      "packHalf2x16", "unpackHalf2x16", "length", "distance", "dot", "cross", "normalize", "faceforward", "reflect", "refract",
      "matrixCompMult", "outerProduct", "transpose", "determinant", "inverse", "lessThan", "lessThanEqual", "greaterThan",
      "greaterThanEqual", "equal", "notEqual", "any", "all", "not", "textureSize", "texture", "textureProj", "textureLod",
      "textureOffset", "texelFetch", "texelFetchOffset", "textureProjOffset", "textureLodOffset", "textureProjLod",
      "textureProjLodOffset", "textureGrad", "textureGradOffset", "textureProjGrad", "textureProjGradOffset", "dFdx", "dFdy",
      "fwidth"};
  return names.count(f) > 0;
}

struct ParseStop {};

// An expression's tokens [first, last], its type, and whether it is made of int literals, + - *
// and parentheses only (then its literals can be rewritten as float literals with the same value).
struct Ex {
  size_t first = 0, last = 0;
  Ty t;
  bool literal_arith = false;
  bool parens = false;  // ( … ): converted as float(…) without another pair
};

class Translator {
 public:
  explicit Translator(std::vector<Tok> toks) : toks_(std::move(toks)), before_(toks_.size()), after_(toks_.size()), replace_(toks_.size()) {
    scopes_.emplace_back();
  }

  void declare(const std::string& name, Ty t) { scopes_.back()[name] = std::move(t); }

  void run() {
    try {
      while (peek().kind != Tok::end) external_declaration();
    } catch (const ParseStop&) {
      parsed_ = false;
    }
  }

  GlslEsTranslation result() const {
    GlslEsTranslation r;
    r.conversions = conversions_;
    r.parsed = parsed_;
    for (size_t i = 0; i < toks_.size(); ++i) {
      r.text += toks_[i].pre;
      r.text += before_[i];
      if (!replace_[i].empty()) r.text += replace_[i];
      else if (toks_[i].kind == Tok::ident && renamed_.count(toks_[i].text)) r.text += "facet_" + toks_[i].text;
      else if (toks_[i].kind == Tok::float_lit && toks_[i].text.size() > 2 &&
               (toks_[i].text.back() == 'f' || toks_[i].text.back() == 'F') &&
               (toks_[i].text[toks_[i].text.size() - 2] == 'l' || toks_[i].text[toks_[i].text.size() - 2] == 'L'))
        r.text += toks_[i].text.substr(0, toks_[i].text.size() - 2);  // 1.0lf: ES has no doubles
      else r.text += toks_[i].text;
      r.text += after_[i];
    }
    return r;
  }

 private:
  // Nesting deeper than kMaxDepth (parentheses, unary operators, blocks) stops the parse: the
  // recursion's stack stays bounded on any input; real shaders nest a few levels.
  static constexpr int kMaxDepth = 200;
  struct Deeper {
    explicit Deeper(int* d) : d_(d) {
      if (++*d_ > kMaxDepth) {
        --*d_;
        throw ParseStop{};
      }
    }
    ~Deeper() { --*d_; }
    int* d_;
  };

  // --- token access ---
  const Tok& peek(size_t k = 0) const { return toks_[std::min(pos_ + k, toks_.size() - 1)]; }
  bool is(const char* text, size_t k = 0) const { return peek(k).kind == Tok::punct && peek(k).text == text; }
  bool is_word(const char* text, size_t k = 0) const { return peek(k).kind == Tok::ident && peek(k).text == text; }
  size_t take() {
    if (peek().kind == Tok::end) throw ParseStop{};
    return pos_++;
  }
  void expect(const char* text) {
    if (!is(text)) throw ParseStop{};
    ++pos_;
  }
  std::string take_ident() {
    if (peek().kind != Tok::ident) throw ParseStop{};
    return toks_[pos_++].text;
  }

  // --- symbols ---
  Ty lookup(const std::string& name) const {
    for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it)
      if (auto f = it->find(name); f != it->end()) return f->second;
    return {};
  }
  bool is_type_name(size_t k = 0) const {
    const Tok& t = peek(k);
    if (t.kind != Tok::ident) return false;
    return builtin_type(t.text).base != Ty::unknown || structs_.count(t.text) || t.text.rfind("sampler", 0) == 0;
  }
  Ty type_of_name(const std::string& s) const {
    Ty t = builtin_type(s);
    if (t.base == Ty::unknown && structs_.count(s)) t.base = Ty::struct_, t.name = s;
    return t;
  }
  void skip_qualifiers() {
    for (;;) {
      if (peek().kind == Tok::ident && qualifiers().count(peek().text)) {
        ++pos_;
      } else if (is_word("layout") && is("(", 1)) {
        ++pos_;
        skip_balanced();
      } else {
        return;
      }
    }
  }
  void skip_balanced() {  // at "(": to after its ")"
    int depth = 0;
    do {
      if (is("(")) ++depth;
      else if (is(")")) --depth;
      take();
    } while (depth > 0);
  }
  // [N] after a type or a name; its size expression is parsed for its own conversions (none).
  bool array_suffix() {
    bool any = false;
    while (is("[")) {
      ++pos_;
      if (!is("]")) expression();
      expect("]");
      any = true;
    }
    return any;
  }

  // --- conversions ---
  void to_float(const Ex& e) {
    if (!e.t.numeric_int()) return;
    ++conversions_;
    if (e.literal_arith) {
      for (size_t i = e.first; i <= e.last; ++i)
        if (toks_[i].kind == Tok::int_lit) replace_[i] = float_literal(toks_[i].text);
      return;
    }
    const std::string type = e.t.n == 1 ? std::string("float") : fmt::format("vec{}", e.t.n);
    if (e.parens) {
      before_[e.first] = type + before_[e.first];
      return;
    }
    before_[e.first] = type + "(" + before_[e.first];
    after_[e.last] += ")";
  }
  // `e` where a value of type `target` is expected (an initialiser, an assignment, an argument).
  void convert(const Ex& e, const Ty& target) {
    if (target.is_float() && e.t.numeric_int()) {
      to_float(e);
    } else if (target.base == Ty::uint_ && !target.array && e.t.base == Ty::int_ && e.first == e.last && toks_[e.first].kind == Tok::int_lit) {
      ++conversions_;
      replace_[e.first] = toks_[e.first].text + "u";
    }
  }
  // The operands of an arithmetic or relational operator, or of ?:'s branches.
  void balance(const Ex& a, const Ex& b) {
    if (a.t.is_float() && b.t.numeric_int()) to_float(b);
    else if (b.t.is_float() && a.t.numeric_int()) to_float(a);
  }

  // --- declarations ---
  void external_declaration() {
    if (is(";")) {
      ++pos_;
      return;
    }
    if (is_word("precision")) {
      while (!is(";")) take();
      ++pos_;
      return;
    }
    skip_qualifiers();
    if (is_word("struct")) {
      struct_definition();
      if (peek().kind == Tok::ident) declarators(Ty{Ty::struct_, 1, 0, false, last_struct_});
      expect(";");
      return;
    }
    if (!is_type_name()) {
      if (peek().kind == Tok::ident && peek(1).kind == Tok::ident) {  // an unknown type: declare it unknown
        ++pos_;
      } else {
        throw ParseStop{};
      }
    } else {
      ++pos_;
    }
    Ty type = type_of_name(toks_[pos_ - 1].text);
    if (array_suffix()) type.array = true;
    if (peek().kind == Tok::ident && is("(", 1)) {
      function(type);
      return;
    }
    declarators(type);
    expect(";");
  }

  void struct_definition() {
    ++pos_;  // struct
    const std::string name = take_ident();
    expect("{");
    std::vector<std::pair<std::string, Ty>> fields;
    while (!is("}")) {
      skip_qualifiers();
      if (peek().kind != Tok::ident) throw ParseStop{};
      Ty t = type_of_name(toks_[pos_++].text);
      do {
        const std::string field = take_ident();
        Ty ft = t;
        if (array_suffix()) ft.array = true;
        fields.emplace_back(field, ft);
      } while (is(",") && ++pos_);
      expect(";");
    }
    expect("}");
    structs_[name] = std::move(fields);
    last_struct_ = name;
  }

  void function(const Ty& ret) {
    const std::string name = take_ident();
    expect("(");
    Func f;
    f.ret = ret;
    std::vector<std::pair<std::string, Ty>> named;
    if (is_word("void") && is(")", 1)) ++pos_;
    while (!is(")")) {
      skip_qualifiers();
      if (peek().kind != Tok::ident) throw ParseStop{};
      Ty t = type_of_name(toks_[pos_++].text);
      if (array_suffix()) t.array = true;
      if (peek().kind == Tok::ident) {
        const std::string pname = take_ident();
        if (array_suffix()) t.array = true;
        named.emplace_back(pname, t);
      }
      f.params.push_back(t);
      if (is(",")) ++pos_;
      else if (!is(")")) throw ParseStop{};
    }
    expect(")");
    if (es_builtin_function(name)) renamed_.insert(name);
    bool known = false;
    for (auto [it, end] = funcs_.equal_range(name); it != end; ++it) {
      const std::vector<Ty>& p = it->second.params;
      known |= p.size() == f.params.size() &&
               std::equal(p.begin(), p.end(), f.params.begin(), [](const Ty& a, const Ty& b) { return a.base == b.base && a.n == b.n && a.cols == b.cols; });
    }
    if (!known) funcs_.emplace(name, f);
    if (is(";")) {
      ++pos_;
      return;
    }
    scopes_.emplace_back();
    for (auto& [pname, t] : named) declare(pname, t);
    const Ty outer = ret_;
    ret_ = ret;
    compound();
    ret_ = outer;
    scopes_.pop_back();
  }

  // name [N] [= init] {, name [N] [= init]} — the caller takes the ';'.
  void declarators(const Ty& type) {
    for (;;) {
      const std::string name = take_ident();
      Ty t = type;
      if (array_suffix()) t.array = true;
      if (is("=")) {
        ++pos_;
        const Ex init = assignment();
        convert(init, t);
      }
      declare(name, t);
      if (!is(",")) return;
      ++pos_;
    }
  }

  // --- statements ---
  void compound() {
    expect("{");
    scopes_.emplace_back();
    while (!is("}")) statement();
    ++pos_;
    scopes_.pop_back();
  }

  bool at_declaration() const {
    size_t k = 0;
    while (peek(k).kind == Tok::ident && qualifiers().count(peek(k).text)) ++k;
    if (!is_type_name(k)) return false;
    ++k;
    if (is("[", k)) {  // float[3] a
      while (is("[", k)) {
        while (!is("]", k) && peek(k).kind != Tok::end) ++k;
        ++k;
      }
    }
    return peek(k).kind == Tok::ident;
  }

  void statement() {
    const Deeper deeper(&depth_);
    if (is("{")) {
      compound();
    } else if (is(";")) {
      ++pos_;
    } else if (is_word("if")) {
      ++pos_;
      expect("(");
      expression();
      expect(")");
      scoped_statement();
      if (is_word("else")) {
        ++pos_;
        scoped_statement();
      }
    } else if (is_word("for")) {
      ++pos_;
      expect("(");
      scopes_.emplace_back();
      if (at_declaration()) declaration_statement();
      else simple_statement();
      if (!is(";")) expression();
      expect(";");
      if (!is(")")) expression();
      expect(")");
      scoped_statement();
      scopes_.pop_back();
    } else if (is_word("while")) {
      ++pos_;
      expect("(");
      expression();
      expect(")");
      scoped_statement();
    } else if (is_word("do")) {
      ++pos_;
      scoped_statement();
      if (!is_word("while")) throw ParseStop{};
      ++pos_;
      expect("(");
      expression();
      expect(")");
      expect(";");
    } else if (is_word("switch")) {
      ++pos_;
      expect("(");
      expression();
      expect(")");
      compound();
    } else if (is_word("case")) {
      ++pos_;
      expression();
      expect(":");
    } else if (is_word("default") && is(":", 1)) {
      pos_ += 2;
    } else if (is_word("return")) {
      ++pos_;
      if (!is(";")) convert(expression(), ret_);
      expect(";");
    } else if (is_word("break") || is_word("continue") || is_word("discard")) {
      ++pos_;
      expect(";");
    } else if (is_word("struct")) {
      struct_definition();
      if (peek().kind == Tok::ident) declarators(Ty{Ty::struct_, 1, 0, false, last_struct_});
      expect(";");
    } else if (at_declaration()) {
      declaration_statement();
    } else {
      simple_statement();
    }
  }
  void scoped_statement() {
    scopes_.emplace_back();
    statement();
    scopes_.pop_back();
  }
  void declaration_statement() {
    skip_qualifiers();
    Ty t = type_of_name(toks_[take()].text);
    if (array_suffix()) t.array = true;
    declarators(t);
    expect(";");
  }
  void simple_statement() {
    if (!is(";")) expression();
    expect(";");
  }

  // --- expressions ---
  Ex expression() {
    Ex e = assignment();
    while (is(",")) {
      ++pos_;
      Ex r = assignment();
      e = {e.first, r.last, r.t, false};
    }
    return e;
  }

  Ex assignment() {
    const Deeper deeper(&depth_);
    Ex lhs = conditional();
    static const std::set<std::string> ops = {"=", "+=", "-=", "*=", "/=", "%=", "<<=", ">>=", "&=", "|=", "^="};
    if (peek().kind == Tok::punct && ops.count(peek().text)) {
      const std::string op = toks_[pos_++].text;
      Ex rhs = assignment();
      if (op == "=" || op == "+=" || op == "-=" || op == "*=" || op == "/=") {
        if (lhs.t.is_float() && rhs.t.numeric_int()) to_float(rhs);
        else convert(rhs, lhs.t);
      }
      return {lhs.first, rhs.last, lhs.t, false};
    }
    return lhs;
  }

  Ex conditional() {
    Ex c = binary(0);
    if (!is("?")) return c;
    ++pos_;
    Ex a = expression();
    expect(":");
    Ex b = assignment();
    balance(a, b);
    Ty t = a.t.is_float() || a.t.base == Ty::unknown ? a.t : b.t.is_float() ? b.t : a.t;
    return {c.first, b.last, t, false};
  }

  static int precedence(const Tok& t) {
    if (t.kind != Tok::punct) return -1;
    static const std::unordered_map<std::string, int> p = {
        {"||", 1}, {"^^", 2}, {"&&", 3}, {"|", 4}, {"^", 5}, {"&", 6}, {"==", 7}, {"!=", 7}, {"<", 8}, {">", 8},
        {"<=", 8}, {">=", 8}, {"<<", 9}, {">>", 9}, {"+", 10}, {"-", 10}, {"*", 11}, {"/", 11}, {"%", 11}};
    const auto it = p.find(t.text);
    return it == p.end() ? -1 : it->second;
  }

  static Ty arithmetic_result(const Ty& a, const Ty& b) {
    if (a.base == Ty::unknown || b.base == Ty::unknown) return {};
    Ty t = (a.n > 1 || a.cols > 0) ? a : b;
    if (a.cols > 0 && b.cols == 0 && b.n > 1) t = scalar(Ty::float_, a.n);  // matrix * vector
    if (b.cols > 0 && a.cols == 0 && a.n > 1) t = scalar(Ty::float_, b.cols);  // vector * matrix
    if (a.is_float() || b.is_float()) t.base = Ty::float_;
    t.array = false;
    return t;
  }

  Ex binary(int min_prec) {
    Ex lhs = unary();
    for (;;) {
      const int p = precedence(peek());
      if (p < 0 || p < min_prec) return lhs;
      const std::string op = toks_[pos_++].text;
      Ex rhs = binary(p + 1);
      Ex e{lhs.first, rhs.last, {}, false};
      if (op == "+" || op == "-" || op == "*" || op == "/") {
        e.literal_arith = lhs.literal_arith && rhs.literal_arith && op != "/";
        if (!e.literal_arith) balance(lhs, rhs);
        e.t = arithmetic_result(lhs.t, rhs.t);
      } else if (op == "<" || op == ">" || op == "<=" || op == ">=" || op == "==" || op == "!=") {
        balance(lhs, rhs);
        e.t = scalar(Ty::boolean);
      } else if (op == "&&" || op == "||" || op == "^^") {
        e.t = scalar(Ty::boolean);
      } else {  // % << >> & | ^: integers
        e.t = lhs.t;
      }
      lhs = e;
    }
  }

  Ex unary() {
    const Deeper deeper(&depth_);
    if (is("-") || is("+") || is("~") || is("!") || is("++") || is("--")) {
      const size_t at = pos_++;
      const std::string op = toks_[at].text;
      Ex e = unary();
      e.first = at, e.parens = false;
      if (op == "!") e.t = scalar(Ty::boolean), e.literal_arith = false;
      else if (op != "-" && op != "+") e.literal_arith = false;
      return e;
    }
    return postfix();
  }

  std::vector<Ex> arguments() {  // at "(": to after ")"
    expect("(");
    std::vector<Ex> args;
    if (is_word("void") && is(")", 1)) ++pos_;
    while (!is(")")) {
      args.push_back(assignment());
      if (is(",")) ++pos_;
      else if (!is(")")) throw ParseStop{};
    }
    ++pos_;
    return args;
  }

  Ty call(const std::string& name, const std::vector<Ex>& args) {
    // A user function: the overload with this many parameters whose types the arguments meet
    // (exactly, or through int → float); its int → float arguments are converted.
    const Func* best = nullptr;
    int best_score = -1;
    for (auto [it, end] = funcs_.equal_range(name); it != end; ++it) {
      const Func& f = it->second;
      if (f.params.size() != args.size()) continue;
      int score = 0;
      bool ok = true;
      for (size_t i = 0; i < args.size(); ++i) {
        const Ty &p = f.params[i], &a = args[i].t;
        if (a.base == Ty::unknown || p.base == Ty::unknown) continue;
        if (p.base == a.base && p.n == a.n && p.cols == a.cols) score += 2;
        else if (p.is_float() && a.numeric_int() && p.n == a.n) score += 1;
        else ok = false;
      }
      if (ok && score > best_score) best = &f, best_score = score;
    }
    if (best) {
      for (size_t i = 0; i < args.size(); ++i) convert(args[i], best->params[i]);
      return best->ret;
    }
    const Builtin kind = builtin_kind(name);
    int n = 1;
    bool any_unknown = false, any_float = false;
    for (const Ex& a : args) {
      n = std::max(n, a.t.n);
      any_unknown |= a.t.base == Ty::unknown;
      any_float |= a.t.is_float();
    }
    switch (kind) {
      case Builtin::float_generic:
      case Builtin::float_scalar:
      case Builtin::cross:
      case Builtin::bool_result:
        for (const Ex& a : args) to_float(a);
        if (kind == Builtin::float_scalar) return scalar(Ty::float_);
        if (kind == Builtin::cross) return scalar(Ty::float_, 3);
        if (kind == Builtin::bool_result) return scalar(Ty::boolean, n);
        if ((name == "refract" || name == "reflect" || name == "faceforward") && !args.empty()) return scalar(Ty::float_, args[0].t.n);
        return any_unknown ? Ty{} : scalar(Ty::float_, n);
      case Builtin::mixed:
        if (any_float)
          for (const Ex& a : args) to_float(a);
        if (any_unknown || args.empty()) return {};
        return scalar(any_float ? Ty::float_ : args[0].t.base, n);
      case Builtin::same:
        return args.empty() ? Ty{} : args[0].t;
      case Builtin::none:
        break;
    }
    return {};
  }

  Ex postfix() {
    Ex e = primary();
    for (;; e.parens = false) {
      if (is("[")) {
        ++pos_;
        expression();
        e.last = take();  // ]
        if (toks_[e.last].text != "]") throw ParseStop{};
        Ty t = e.t;
        if (t.array) t.array = false;
        else if (t.cols > 0) t.cols = 0;
        else if (t.n > 1) t.n = 1;
        else t = {};
        e.t = t, e.literal_arith = false;
      } else if (is(".")) {
        ++pos_;
        const std::string member = take_ident();
        e.last = pos_ - 1;
        e.literal_arith = false;
        if (is("(")) {  // a.length()
          arguments();
          e.last = pos_ - 1;
          e.t = scalar(Ty::int_);
        } else if (e.t.base == Ty::struct_) {
          Ty ft;
          for (const auto& [field, t] : structs_[e.t.name])
            if (field == member) ft = t;
          e.t = ft;
        } else if (e.t.base != Ty::unknown && !e.t.array && e.t.cols == 0 && member.size() <= 4) {
          e.t.n = int(member.size());
        } else {
          e.t = {};
        }
      } else if (is("++") || is("--")) {
        e.last = pos_++;
        e.literal_arith = false;
      } else {
        return e;
      }
    }
  }

  Ex primary() {
    const size_t at = pos_;
    const Tok& t = peek();
    if (t.kind == Tok::int_lit) {
      ++pos_;
      const bool u = t.text.back() == 'u' || t.text.back() == 'U';
      return {at, at, scalar(u ? Ty::uint_ : Ty::int_), !u};
    }
    if (t.kind == Tok::float_lit) {
      ++pos_;
      return {at, at, scalar(Ty::float_), false};
    }
    if (is("(")) {
      ++pos_;
      Ex e = expression();
      expect(")");
      return {at, pos_ - 1, e.t, e.literal_arith, true};
    }
    if (t.kind != Tok::ident) throw ParseStop{};
    if (t.text == "true" || t.text == "false") {
      ++pos_;
      return {at, at, scalar(Ty::boolean), false};
    }
    if (is_type_name()) {  // a constructor: T(...), T[N](...)
      Ty type = type_of_name(toks_[pos_++].text);
      const bool array = array_suffix();
      const std::vector<Ex> args = arguments();
      if (array) {
        for (const Ex& a : args) convert(a, type);
        type.array = true;
      } else if (type.base == Ty::struct_) {
        const auto& fields = structs_[type.name];
        for (size_t i = 0; i < args.size() && i < fields.size(); ++i) convert(args[i], fields[i].second);
      }
      return {at, pos_ - 1, type, false};
    }
    const std::string name = toks_[pos_++].text;
    if (is("(")) {
      const std::vector<Ex> args = arguments();
      return {at, pos_ - 1, call(name, args), false};
    }
    return {at, at, lookup(name), false};
  }

  std::vector<Tok> toks_;
  std::vector<std::string> before_, after_, replace_;
  size_t pos_ = 0;
  std::vector<std::unordered_map<std::string, Ty>> scopes_;
  std::multimap<std::string, Func> funcs_;
  std::map<std::string, std::vector<std::pair<std::string, Ty>>> structs_;
  std::string last_struct_;
  Ty ret_;
  std::set<std::string> renamed_;  // the file's functions named as ES built-ins
  int depth_ = 0;
  int conversions_ = 0;
  bool parsed_ = true;
};

}  // namespace

GlslEsTranslation glsl_es_from_desktop(std::string_view source, const GlslGlobals& globals) {
  Defines defines;
  std::vector<Tok> toks = tokenize(source, &defines);
  Translator t(std::move(toks));
  for (const auto& [type, name] : globals) t.declare(name, builtin_type(type));
  for (const auto& [name, value] : defines) {
    std::vector<Tok> v = tokenize(value);
    if (v.size() == 3 && v[0].text == "-") v.erase(v.begin());
    Ty ty;
    if (v.size() == 2 && v[0].kind == Tok::int_lit) ty = scalar(v[0].text.back() == 'u' || v[0].text.back() == 'U' ? Ty::uint_ : Ty::int_);
    else if (v.size() == 2 && v[0].kind == Tok::float_lit) ty = scalar(Ty::float_);
    t.declare(name, ty);
  }
  t.run();
  return t.result();
}

}  // namespace facet
