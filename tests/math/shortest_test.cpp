// tests/math/shortest_test.cpp — shortest(float): the double that prints as the float's shortest
// decimal, so JSON and Python show 0.95 for the float 0.95 (issue: 0.949999988079071 in a fit's
// JSON, a Material's repr and the bake's manifest), and that still rounds back to the same float.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "facet/math/shortest.h"
#include "facet/sampling/pcg32.h"
#include "facet/scene/material_spec.h"

namespace facet {
namespace {

TEST(Shortest, PrintsAsTheFloatsShortestDecimal) {
  EXPECT_EQ(shortest(0.95f), 0.95);
  EXPECT_EQ(shortest(0.1f), 0.1);
  EXPECT_EQ(shortest(1.0f), 1.0);
  EXPECT_EQ(nlohmann::json(shortest(0.95f)).dump(), "0.95");
  EXPECT_NE(nlohmann::json(double(0.95f)).dump(), "0.95");  // what widening alone prints
  EXPECT_TRUE(std::isnan(shortest(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_EQ(shortest(std::numeric_limits<float>::infinity()), std::numeric_limits<double>::infinity());
}

TEST(Shortest, RoundsBackToTheSameFloat) {
  Pcg32 rng(95, 1);
  for (int i = 0; i < 200000; ++i) {
    const uint32_t bits = rng.next_u32();
    const float f = std::bit_cast<float>(bits);
    if (!std::isfinite(f)) continue;
    ASSERT_EQ(float(shortest(f)), f) << bits;
  }
}

TEST(Shortest, MaterialJsonShowsWhatWasWritten) {
  const MaterialSpec m = parse_material_inline("roughness=0.95,metallic=0.3,baseColor=0.9/0.6/0.2");
  const std::string text = material_to_json(m).dump();
  EXPECT_NE(text.find("\"roughness\":0.95"), std::string::npos) << text;
  EXPECT_NE(text.find("[0.9,0.6,0.2]"), std::string::npos) << text;
  EXPECT_EQ(text.find("0.94999"), std::string::npos) << text;
}

}  // namespace
}  // namespace facet
