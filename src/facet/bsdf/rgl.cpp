// facet/bsdf/rgl.cpp — see rgl.h.
#include "facet/bsdf/rgl.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "facet/error.h"
#include "facet/file.h"
#include "facet/math/numeric.h"
#include "facet/math/spectrum.h"

namespace facet {

// ---- PiecewiseBilinear2D --------------------------------------------------------------------

namespace {

// ∫₀ᵗ of the linear density a → b over a unit interval.
inline double linear_integral(double a, double b, double t) { return t * (a + 0.5 * (b - a) * t); }

// The t ∈ [0, 1] where ∫₀ᵗ (a + (b − a) t') dt' = s, for s in [0, (a + b)/2]: the root of the
// quadratic written without cancellation (2s / (a + √(a² + 2 (b − a) s))).
inline double solve_linear(double a, double b, double s) {
  const double d = a * a + 2.0 * (b - a) * s;
  const double den = a + std::sqrt(std::max(0.0, d));
  return den > 0 ? std::clamp(2.0 * s / den, 0.0, 1.0) : 0.0;
}

// The cell of `v` in [0, n − 1) and the fraction within it, for a coordinate in [0, 1].
inline int cell(double v, int n, double* t) {
  const double f = std::clamp(v, 0.0, 1.0) * double(n - 1);
  const int i = std::min(int(f), n - 2);
  *t = f - double(i);
  return i;
}

}  // namespace

PiecewiseBilinear2D::PiecewiseBilinear2D(std::vector<float> data, int nx, int ny, std::vector<std::vector<float>> param_nodes, bool normalise)
    : nx_(nx), ny_(ny), data_(std::move(data)), params_(std::move(param_nodes)) {
  size_t slices = 1;
  for (const auto& p : params_) slices *= p.size();
  const size_t n = size_t(nx_) * size_t(ny_);
  if (!normalise) return;
  const double dx = 1.0 / double(nx_ - 1), dy = 1.0 / double(ny_ - 1);
  marginal_cdf_.assign(slices * size_t(ny_), 0.0);
  conditional_cdf_.assign(slices * n, 0.0);
  std::vector<double> rows(static_cast<size_t>(ny_));
  for (size_t k = 0; k < slices; ++k) {
    float* d = &data_[k * n];
    // Row integrals of the bilinear density (trapezoids are exact on a linear piece) and the total.
    double total = 0;
    for (int y = 0; y < ny_; ++y) {
      double r = 0;
      for (int x = 0; x + 1 < nx_; ++x) r += 0.5 * (double(d[y * nx_ + x]) + d[y * nx_ + x + 1]) * dx;
      rows[size_t(y)] = r;
      if (y > 0) total += 0.5 * (rows[size_t(y - 1)] + r) * dy;
    }
    if (!(total > 0)) continue;  // a zero slice: density 0, CDFs 0
    for (size_t i = 0; i < n; ++i) d[i] = float(double(d[i]) / total);
    double m = 0;
    for (int y = 0; y < ny_; ++y) {
      double c = 0;
      for (int x = 0; x < nx_; ++x) {
        if (x > 0) c += 0.5 * (double(d[y * nx_ + x - 1]) + d[y * nx_ + x]) * dx;
        conditional_cdf_[k * n + size_t(y) * size_t(nx_) + size_t(x)] = c;
      }
      // The marginal from the rows as stored (after the float normalisation), so that the
      // marginal CDF and the row integrals the sampler reads agree exactly.
      if (y > 0) m += 0.5 * (conditional_cdf_[k * n + size_t(y - 1) * size_t(nx_) + size_t(nx_ - 1)] + c) * dy;
      marginal_cdf_[k * size_t(ny_) + size_t(y)] = m;
    }
  }
}

PiecewiseBilinear2D::Slices PiecewiseBilinear2D::slices(std::span<const float> params) const {
  Slices s;
  s.count = 1;
  s.index[0] = 0, s.weight[0] = 1;
  for (size_t d = 0; d < params_.size(); ++d) {
    const std::vector<float>& nodes = params_[d];
    const size_t size = nodes.size();
    size_t k = 0;
    float t = 0;
    if (size > 1) {
      const float v = std::clamp(d < params.size() ? params[d] : nodes[0], nodes.front(), nodes.back());
      k = size_t(std::upper_bound(nodes.begin(), nodes.end(), v) - nodes.begin());
      k = std::min(std::max<size_t>(k, 1), size - 1) - 1;
      t = (v - nodes[k]) / (nodes[k + 1] - nodes[k]);
    }
    const int before = s.count;
    for (int i = 0; i < before; ++i) {
      const size_t base = s.index[size_t(i)] * size;
      const float w = s.weight[size_t(i)];
      s.index[size_t(i)] = base + k, s.weight[size_t(i)] = w * (1 - t);
      if (t > 0) {
        s.index[size_t(s.count)] = base + k + 1, s.weight[size_t(s.count)] = w * t;
        ++s.count;
      }
    }
  }
  return s;
}

float PiecewiseBilinear2D::eval(Vec2 p, std::span<const float> params) const {
  double tx, ty;
  const int i = cell(p.x, nx_, &tx), j = cell(p.y, ny_, &ty);
  const Slices s = slices(params);
  double v = 0;
  for (int k = 0; k < s.count; ++k) {
    const size_t q = s.index[size_t(k)];
    const double a = node(q, i, j) + tx * (double(node(q, i + 1, j)) - node(q, i, j));
    const double b = node(q, i, j + 1) + tx * (double(node(q, i + 1, j + 1)) - node(q, i, j + 1));
    v += double(s.weight[size_t(k)]) * (a + ty * (b - a));
  }
  return float(v);
}

PiecewiseBilinear2D::Result PiecewiseBilinear2D::invert(Vec2 p, std::span<const float> params) const {
  double tx, ty;
  const int i = cell(p.x, nx_, &tx), j = cell(p.y, ny_, &ty);
  const double dx = 1.0 / double(nx_ - 1), dy = 1.0 / double(ny_ - 1);
  const size_t n = size_t(nx_) * size_t(ny_);
  const Slices s = slices(params);
  double M = 0, m = 0, C = 0;
  for (int k = 0; k < s.count; ++k) {
    const size_t q = s.index[size_t(k)];
    const double w = s.weight[size_t(k)];
    // The marginal density at the two row nodes is the rows' integrals: their CDF difference / dy
    // is the mean of the two, so read them from the conditional CDF's last column.
    const double r0 = conditional_cdf_[q * n + size_t(j) * size_t(nx_) + size_t(nx_ - 1)];
    const double r1 = conditional_cdf_[q * n + size_t(j + 1) * size_t(nx_) + size_t(nx_ - 1)];
    M += w * (marginal_cdf_[q * size_t(ny_) + size_t(j)] + linear_integral(r0, r1, ty) * dy);
    m += w * (r0 + ty * (r1 - r0));
    const auto partial = [&](int y) {  // ∫₀ˣ of row y
      return conditional_cdf_[q * n + size_t(y) * size_t(nx_) + size_t(i)] + linear_integral(node(q, i, y), node(q, i + 1, y), tx) * dx;
    };
    C += w * (partial(j) + ty * (partial(j + 1) - partial(j)));
  }
  Result r;
  r.p = {m > 0 ? float(std::clamp(C / m, 0.0, 1.0)) : 0.0f, float(std::clamp(M, 0.0, 1.0))};
  r.pdf = eval(p, params);
  return r;
}

PiecewiseBilinear2D::Result PiecewiseBilinear2D::sample(Vec2 u, std::span<const float> params) const {
  const double dx = 1.0 / double(nx_ - 1), dy = 1.0 / double(ny_ - 1);
  const size_t n = size_t(nx_) * size_t(ny_);
  const Slices s = slices(params);
  const auto marginal = [&](int y) {
    double v = 0;
    for (int k = 0; k < s.count; ++k) v += double(s.weight[size_t(k)]) * marginal_cdf_[s.index[size_t(k)] * size_t(ny_) + size_t(y)];
    return v;
  };
  const auto row_integral = [&](int y) {
    double v = 0;
    for (int k = 0; k < s.count; ++k) v += double(s.weight[size_t(k)]) * conditional_cdf_[s.index[size_t(k)] * n + size_t(y) * size_t(nx_) + size_t(nx_ - 1)];
    return v;
  };
  Result r;
  const double total = marginal(ny_ - 1);
  if (!(total > 0)) return r;
  // The row cell: the last node whose CDF ≤ u.y, then the linear marginal within the cell.
  const double uy = std::clamp(double(u.y), 0.0, 1.0) * total;
  int lo = 0, hi = ny_ - 1;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (marginal(mid) <= uy ? lo : hi) = mid;
  }
  const int j = lo;
  const double ty = solve_linear(row_integral(j), row_integral(j + 1), (uy - marginal(j)) / dy);
  // The conditional in x at y: the rows' joint lerped, its CDF at the nodes likewise.
  const auto joint = [&](int x) {
    double v = 0;
    for (int k = 0; k < s.count; ++k) {
      const size_t q = s.index[size_t(k)];
      v += double(s.weight[size_t(k)]) * (node(q, x, j) + ty * (double(node(q, x, j + 1)) - node(q, x, j)));
    }
    return v;
  };
  const auto cdf = [&](int x) {
    double v = 0;
    for (int k = 0; k < s.count; ++k) {
      const size_t q = s.index[size_t(k)];
      const double c0 = conditional_cdf_[q * n + size_t(j) * size_t(nx_) + size_t(x)];
      const double c1 = conditional_cdf_[q * n + size_t(j + 1) * size_t(nx_) + size_t(x)];
      v += double(s.weight[size_t(k)]) * (c0 + ty * (c1 - c0));
    }
    return v;
  };
  const double row_total = cdf(nx_ - 1);
  if (!(row_total > 0)) return r;
  const double ux = std::clamp(double(u.x), 0.0, 1.0) * row_total;
  lo = 0, hi = nx_ - 1;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (cdf(mid) <= ux ? lo : hi) = mid;
  }
  const int i = lo;
  const double tx = solve_linear(joint(i), joint(i + 1), (ux - cdf(i)) / dx);
  r.p = {float((double(i) + tx) * dx), float((double(j) + ty) * dy)};
  r.pdf = eval(r.p, params);
  return r;
}

