// libFuzzer harness: the CSV batch of `facet brdf eval|sample|pdf` (run_brdf_batch); the first
// byte picks the query and the model (bit 3: openpbr, its own column names).
#include <sstream>

#include "facet/analysis/brdf_batch.h"
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const auto query = static_cast<facet::BrdfQuery>(data[0] % 3);
  facet::BrdfOptions options;
  options.model = (data[0] & 4) ? facet::Model::disney2012 : facet::Model::principled;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  std::ostringstream out;
  const bool openpbr = (data[0] & 8) != 0;
  facet::fuzz::expect_clean([&] { facet::run_brdf_batch(query, options, in, "<fuzz>", out, nullptr, {}, nullptr, openpbr); });
  return 0;
}
