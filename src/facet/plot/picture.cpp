// facet/plot/picture.cpp — see picture.h.
#include "facet/plot/picture.h"

#include <algorithm>
#include <cmath>

#include "facet/plot/canvas.h"
#include "facet/plot/common.h"

namespace facet::plot {

void write_labelled_picture(const std::string& path, const Image& img, const PictureLabels& labels) {
  constexpr double kFont = 12, kTitle = 13.5;
  constexpr Color kBack{41 / 255.0, 41 / 255.0, 41 / 255.0}, kText{0.92, 0.92, 0.94};
  // Measured on a scratch surface: the margins depend on the texts' widths.
  double left = 0, title_w = 0;
  {
    Canvas probe("probe.png", 16, 16);  // never finished: no file
    for (const auto& r : labels.rows) left = std::max(left, probe.text_width(r, kFont) + 16);
    title_w = probe.text_width(labels.title, kTitle, true);
  }
  const double top = (labels.title.empty() ? 0 : 28) + (labels.column_heading.empty() ? 0 : 18) + (labels.columns.empty() ? 0 : 20) + 4;
  const double bottom = labels.caption.empty() ? 4 : 24;
  const int width = static_cast<int>(std::ceil(std::max(left + img.width + 4, title_w + 20)));
  const int height = static_cast<int>(std::ceil(top + img.height + bottom));
  Canvas c(path, width, height);
  c.rect(0, 0, width, height, kBack);
  const double x0 = left + std::max(0.0, (width - left - img.width - 4) / 2);
  std::vector<uint8_t> rgb(size_t(img.width) * img.height * 3);
  for (size_t i = 0; i < img.pixels.size(); ++i) {
    const Rgb m = tone_map(img.pixels[i], ToneMap::neutral);
    for (int ch = 0; ch < 3; ++ch) rgb[i * 3 + ch] = to_byte(srgb_from_linear(m[ch]));
  }
  c.image(rgb, img.width, img.height, x0, top, img.width, img.height);
  if (!labels.title.empty()) c.text({width / 2.0, 20}, labels.title, kTitle, kText, Align::center, 0, true);
  if (!labels.column_heading.empty())
    c.text({x0 + img.width / 2.0, top - (labels.columns.empty() ? 8 : 28)}, labels.column_heading, kFont, kText, Align::center);
  const double cw = double(img.width) / std::max<size_t>(1, labels.columns.size());
  for (size_t i = 0; i < labels.columns.size(); ++i)
    c.text({x0 + cw * (i + 0.5), top - 8}, labels.columns[i], kFont, kText, Align::center);
  const double rh = double(img.height) / std::max<size_t>(1, labels.rows.size());
  for (size_t i = 0; i < labels.rows.size(); ++i)
    c.text({x0 - 8, top + rh * (i + 0.5) + kFont / 3}, labels.rows[i], kFont, kText, Align::right);
  if (!labels.caption.empty()) c.text({width / 2.0, height - 8.0}, labels.caption, 11, {0.7, 0.7, 0.74}, Align::center);
  c.finish();
}

}  // namespace facet::plot