// ---- the tensor file ------------------------------------------------------------------------

namespace {

enum class Dtype : uint8_t { invalid, u8, i8, u16, i16, u32, i32, u64, i64, f16, f32, f64 };

size_t dtype_size(Dtype t) {
  switch (t) {
    case Dtype::u8: case Dtype::i8: return 1;
    case Dtype::u16: case Dtype::i16: case Dtype::f16: return 2;
    case Dtype::u32: case Dtype::i32: case Dtype::f32: return 4;
    case Dtype::u64: case Dtype::i64: case Dtype::f64: return 8;
    default: return 0;
  }
}

struct Field {
  Dtype dtype = Dtype::invalid;
  uint64_t offset = 0;
  std::vector<uint64_t> shape;
  uint64_t count() const {
    uint64_t c = 1;
    for (uint64_t s : shape) c *= s;
    return c;
  }
};

template <class T>
T read_le(std::string_view b, size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}

class Tensor {
 public:
  Tensor(std::string_view bytes, const std::string& path) : b_(bytes), path_(path) {
    constexpr std::string_view kMagic("tensor_file\0", 12);
    if (b_.size() < 18 || b_.substr(0, 12) != kMagic) fail("not an RGL tensor file (no 'tensor_file' header)");
    if (uint8_t(b_[12]) != 1) fail(fmt::format("tensor file version {}.{} (facet reads 1.x)", int(uint8_t(b_[12])), int(uint8_t(b_[13]))));
    const uint32_t count = read_le<uint32_t>(b_, 14);
    if (count > 1000) fail(fmt::format("{} fields in the header (at most 1000)", count));
    size_t at = 18;
    for (uint32_t k = 0; k < count; ++k) {
      need(at, 2, "the field table");
      const uint16_t len = read_le<uint16_t>(b_, at);
      need(at + 2, size_t(len) + 11, "the field table");
      std::string name(b_.substr(at + 2, len));
      at += 2 + len;
      const uint16_t ndim = read_le<uint16_t>(b_, at);
      Field f;
      f.dtype = Dtype(uint8_t(b_[at + 2]));
      f.offset = read_le<uint64_t>(b_, at + 3);
      at += 11;
      if (ndim > 8) fail(fmt::format("field '{}': {} dimensions (at most 8)", printable(name, 40), ndim));
      need(at, size_t(ndim) * 8, "the field table");
      for (int d = 0; d < ndim; ++d) f.shape.push_back(read_le<uint64_t>(b_, at + 8 * size_t(d)));
      at += 8 * size_t(ndim);
      if (dtype_size(f.dtype) == 0) fail(fmt::format("field '{}': unknown dtype {}", printable(name, 40), int(f.dtype)));
      uint64_t c = 1;
      for (uint64_t s : f.shape) {
        if (s == 0 || s > (uint64_t(1) << 32) || c > (uint64_t(1) << 40) / s)
          fail(fmt::format("field '{}': shape out of range", printable(name, 40)));
        c *= s;
      }
      if (f.offset > b_.size() || c * dtype_size(f.dtype) > b_.size() - f.offset)
        fail(fmt::format("field '{}': its {} bytes at offset {} lie outside the {}-byte file", printable(name, 40), c * dtype_size(f.dtype), f.offset, b_.size()));
      if (!fields_.emplace(name, f).second) fail(fmt::format("field '{}' twice", printable(name, 40)));
    }
  }

