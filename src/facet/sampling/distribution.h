// facet/sampling/distribution.h — piecewise-constant distributions for importance sampling
// tabulated functions (environment maps, light selection, measured data).
//
//   Distribution1D(weights)     n bins on [0, 1); weights ≥ 0, not all zero
//     sample_discrete(u)        a bin index with probability w_i / Σw, and u remapped into [0, 1)
//     sample_continuous(u)      x ∈ [0, 1) with density n w_i / Σw in bin i
//     probability(i), density(x)
//   Distribution2D(w, nx, ny)   rows × columns, sampled by the marginal over rows then the
//                               conditional within the row; density(x, y) on [0, 1)²
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "facet/math/vec.h"

namespace facet {

class Distribution1D {
 public:
  Distribution1D() = default;
  explicit Distribution1D(std::vector<float> weights) : pdf_(std::move(weights)), cdf_(pdf_.size() + 1, 0.0) {
    for (size_t i = 0; i < pdf_.size(); ++i) cdf_[i + 1] = cdf_[i] + double(std::max(0.0f, pdf_[i]));
    total_ = cdf_.back();
    for (size_t i = 0; i < pdf_.size(); ++i) pdf_[i] = total_ > 0 ? float(double(std::max(0.0f, pdf_[i])) / total_) : 0.0f;
    for (double& c : cdf_) c = total_ > 0 ? c / total_ : 0.0;
    // The guide table (Chen & Asau 1974, the "cutpoint" method): guide_[k] is the first CDF entry
    // past k/m, so the search for u starts at guide_[⌊u m⌋] — one or two steps on average for m = n
    // entries instead of log₂ n — and finds the same entry as a binary search (the inversion, and
    // with it the stratification of u, is unchanged).
    const size_t m = pdf_.size();
    guide_.assign(m + 1, 0);
    size_t i = 0;
    for (size_t k = 0; k <= m; ++k) {
      const double at = double(k) / double(m);
      while (i < cdf_.size() && !(cdf_[i] > at)) ++i;
      guide_[k] = uint32_t(i);
    }
  }

  size_t size() const { return pdf_.size(); }
  double total() const { return total_; }  // Σ w before normalisation
  bool empty() const { return !(total_ > 0); }
  float probability(size_t i) const { return pdf_[i]; }
  float density(float x) const {
    const size_t i = std::min(size_t(std::max(0.0f, x) * float(pdf_.size())), pdf_.size() - 1);
    return pdf_[i] * float(pdf_.size());
  }

  // The bin whose CDF interval holds u; `remapped` is u's position inside it, in [0, 1).
  size_t sample_discrete(float u, float* remapped = nullptr) const {
    const double uu = double(u);
    // The first entry greater than uu, as std::upper_bound finds it, from the guide's cell.
    const size_t cell = std::min(size_t(std::max(0.0, uu) * double(guide_.size() - 1)), guide_.size() - 1);
    size_t i = guide_.empty() ? cdf_.size() : guide_[cell];
    while (i > 0 && cdf_[i - 1] > uu) --i;  // u may sit just under its cell's k/m by rounding
    while (i < cdf_.size() && !(cdf_[i] > uu)) ++i;
    i = std::clamp<size_t>(i, 1, pdf_.size()) - 1;
    while (i + 1 < pdf_.size() && !(pdf_[i] > 0)) ++i;  // never a zero-weight bin
    while (i > 0 && !(pdf_[i] > 0)) --i;
    if (remapped) {
      const double width = cdf_[i + 1] - cdf_[i];
      *remapped = width > 0 ? std::clamp(float((uu - cdf_[i]) / width), 0.0f, 0x1.fffffep-1f) : 0.5f;
    }
    return i;
  }
  float sample_continuous(float u, size_t* bin = nullptr) const {
    float r = 0;
    const size_t i = sample_discrete(u, &r);
    if (bin) *bin = i;
    return std::min((float(i) + r) / float(pdf_.size()), 0x1.fffffep-1f);
  }

 private:
  std::vector<float> pdf_;   // normalised probabilities per bin
  std::vector<double> cdf_;  // n + 1 entries from 0 to 1
  std::vector<uint32_t> guide_;  // m + 1 cells: the first CDF entry past k/m
  double total_ = 0;
};

class Distribution2D {
 public:
  Distribution2D() = default;
  // weights[y * nx + x]
  Distribution2D(const std::vector<float>& weights, int nx, int ny) : nx_(nx), ny_(ny) {
    std::vector<float> row_sums(size_t(ny), 0.0f);
    rows_.reserve(size_t(ny));
    for (int y = 0; y < ny; ++y) {
      std::vector<float> row(weights.begin() + ptrdiff_t(y) * nx, weights.begin() + ptrdiff_t(y + 1) * nx);
      rows_.emplace_back(std::move(row));
      row_sums[size_t(y)] = float(rows_.back().total());
    }
    marginal_ = Distribution1D(std::move(row_sums));
  }
  bool empty() const { return marginal_.size() == 0 || marginal_.empty(); }
  int nx() const { return nx_; }
  int ny() const { return ny_; }

  // A point in [0, 1)²; *pdf its density there.
  Vec2 sample(Vec2 u, float* pdf) const {
    size_t y = 0;
    const float fy = marginal_.sample_continuous(u.y, &y);
    size_t x = 0;
    const float fx = rows_[y].sample_continuous(u.x, &x);
    if (pdf) *pdf = marginal_.probability(y) * float(ny_) * rows_[y].probability(x) * float(nx_);
    return {fx, fy};
  }
  float density(Vec2 p) const {
    const int y = std::clamp(int(p.y * float(ny_)), 0, ny_ - 1);
    const int x = std::clamp(int(p.x * float(nx_)), 0, nx_ - 1);
    return marginal_.probability(size_t(y)) * float(ny_) * rows_[size_t(y)].probability(size_t(x)) * float(nx_);
  }

 private:
  int nx_ = 0, ny_ = 0;
  std::vector<Distribution1D> rows_;
  Distribution1D marginal_;
};

}  // namespace facet
