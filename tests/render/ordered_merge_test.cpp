// tests/render/ordered_merge_test.cpp — the merge a distributed render's rank 0 does
// (render/distributed.h, OrderedMerge), without MPI: results arriving in any order give the film,
// bit for bit, that adding them in pass order gives (the one-process render's), and the data are
// such that the order matters (added as they arrive, the film differs).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "facet/render/distributed.h"
#include "facet/sampling/pcg32.h"

namespace facet {
namespace {

// A unit's sums: values over many magnitudes, so that double additions round differently in
// another order.
std::vector<float> unit_data(const RenderUnit& u, int width, size_t channels, uint64_t id) {
  Pcg32 rng(id, 7);
  std::vector<float> v(size_t(u.y1 - u.y0) * size_t(width) * channels);
  for (float& x : v) x = std::ldexp(rng.next_float() + 0.5f, int(rng.next_u32() % 120) - 60);
  return v;
}

TEST(OrderedMerge, AnyArrivalOrderGivesThePassOrderFilm) {
  constexpr int kWidth = 8, kHeight = 40, kSpp = 10, kPassSpp = 3;  // 3 bands of 16 rows; passes 3, 3, 3, 1
  for (int resumed : {0, 3}) {  // a fresh film, and one resumed after its first pass
    Film reference(kWidth, kHeight, true), merged(kWidth, kHeight, true), naive(kWidth, kHeight, true);
    reference.spp = merged.spp = naive.spp = resumed;
    OrderedMerge plan(reference, 16, kSpp, kPassSpp);
    const int units = plan.bands() * plan.total_passes();
    EXPECT_EQ(plan.bands(), 3);
    EXPECT_EQ(plan.total_passes(), resumed == 0 ? 4 : 3);
    std::vector<std::vector<float>> beauty(static_cast<size_t>(units)), aov(static_cast<size_t>(units));
    for (int id = 0; id < units; ++id) {
      beauty[size_t(id)] = unit_data(plan.unit(id), kWidth, 3, uint64_t(id));
      aov[size_t(id)] = unit_data(plan.unit(id), kWidth, kAovChannels, uint64_t(id) + 1000);
    }
    // The one-process order: pass by pass, every band.
    for (int id = 0; id < units; ++id) reference.add(plan.unit(id), beauty[size_t(id)].data(), aov[size_t(id)].data());
    std::vector<int> order(static_cast<size_t>(units));
    for (int id = 0; id < units; ++id) order[size_t(id)] = id;
    std::mt19937 shuffle(34);
    for (int trial = 0; trial < 20; ++trial) {
      std::shuffle(order.begin(), order.end(), shuffle);
      Film film(kWidth, kHeight, true);
      film.spp = resumed;
      OrderedMerge merge(film, 16, kSpp, kPassSpp);
      int completed = 0;
      for (int id : order) completed += merge.add(id, beauty[size_t(id)].data(), aov[size_t(id)].data());
      EXPECT_EQ(completed, plan.total_passes());
      EXPECT_EQ(film.spp, kSpp);
      EXPECT_EQ(film.passes, plan.total_passes());
      ASSERT_EQ(film.beauty, reference.beauty) << "trial " << trial;
      ASSERT_EQ(film.aov, reference.aov) << "trial " << trial;
      if (trial == 0) {
        // As they arrive, without the merge's order: not the same sums (the test can fail).
        for (int id : order) naive.add(plan.unit(id), beauty[size_t(id)].data(), aov[size_t(id)].data());
        EXPECT_NE(naive.beauty, reference.beauty);
      }
    }
    // A pass completes only when every band has it: band 2's first pass last.
    Film film(kWidth, kHeight, false);
    film.spp = resumed;
    OrderedMerge merge(film, 16, kSpp, kPassSpp);
    EXPECT_EQ(merge.add(0, beauty[0].data(), nullptr), 0);
    EXPECT_EQ(merge.add(1, beauty[1].data(), nullptr), 0);
    EXPECT_EQ(merge.add(3, beauty[3].data(), nullptr), 0);  // band 0's second pass, early
    EXPECT_EQ(film.spp, resumed);
    EXPECT_EQ(merge.add(2, beauty[2].data(), nullptr), 1);
    EXPECT_EQ(film.spp, resumed + kPassSpp);
    EXPECT_EQ(merge.unit(5).s0, resumed + kPassSpp);
    EXPECT_EQ(merge.unit(5).y0, 32);
    EXPECT_EQ(merge.unit(5).y1, 40);
  }
}

}  // namespace
}  // namespace facet