  [[noreturn]] void fail(const std::string& what) const { throw InputError(fmt::format("{}: {}", path_, what)); }
  bool has(const std::string& name) const { return fields_.count(name) > 0; }
  const Field& field(const std::string& name) const {
    const auto it = fields_.find(name);
    if (it == fields_.end()) fail(fmt::format("field '{}' is missing", name));
    return it->second;
  }
  // A float32 field with `ndim` dimensions, its values all finite.
  std::vector<float> floats(const std::string& name, size_t ndim) const {
    const Field& f = field(name);
    if (f.dtype != Dtype::f32) fail(fmt::format("field '{}': dtype {} (float32 expected)", name, int(f.dtype)));
    if (f.shape.size() != ndim) fail(fmt::format("field '{}': {} dimensions ({} expected)", name, f.shape.size(), ndim));
    std::vector<float> v(size_t(f.count()));
    std::memcpy(v.data(), b_.data() + f.offset, v.size() * sizeof(float));
    for (size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) fail(fmt::format("field '{}': value {} is not finite", name, i));
    return v;
  }
  std::string text(const std::string& name) const {
    const Field& f = field(name);
    if (f.dtype != Dtype::u8 && f.dtype != Dtype::i8) fail(fmt::format("field '{}': dtype {} (uint8 text expected)", name, int(f.dtype)));
    return std::string(b_.substr(size_t(f.offset), size_t(f.count())));
  }

