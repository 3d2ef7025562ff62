// facet/plot/canvas.h — a drawing surface for facet's plots, on Cairo: PNG, SVG or PDF chosen by
// the file extension, antialiased lines, text in DejaVu Sans, and atomic output (the file appears
// complete, or not at all).
//
//   Color, kPalette                 colours; kPalette are distinct series colours
//   Canvas(path, width, height)     throws InputError for an unknown extension or absurd size
//   line, polyline, polygon, circle, disk, rect, text, image   drawing, in pixels (y down)
//   clip, unclip                    restrict drawing to a rectangle
//   finish()                        writes the file; without it nothing is written
#pragma once

#include <cstdint>
#include <string>
#include <vector>

typedef struct _cairo cairo_t;
typedef struct _cairo_surface cairo_surface_t;

namespace facet::plot {

struct Color {
  double r = 0, g = 0, b = 0, a = 1;
};

inline constexpr Color kInk{0.15, 0.15, 0.17};
inline constexpr Color kGrid{0.88, 0.88, 0.9};
inline constexpr Color kMuted{0.45, 0.45, 0.5};
// Distinct, colour-blind-aware series colours (chosen for facet).
inline constexpr Color kPalette[] = {
    {0.00, 0.45, 0.70}, {0.84, 0.37, 0.00}, {0.00, 0.62, 0.45}, {0.80, 0.47, 0.65},
    {0.34, 0.71, 0.91}, {0.90, 0.62, 0.00}, {0.55, 0.35, 0.20}, {0.35, 0.35, 0.35},
};
inline Color palette(size_t i) { return kPalette[i % std::size(kPalette)]; }

struct Point {
  double x = 0, y = 0;
};
inline Point operator+(Point a, Point b) { return {a.x + b.x, a.y + b.y}; }

enum class Align { left, center, right };

// A line's pattern: solid, dashed (4:3 of the width) or dotted (round dots 2.5 widths apart), so
// that three lines of one colour read apart. Built from a bool for the common solid/dashed case.
struct Dash {
  enum Kind { solid, dashed, dotted };
  Kind kind = solid;
  Dash(bool d = false) : kind(d ? dashed : solid) {}  // NOLINT: implicit, as a flag
  Dash(Kind k) : kind(k) {}                           // NOLINT
};

class Canvas {
 public:
  static constexpr int kMaxSide = 16384;

  Canvas(const std::string& path, int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  void line(Point a, Point b, Color c, double width = 1.0, Dash dashed = false);
  void polyline(const std::vector<Point>& pts, Color c, double width = 1.5, Dash dashed = false);
  void polygon(const std::vector<Point>& pts, Color fill, Color stroke = {0, 0, 0, 0}, double width = 0.5);
  void circle(Point center, double radius, Color stroke, double width = 1.0, Dash dashed = false);
  void disk(Point center, double radius, Color fill);
  void rect(double x, double y, double w, double h, Color fill);
  // (x, y) is the baseline anchor; `angle` in radians, counter-clockwise on screen.
  void text(Point at, const std::string& s, double size, Color c = kInk, Align align = Align::left,
            double angle = 0.0, bool bold = false);
  double text_width(const std::string& s, double size, bool bold = false);
  // An RGB8 image (row-major, top row first) drawn into the rectangle: nearest-neighbour (data
  // cells stay sharp) or smooth (a supersampled picture, filtered down).
  void image(const std::vector<uint8_t>& rgb, int w, int h, double x, double y, double dw, double dh,
             bool smooth = false);

  void clip(double x, double y, double w, double h);
  void unclip();

  void finish();

 private:
  void check(const char* what);

  std::string path_, tmp_path_;
  int width_, height_;
  bool png_ = false, finished_ = false;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

}  // namespace facet::plot
