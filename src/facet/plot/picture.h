// facet/plot/picture.h — a rendered picture written with its labels: a title above, a name over
// each column and beside each row, a caption below, so that a comparison grid says what each cell
// is without the docs at hand (facet bake --check, facet fit --compare).
//
//   PictureLabels                      the texts; empty ones take no room
//   write_labelled_picture(path, img, labels)   PNG, SVG or PDF by the extension (Canvas),
//                                      the picture tone mapped as write_png does (Khronos PBR
//                                      Neutral, sRGB), drawn pixel for pixel
#pragma once

#include <string>
#include <vector>

#include "facet/image/image.h"

namespace facet::plot {

struct PictureLabels {
  std::string title;
  std::string column_heading;        // over the column names (what they are values of)
  std::vector<std::string> columns;  // over equal-width columns, left to right
  std::vector<std::string> rows;     // beside equal-height rows, top to bottom
  std::string caption;
};

void write_labelled_picture(const std::string& path, const Image& img, const PictureLabels& labels);

}  // namespace facet::plot