 private:
  void need(size_t at, size_t n, const char* what) const {
    if (at > b_.size() || n > b_.size() - at) fail(fmt::format("the file ends inside {}", what));
  }
  std::string_view b_;
  std::string path_;
  std::map<std::string, Field> fields_;
};

constexpr float kHalfPi = 1.57079632679489661923f;

inline float theta_to_u(float theta) { return std::sqrt(std::max(0.0f, theta) / kHalfPi); }
inline float phi_to_u(float phi) { return (phi + kPi) * kInvTwoPi; }
inline float wrap01(float u) { return u - std::floor(u); }

}  // namespace

bool is_rgl_path(std::string_view path) { return lower_extension(std::string(path)) == ".bsdf"; }

RglBrdf RglBrdf::load(const std::string& path) {
  const std::string bytes = read_input_file(path, "RGL measured BRDF", size_t(1) << 30);
  return parse(bytes, path);
}

RglBrdf RglBrdf::parse(std::string_view bytes, const std::string& path) {
  const Tensor t(bytes, path);
  RglBrdf r;
  r.path_ = path;
  if (t.has("description")) r.description_ = t.text("description");
  if (t.has("jacobian")) {
    const Field& j = t.field("jacobian");
    if (j.dtype != Dtype::u8 || j.count() != 1) t.fail("field 'jacobian': one uint8 expected");
    if (bytes[size_t(j.offset)] == 0) t.fail("field 'jacobian' is 0: reflectance not divided by the parameterisation's Jacobian is not read");
  }
  r.theta_i_ = t.floats("theta_i", 1), r.phi_i_ = t.floats("phi_i", 1);
  const auto increasing = [&](const std::vector<float>& v, const char* name, float lo, float hi) {
    for (size_t i = 0; i < v.size(); ++i) {
      if (v[i] < lo - 1e-4f || v[i] > hi + 1e-4f) t.fail(fmt::format("field '{}': node {} = {} outside [{}, {}]", name, i, v[i], lo, hi));
      if (i > 0 && !(v[i] > v[i - 1])) t.fail(fmt::format("field '{}': nodes not increasing at {}", name, i));
    }
  };
  increasing(r.theta_i_, "theta_i", 0, kHalfPi);
  increasing(r.phi_i_, "phi_i", -kPi, kPi);
  if (r.theta_i_.size() < 2) t.fail("field 'theta_i': fewer than 2 nodes");
  r.isotropic_ = r.phi_i_.size() == 1;
  if (!r.isotropic_) {
    const float span = r.phi_i_.back() - r.phi_i_.front();
    const float reduction = std::round(kTwoPi / span);
    if (!(reduction >= 1 && std::abs(kTwoPi / reduction - span) < 1e-3f))
      t.fail(fmt::format("field 'phi_i': its nodes span {} rad, not 2π/k", span));
    r.phi_period_ = kTwoPi / reduction;
  }
  const size_t nphi = r.phi_i_.size(), ntheta = r.theta_i_.size();
  const auto grid = [&](const std::string& name, std::vector<size_t> lead) {
    const Field& f = t.field(name);
    if (f.shape.size() != lead.size() + 2) t.fail(fmt::format("field '{}': {} dimensions ({} expected)", name, f.shape.size(), lead.size() + 2));
    for (size_t d = 0; d < lead.size(); ++d)
      if (f.shape[d] != lead[d])
        t.fail(fmt::format("field '{}': dimension {} is {} ({} expected from {})", name, d, f.shape[d], lead[d], d < 2 ? "phi_i, theta_i" : "its channels"));
    const uint64_t ny = f.shape[lead.size()], nx = f.shape[lead.size() + 1];
    if (nx < 2 || ny < 2 || nx > 4096 || ny > 4096) t.fail(fmt::format("field '{}': grid {} x {} (2 to 4096 expected)", name, nx, ny));
    return std::pair<int, int>(int(nx), int(ny));
  };
  const auto nonnegative = [&](const std::vector<float>& v, const char* name) {
    for (size_t i = 0; i < v.size(); ++i)
      if (v[i] < 0) t.fail(fmt::format("field '{}': value {} is negative ({})", name, i, v[i]));
  };
  {
    const auto [nx, ny] = grid("ndf", {});
    std::vector<float> v = t.floats("ndf", 2);
    nonnegative(v, "ndf");
    r.ndf_ = PiecewiseBilinear2D(std::move(v), nx, ny, {}, false);
  }
  {
    const auto [nx, ny] = grid("sigma", {});
    std::vector<float> v = t.floats("sigma", 2);
    nonnegative(v, "sigma");
    for (float x : v)
      if (!(x > 0)) t.fail("field 'sigma': a projected area is 0 (f would divide by it)");
    r.sigma_ = PiecewiseBilinear2D(std::move(v), nx, ny, {}, false);
  }
  {
    const auto [nx, ny] = grid("vndf", {nphi, ntheta});
    std::vector<float> v = t.floats("vndf", 4);
    nonnegative(v, "vndf");
    r.vndf_ = PiecewiseBilinear2D(std::move(v), nx, ny, {r.phi_i_, r.theta_i_}, true);
  }
  {
    const auto [nx, ny] = grid("luminance", {nphi, ntheta});
    std::vector<float> v = t.floats("luminance", 4);
    nonnegative(v, "luminance");
    r.luminance_ = PiecewiseBilinear2D(std::move(v), nx, ny, {r.phi_i_, r.theta_i_}, true);
  }
  // The reflectance: an RGB file's `rgb` as it is; a spectral file's `spectra` (at `wavelengths`)
  // converted node by node to linear Rec. 709 (math/spectrum.h: D65, the CIE 1931 observer).
  const std::string channels = t.has("rgb") || !t.has("spectra") ? "rgb" : "spectra";
  std::vector<Rgb> weights;
  if (channels == "spectra") {
    r.spectral_ = true;
    const std::vector<float> nm = t.floats("wavelengths", 1);
    for (size_t k = 0; k < nm.size(); ++k)
      if (!(nm[k] >= 100 && nm[k] <= 5000)) t.fail(fmt::format("field 'wavelengths': value {} is {} (nanometres, 100 to 5000 expected)", k, nm[k]));
    try {
      weights = reflectance_rgb_weights(nm);
    } catch (const std::invalid_argument& e) {
      t.fail(fmt::format("field 'wavelengths': {}", e.what()));
    }
  }
  {
    const size_t count = channels == "rgb" ? 3 : weights.size();
    const auto [nx, ny] = grid(channels, {nphi, ntheta, count});
    if (nx != r.luminance_.nx() || ny != r.luminance_.ny()) t.fail(fmt::format("field '{}': its grid differs from the luminance's", channels));
    std::vector<float> values = t.floats(channels, 5);
    if (channels == "spectra") {
      const size_t cells = size_t(nx) * size_t(ny);
      std::vector<float> rgb(nphi * ntheta * 3 * cells, 0.0f);
      for (size_t v = 0; v < nphi * ntheta; ++v)
        for (size_t k = 0; k < count; ++k)
          for (int c = 0; c < 3; ++c) {
            const float w = weights[k][c];
            const float* from = &values[(v * count + k) * cells];
            float* to = &rgb[(v * 3 + size_t(c)) * cells];
            for (size_t i = 0; i < cells; ++i) to[i] += w * from[i];
          }
      values = std::move(rgb);
    }
    r.rgb_ = PiecewiseBilinear2D(std::move(values), nx, ny, {r.phi_i_, r.theta_i_, {0.0f, 1.0f, 2.0f}}, false);
  }
  return r;
}

