// facet/analysis/brdf_batch.cpp — see brdf_batch.h.
#include "facet/analysis/brdf_batch.h"

#include "facet/bsdf/transmissive.h"
#include "facet/scene/material_spec.h"

#include "facet/bsdf/bsdf.h"

#include <charconv>
#include <memory>
#include <cmath>
#include <istream>
#include <optional>
#include <ostream>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "facet/error.h"
#include "facet/math/from_chars.h"

namespace facet {

namespace {

// What a column means: a material parameter, or one of the direction/uniform components.
enum class Field { param, extra, openpbr, wo_x, wo_y, wo_z, wi_x, wi_y, wi_z, u1, u2, u3 };

// A material column: a Disney parameter, or one of material_spec.h's extra fields (transmission,
// glTF's sheen layer).
bool is_material_field(Field f) { return f == Field::param || f == Field::extra || f == Field::openpbr; }

struct Column {
  std::string name;
  Field field;
  MaterialParam param = MaterialParam::metallic;
  std::string openpbr;  // Field::openpbr: the parameter, and the channel of a colour
  int channel = 0;
};

constexpr std::pair<std::string_view, Field> kDirectionColumns[] = {
    {"wo_x", Field::wo_x}, {"wo_y", Field::wo_y}, {"wo_z", Field::wo_z}, {"wi_x", Field::wi_x},
    {"wi_y", Field::wi_y}, {"wi_z", Field::wi_z}, {"u1", Field::u1},     {"u2", Field::u2},
    {"u3", Field::u3},
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

bool is_blank(std::string_view line) { return trim(line).empty(); }

bool same_openpbr(const OpenPbrMaterial& a, const OpenPbrMaterial& b) {
  for (const OpenPbrParam& p : openpbr_params())
    for (int c = 0; c < (p.kind == OpenPbrKind::color ? 3 : 1); ++c)
      if (get_openpbr_param(a, p.name, c) != get_openpbr_param(b, p.name, c)) return false;
  return true;
}

class Reader {
 public:
  Reader(BrdfQuery q, const std::string& source, bool openpbr) : query_(q), source_(source), openpbr_(openpbr) {}

  [[noreturn]] void fail(int64_t line, size_t column, const std::string& what) const {
    throw InputError(fmt::format("{}:{}:{}: {}", source_, line, column + 1, what));
  }

  // The first material column, for refusing them with a measured BRDF.
  const Column* material_column(size_t* index) const {
    for (size_t i = 0; i < columns_.size(); ++i)
      if (is_material_field(columns_[i].field)) {
        *index = i;
        return &columns_[i];
      }
    return nullptr;
  }

  void read_header(std::string_view line, int64_t line_no) {
    const auto names = split(line);
    for (size_t i = 0; i < names.size(); ++i) {
      const std::string name(names[i]);
      if (name.empty()) fail(line_no, i, "empty column name in the header");
      for (const Column& c : columns_)
        if (c.name == name) fail(line_no, i, fmt::format("column '{}' appears twice", name));
      if (openpbr_) {  // OpenPBR's names; a colour's channels are NAME_r, NAME_g, NAME_b
        const OpenPbrParam* p = find_openpbr_param(name);
        int channel = 0;
        if (!p && name.size() > 2 && name[name.size() - 2] == '_') {
          const char c = name.back();
          const OpenPbrParam* q = find_openpbr_param(std::string_view(name).substr(0, name.size() - 2));
          if (q && q->kind == OpenPbrKind::color && (c == 'r' || c == 'g' || c == 'b')) p = q, channel = c == 'r' ? 0 : c == 'g' ? 1 : 2;
        }
        if (p && p->kind == OpenPbrKind::color && name == p->name)
          fail(line_no, i, fmt::format("column '{}' is a colour: give {}_r, {}_g, {}_b", name, name, name, name));
        if (p) {
          columns_.push_back({name, Field::openpbr, MaterialParam::metallic, std::string(p->name), channel});
          continue;
        }
        if (param_from_name(name))
          fail(line_no, i, fmt::format("column '{}' is a Disney parameter; --model openpbr takes OpenPBR Surface's names "
                                       "(base_color_r, specular_roughness, coat_weight, ...)", name));
      } else if (const auto p = param_from_name(name)) {
        columns_.push_back({name, Field::param, *p, {}, 0});
        continue;
      }
      std::optional<Field> field;
      for (const auto& [n, f] : kDirectionColumns)
        if (n == name) field = f;
      if (!openpbr_)
        for (std::string_view n : extra_material_fields())
          if (n == name) field = Field::extra;
      if (!field || !allowed(*field))
        fail(line_no, i, fmt::format("unknown column '{}' for 'brdf {}' (expected: {})", name,
                                     query_name(), expected_columns()));
      columns_.push_back({name, *field, MaterialParam::metallic, {}, 0});
    }
    for (const auto& [n, f] : kDirectionColumns) {
      if (!allowed(f)) continue;
      bool found = false;
      for (const Column& c : columns_) found = found || c.field == f;
      if (!found) fail(line_no, 0, fmt::format("missing column '{}' for 'brdf {}'", n, query_name()));
    }
  }

  struct Row {
    DisneyMaterial material;
    OpenPbrMaterial openpbr;
    Vec3 wo, wi;
    Vec3 u;
  };

  Row read_row(std::string_view line, int64_t line_no) const {
    const auto fields = split(line);
    if (fields.size() != columns_.size())
      fail(line_no, std::min(fields.size(), columns_.size()),
           fmt::format("row has {} fields, the header has {}", fields.size(), columns_.size()));
    Row row;
    for (size_t i = 0; i < fields.size(); ++i) {
      const double v = parse_number(fields[i], line_no, i);
      const Column& c = columns_[i];
      const auto f = static_cast<float>(v);
      switch (c.field) {
        case Field::param:
          if (v < 0.0 || v > 1.0) fail(line_no, i, fmt::format("{} = {} is out of range [0, 1]", c.name, fields[i]));
          set_param(row.material, c.param, f);
          break;
        case Field::wo_x: row.wo.x = f; break;
        case Field::wo_y: row.wo.y = f; break;
        case Field::wo_z: row.wo.z = f; break;
        case Field::wi_x: row.wi.x = f; break;
        case Field::wi_y: row.wi.y = f; break;
        case Field::wi_z: row.wi.z = f; break;
        case Field::extra:
          if (const std::string e = set_extra_material_field(row.material, c.name, v); !e.empty()) fail(line_no, i, e);
          break;
        case Field::openpbr:
          if (const std::string e = set_openpbr_param(row.openpbr, c.openpbr, f, c.channel); !e.empty()) fail(line_no, i, e);
          break;
        case Field::u1: case Field::u2: case Field::u3: {
          if (v < 0.0 || v >= 1.0) fail(line_no, i, fmt::format("{} = {} is out of range [0, 1)", c.name, fields[i]));
          (c.field == Field::u1 ? row.u.x : c.field == Field::u2 ? row.u.y : row.u.z) = f;
          break;
        }
      }
    }
    row.wo = unit_direction(row.wo, "wo", line_no);
    if (query_ == BrdfQuery::eval || query_ == BrdfQuery::pdf) row.wi = unit_direction(row.wi, "wi", line_no);
    return row;
  }

 private:
  bool allowed(Field f) const {
    if (is_material_field(f)) return true;
    const bool is_wi = f == Field::wi_x || f == Field::wi_y || f == Field::wi_z;
    const bool is_u = f == Field::u1 || f == Field::u2 || f == Field::u3;
    if (query_ == BrdfQuery::sample) return !is_wi;
    if (query_ == BrdfQuery::albedo) return !is_wi && !is_u;
    return !is_u;
  }

  std::string_view query_name() const {
    switch (query_) {
      case BrdfQuery::eval: return "eval";
      case BrdfQuery::pdf: return "pdf";
      case BrdfQuery::sample: return "sample";
      case BrdfQuery::albedo: return "albedo";
    }
    return "";
  }

  std::string expected_columns() const {
    switch (query_) {
      case BrdfQuery::sample: return "material columns, wo_x, wo_y, wo_z, u1, u2, u3";
      case BrdfQuery::albedo: return "material columns, wo_x, wo_y, wo_z";
      default: return "material columns, wo_x, wo_y, wo_z, wi_x, wi_y, wi_z";
    }
  }

  double parse_number(std::string_view text, int64_t line_no, size_t col) const {
    if (text.empty()) fail(line_no, col, fmt::format("empty value in column '{}'", columns_[col].name));
    double v = 0;
    const char* begin = text.data();
    if (*begin == '+') ++begin;  // from_chars does not accept a leading '+'
    const auto [ptr, ec] = from_chars_double(begin, text.data() + text.size(), v);
    if (ec == std::errc::result_out_of_range)
      fail(line_no, col, fmt::format("'{}' in column '{}' is out of the range of a number", text, columns_[col].name));
    if (ec != std::errc() || ptr != text.data() + text.size())
      fail(line_no, col, fmt::format("'{}' in column '{}' is not a number", text, columns_[col].name));
    if (!std::isfinite(v))
      fail(line_no, col, fmt::format("'{}' in column '{}' is not a finite number", text, columns_[col].name));
    return v;
  }

  Vec3 unit_direction(Vec3 w, const char* name, int64_t line_no) const {
    if (const auto unit = contract_direction(w)) return *unit;
    size_t col = 0;
    for (size_t i = 0; i < columns_.size(); ++i)
      if (columns_[i].name.rfind(name, 0) == 0) { col = i; break; }
    fail(line_no, col, fmt::format("{} = ({}, {}, {}) is not a unit vector (length {})", name, w.x, w.y, w.z, length(w)));
  }

  BrdfQuery query_;
  std::string source_;
  bool openpbr_ = false;
  std::vector<Column> columns_;
};

}  // namespace

BrdfSample contract_sample(const AnyBrdf& brdf, Vec3 wo, Vec3 u) {
  BrdfSample s = brdf.sample(wo, {u.x, u.y}, u.z);
  if (!s.valid()) s = BrdfSample{{0, 0, 0}, {}, 0, {}, Lobe::none};
  return s;
}

uint64_t albedo_row_seed(uint64_t seed, int64_t row) {
  // SplitMix64's finaliser of (seed, row): neighbouring rows get unrelated streams.
  uint64_t z = seed * 0x9e3779b97f4a7c15ULL + uint64_t(row) + 1;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

AlbedoEstimate contract_albedo(const AnyBrdf& brdf, Vec3 wo, const AlbedoBatch& settings, int64_t row) {
  return directional_albedo(functions_of(brdf), wo, settings.samples, albedo_row_seed(settings.seed, row), settings.cancel);
}

int64_t run_brdf_batch(BrdfQuery query, const BrdfOptions& options, std::istream& in,
                       const std::string& source_name, std::ostream& out, const AnyBrdf* measured,
                       const AlbedoBatch& albedo, const FileBrdf* file, bool openpbr) {
  Reader reader(query, source_name, openpbr);
  // OpenPBR rows: the BRDF of the previous row is reused while the material stays the same (its
  // construction integrates the albedo curves; openpbr.h).
  std::optional<OpenPbrMaterial> last_openpbr;
  std::shared_ptr<const OpenPbrBrdf> openpbr_brdf;
  // A .brdf file's eval and sample rows are evaluated by its GLSL in one batch at the end.
  std::vector<Vec3> batch_wo, batch_wi;
  std::vector<BrdfSample> batch_samples;
  std::string line;
  int64_t line_no = 0, rows = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    // A UTF-8 byte-order mark (as spreadsheet programs write) before the header is not a column.
    if (line_no == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    if (is_blank(line)) continue;
    if (!have_header) {
      reader.read_header(line, line_no);
      size_t col = 0;
      if (measured && reader.material_column(&col))
        reader.fail(line_no, col, fmt::format("column '{}': material columns do not apply to a measured BRDF (--measured)",
                                               reader.material_column(&col)->name));
      if (file && reader.material_column(&col))
        reader.fail(line_no, col, fmt::format("column '{}': material columns do not apply to a .brdf file (its parameters: --param)",
                                               reader.material_column(&col)->name));
      have_header = true;
      switch (query) {
        case BrdfQuery::eval: out << "f_r,f_g,f_b\n"; break;
        case BrdfQuery::pdf: out << "pdf\n"; break;
        case BrdfQuery::sample: out << "wi_x,wi_y,wi_z,pdf,w_r,w_g,w_b\n"; break;
        case BrdfQuery::albedo: out << "albedo_r,albedo_g,albedo_b,se_r,se_g,se_b\n"; break;
      }
      continue;
    }
    const Reader::Row row = reader.read_row(line, line_no);
    // A transmissive row (specTrans, or a thin sheet's diffTrans) is the BSDF: wi below the
    // surface is transmission, as the renderer sees it.
    const bool transmissive = !openpbr && !file && !measured && is_transmissive(row.material);
    if (transmissive && options.model == Model::disney2012)
      reader.fail(line_no, 0, "specTrans/diffTrans need model principled (disney2012 has no transmission)");
    if (openpbr) {
      if (const std::string e = validate_openpbr(row.openpbr); !e.empty()) reader.fail(line_no, 0, e);
      if (!last_openpbr || !same_openpbr(*last_openpbr, row.openpbr)) {
        openpbr_brdf = std::make_shared<const OpenPbrBrdf>(row.openpbr);
        last_openpbr = row.openpbr;
      }
    }
    const AnyBrdf brdf = openpbr    ? AnyBrdf(openpbr_brdf.get())
                         : file     ? AnyBrdf(file)
                         : measured ? *measured
                         : transmissive ? AnyBrdf(std::make_shared<const TransmissiveBsdf>(row.material, options))
                                        : AnyBrdf(DisneyBrdf(row.material, options));
    if (file && (query == BrdfQuery::eval || query == BrdfQuery::sample)) {
      batch_wo.push_back(row.wo);
      if (query == BrdfQuery::eval) {
        batch_wi.push_back(row.wi);
      } else {
        batch_samples.push_back(contract_sample(brdf, row.wo, row.u));
        batch_wi.push_back(batch_samples.back().valid() ? batch_samples.back().wi : Vec3{0, 0, 1});
      }
      ++rows;
      continue;
    }
    switch (query) {
      case BrdfQuery::eval: {
        const Rgb f = brdf.eval(row.wo, row.wi);
        fmt::print(out, "{:.9g},{:.9g},{:.9g}\n", f.r, f.g, f.b);
        break;
      }
      case BrdfQuery::pdf:
        fmt::print(out, "{:.9g}\n", brdf.pdf(row.wo, row.wi));
        break;
      case BrdfQuery::albedo: {
        const AlbedoEstimate e = contract_albedo(brdf, row.wo, albedo, rows);
        fmt::print(out, "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", e.mean.r, e.mean.g, e.mean.b, e.std_error.r,
                   e.std_error.g, e.std_error.b);
        break;
      }
      case BrdfQuery::sample: {
        const BrdfSample s = contract_sample(brdf, row.wo, row.u);
        fmt::print(out, "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", s.wi.x, s.wi.y, s.wi.z,
                   s.pdf, s.weight.r, s.weight.g, s.weight.b);
        break;
      }
    }
    ++rows;
  }
  if (in.bad()) throw InputError(fmt::format("{}: read error", source_name));
  if (!have_header) throw InputError(fmt::format("{}:1:1: empty input: expected a header row", source_name));
  if (!batch_wo.empty()) {
    std::vector<Rgb> f(batch_wo.size());
    file->eval_exact(batch_wo, batch_wi, f);
    for (size_t i = 0; i < f.size(); ++i) {
      if (query == BrdfQuery::eval) {
        fmt::print(out, "{:.9g},{:.9g},{:.9g}\n", f[i].r, f[i].g, f[i].b);
        continue;
      }
      const BrdfSample& s = batch_samples[i];
      const Rgb w = s.valid() ? f[i] * (std::abs(s.wi.z) / s.pdf) : Rgb();
      fmt::print(out, "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", s.wi.x, s.wi.y, s.wi.z, s.pdf, w.r, w.g, w.b);
    }
  }
  return rows;
}

}  // namespace facet
