// facet/plot/terms.cpp — the seed's terms one by one against angle, each panel titled with its
// equation number (docs/brdf.md): D(θh) (3), F(θd) (4), G1 and G (5)–(6), Fd (8)–(9).
#include <algorithm>

#include <fmt/format.h>

#include "facet/bsdf/conversions.h"
#include "facet/bsdf/diffuse.h"
#include "facet/bsdf/fresnel.h"
#include "facet/bsdf/gtr.h"
#include "facet/bsdf/smith.h"
#include "facet/plot/axes.h"
#include "facet/plot/common.h"

namespace facet::plot {

void plot_terms(const TermsOptions& o, const Output& out) {
  const Table t = terms_data(o);
  Canvas c(out.path, out.width, out.height);
  const double W = out.width, H = out.height - 30, hw = W / 2, hh = H / 2;
  auto column = [&](int i) {
    std::vector<double> v;
    for (const auto& row : t.rows) v.push_back(row[i]);
    return v;
  };
  const std::vector<double> x = column(0);
  const float alpha = alpha_from_roughness(o.roughness);

  {  // D, eq. (3)
    double dmax = 0, dmin = 1e30;
    for (const auto& row : t.rows) dmax = std::max({dmax, row[1], row[2]}), dmin = std::min({dmin, row[1], row[2]});
    XYPlot p(c, 0, 30, hw, hh, {0, 90, false, "θh (degrees)"},
             {std::pow(10.0, std::floor(std::log10(std::max(dmin, dmax * 1e-8)))), std::pow(10.0, std::ceil(std::log10(dmax))), true, "D"},
             "D(θh), eq. (3): GTR distributions");
    p.draw_frame();
    p.series(x, column(1), palette(0));
    p.series(x, column(2), palette(1));
    p.legend({{fmt::format("γ = 2 (GGX), α = {:.3g}", alpha), palette(0)},
              {fmt::format("γ = 1 (clearcoat), α = {:.3g}", clearcoat_alpha(o.clearcoat_gloss)), palette(1)}});
  }
  {  // F, eq. (4)
    XYPlot p(c, hw, 30, hw, hh, {0, 90, false, "θd (degrees)"}, {0, 1, false, "F"},
             fmt::format("F(θd), eq. (4): Schlick, F0 = {:g}", o.f0));
    p.draw_frame();
    p.series(x, column(3), palette(0));
    p.series(x, column(4), palette(1), 1.6, true);
    p.legend({{"Schlick (eq. 4)", palette(0)}, {fmt::format("exact dielectric, η = {:.3g}", ior_from_f0(o.f0)), palette(1), true}});
  }
  {  // G, eqs. (5)-(6): at the chosen roughness and at roughness 1, where the two forms part
    XYPlot p(c, 0, 30 + hh, hw, hh, {0, 90, false, "θi (degrees), wi opposite wo"}, {0, 1.02, false, "G"},
             fmt::format("G1 and G, eqs. (5)–(6): θv = {:g}°", o.theta_v));
    p.draw_frame();
    p.series(x, column(5), palette(0), 1.4);
    p.series(x, column(7), palette(1));
    p.series(x, column(8), palette(1), 1.8, true);
    p.series(x, column(12), palette(2));
    p.series(x, column(13), palette(2), 1.8, true);
    p.legend({{fmt::format("G1(θi), eq. (6), α = {:.3g}", alpha), palette(0)},
              {fmt::format("G1·G1, eq. (5), α = {:.3g}", alpha), palette(1)},
              {fmt::format("height-correlated, α = {:.3g}", alpha), palette(1), true},
              {"G1·G1, α = 1 (roughness 1)", palette(2)},
              {"height-correlated, α = 1", palette(2), true}});
  }
  {  // Fd, eqs. (8)-(9)
    double ymax = 1.05;
    for (const auto& row : t.rows) ymax = std::max({ymax, row[9] * 1.05, row[11] * 1.05});
    XYPlot p(c, hw, 30 + hh, hw, hh, {0, 90, false, "θi = θv (degrees), wi = wo"}, {0, ymax, false, "Fd · π / baseColor"},
             "Fd, eqs. (8)–(9): retro-reflection, wi = wo");
    p.draw_frame();
    p.hline(1.0, kMuted, true);
    p.series(x, column(10), palette(3), 1.4, true);
    p.series(x, column(11), palette(1), 1.4, true);
    p.series(x, column(9), palette(0), 2.2);
    p.legend({{fmt::format("roughness {:g}", o.roughness), palette(0)},
              {"roughness 0: darkening at grazing", palette(3), true},
              {"roughness 1: retro-reflection", palette(1), true},
              {"Lambert: roughness 0.25 here (FD90 = 1 at wi = wo)", kMuted, true}});
  }
  c.text({W / 2, 20}, fmt::format("The microfacet BRDF's terms (docs/brdf.md), roughness {:g}", o.roughness), 14,
         kInk, Align::center, 0, true);
  finish(c, t, out);
}

}  // namespace facet::plot