RglBrdf::View RglBrdf::view(Vec3 wo) const {
  View v;
  v.theta = std::acos(std::clamp(wo.z, -1.0f, 1.0f));
  v.phi = std::atan2(wo.y, wo.x);
  if (isotropic_) {
    v.rotation = v.phi;  // wm's azimuth relative to wo's
    v.u = {theta_to_u(v.theta), 0.5f};
    v.phi = phi_i_[0];
  } else {
    // The file covers φi in [φ0, φ0 + period): a view outside is the same configuration rotated by
    // whole periods (the material's symmetry), so every azimuth is rotated with it.
    const float k = std::floor((v.phi - phi_i_.front()) / phi_period_);
    v.rotation = k * phi_period_;
    v.phi -= v.rotation;
    v.u = {theta_to_u(v.theta), phi_to_u(v.phi)};
  }
  return v;
}

Vec2 RglBrdf::u_of_half(Vec3 wm, const View& v) const {
  const float theta_m = std::acos(std::clamp(wm.z, -1.0f, 1.0f));
  const float phi_m = std::atan2(wm.y, wm.x) - v.rotation;
  return {theta_to_u(theta_m), wrap01(phi_to_u(phi_m))};
}

Rgb RglBrdf::reflectance(Vec2 s, const View& v) const {
  Rgb out;
  for (int c = 0; c < 3; ++c) {
    const float params[3] = {v.phi, v.theta, float(c)};
    out[c] = std::max(0.0f, rgb_.eval(s, params));
  }
  return out;
}

// dω(wi)/du: u → wm is θ = u_x² π/2, φ = 2π u_y − π (dω = 2π² u_x sin θm du), wm → wi = reflect
// doubles the angle (dω(wi) = 4 (wo·wm) dω(wm)).
float RglBrdf::jacobian(Vec2 u_wm, float sin_theta_m, float wo_dot_wm) const {
  return 4.0f * wo_dot_wm * std::max(2.0f * kPi * kPi * u_wm.x * sin_theta_m, 1e-6f);
}

RglBrdf::Lookup RglBrdf::lookup(Vec3 wo, Vec3 wi) const {
  Lookup l;
  l.v = view(wo);
  const Vec3 wm = normalize(wo + wi);
  l.u_wm = u_of_half(wm, l.v);
  const float params[2] = {l.v.phi, l.v.theta};
  l.inv = vndf_.invert(l.u_wm, params);
  l.sin_m = std::sqrt(std::max(0.0f, wm.x * wm.x + wm.y * wm.y));
  l.wo_dot_wm = dot(wo, wm);
  return l;
}

Rgb RglBrdf::f_at(Vec2 s, Vec2 u_wm, const View& v, float cos_i) const {
  return reflectance(s, v) * (ndf_.eval(u_wm, {}) / (4.0f * sigma_.eval(v.u, {}) * cos_i));
}

float RglBrdf::pdf_at(const Lookup& l) const {
  const float params[2] = {l.v.phi, l.v.theta};
  return l.inv.pdf * luminance_.eval(l.inv.p, params) / jacobian(l.u_wm, l.sin_m, l.wo_dot_wm);
}

Rgb RglBrdf::eval(Vec3 wo, Vec3 wi) const {
  if (wo.z <= 0 || wi.z <= 0) return {};
  const Lookup l = lookup(wo, wi);
  return f_at(l.inv.p, l.u_wm, l.v, wi.z);
}

float RglBrdf::pdf(Vec3 wo, Vec3 wi) const {
  if (wo.z <= 0 || wi.z <= 0) return 0;
  return pdf_at(lookup(wo, wi));
}

EvalPdf RglBrdf::eval_pdf(Vec3 wo, Vec3 wi) const {
  if (wo.z <= 0 || wi.z <= 0) return {};
  const Lookup l = lookup(wo, wi);
  return {f_at(l.inv.p, l.u_wm, l.v, wi.z), pdf_at(l)};
}

BrdfSample RglBrdf::sample(Vec3 wo, Vec2 u, float /*u_lobe*/) const {
  BrdfSample out;
  if (wo.z <= 0) return out;
  const View v = view(wo);
  const float params[2] = {v.phi, v.theta};
  const PiecewiseBilinear2D::Result s = luminance_.sample(u, params);
  if (!(s.pdf > 0)) return out;
  const PiecewiseBilinear2D::Result m = vndf_.sample(s.p, params);
  if (!(m.pdf > 0)) return out;
  const float theta_m = m.p.x * m.p.x * kHalfPi;
  const float phi_m = kTwoPi * m.p.y - kPi + v.rotation;
  const float sin_m = std::sin(theta_m);
  const Vec3 wm{sin_m * std::cos(phi_m), sin_m * std::sin(phi_m), std::cos(theta_m)};
  const float c = dot(wo, wm);
  const Vec3 wi = wm * (2.0f * c) - wo;
  if (wi.z <= 0 || c <= 0) return out;
  out.wi = wi;
  out.f = f_at(s.p, m.p, v, wi.z);
  out.pdf = s.pdf * m.pdf / jacobian(m.p, sin_m, c);
  if (!(out.pdf > 0) || !std::isfinite(out.pdf)) return BrdfSample{};
  out.weight = out.f * (wi.z / out.pdf);
  out.lobe = Lobe::specular;
  return out;
}

}  // namespace facet
