// facet/plot/canvas.cpp — see canvas.h.
#include "facet/plot/canvas.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <cstdio>

#include <fmt/format.h>
#include <unistd.h>

#include "facet/error.h"
#include "facet/file.h"

namespace facet::plot {

namespace {

std::string extension(const std::string& path) {  // without the dot
  const std::string e = lower_extension(path);
  return e.empty() ? e : e.substr(1);
}

void set_color(cairo_t* cr, Color c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void set_dash(cairo_t* cr, Dash dash, double width) {
  if (dash.kind == Dash::dashed) {
    const double d[] = {4.0 * width, 3.0 * width};
    cairo_set_dash(cr, d, 2, 0);
  } else if (dash.kind == Dash::dotted) {
    const double d[] = {0.0, 2.5 * width};  // zero-length dashes with round caps: dots
    cairo_set_dash(cr, d, 2, 0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

}  // namespace

Canvas::Canvas(const std::string& path, int width, int height)
    : path_(path), width_(width), height_(height) {
  if (width < 16 || height < 16 || width > kMaxSide || height > kMaxSide)
    throw InputError(fmt::format("{}: size {}x{} is out of range (16 to {} pixels a side)", path, width,
                                 height, kMaxSide));
  // The destination's folder first, in the words every writer uses ("cannot write: No such file
  // or directory"), not Cairo's "error while writing to output stream" at the end.
  check_writable_destination(path);
  const std::string ext = extension(path);
  tmp_path_ = fmt::format("{}.tmp-{}.{}", path, static_cast<long>(getpid()), ext);
  if (ext == "png") {
    png_ = true;
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  } else if (ext == "svg") {
    surface_ = cairo_svg_surface_create(tmp_path_.c_str(), width, height);
  } else if (ext == "pdf") {
    surface_ = cairo_pdf_surface_create(tmp_path_.c_str(), width, height);
  } else {
    throw InputError(fmt::format("{}: unknown image type '.{}' (png, svg or pdf)", path, ext));
  }
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface_));
    cairo_surface_destroy(surface_);
    surface_ = nullptr;
    std::remove(tmp_path_.c_str());
    throw InputError(fmt::format("{}: cannot create: {}", path, why));
  }
  cr_ = cairo_create(surface_);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
}

Canvas::~Canvas() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) {
    if (!finished_) cairo_surface_finish(surface_);
    cairo_surface_destroy(surface_);
  }
  if (!finished_ && !png_) std::remove(tmp_path_.c_str());
}

void Canvas::check(const char* what) {
  if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS)
    throw InputError(fmt::format("{}: drawing failed ({}): {}", path_, what, cairo_status_to_string(cairo_status(cr_))));
}

void Canvas::line(Point a, Point b, Color c, double width, Dash dashed) {
  polyline({a, b}, c, width, dashed);
}

void Canvas::polyline(const std::vector<Point>& pts, Color c, double width, Dash dashed) {
  if (pts.size() < 2) return;
  cairo_new_path(cr_);
  cairo_move_to(cr_, pts[0].x, pts[0].y);
  for (size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr_, pts[i].x, pts[i].y);
  set_color(cr_, c);
  cairo_set_line_width(cr_, width);
  set_dash(cr_, dashed, width);
  cairo_stroke(cr_);
}

void Canvas::polygon(const std::vector<Point>& pts, Color fill, Color stroke, double width) {
  if (pts.size() < 3) return;
  cairo_new_path(cr_);
  cairo_move_to(cr_, pts[0].x, pts[0].y);
  for (size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr_, pts[i].x, pts[i].y);
  cairo_close_path(cr_);
  set_color(cr_, fill);
  if (stroke.a > 0) {
    cairo_fill_preserve(cr_);
    set_color(cr_, stroke);
    cairo_set_line_width(cr_, width);
    set_dash(cr_, false, width);
    cairo_stroke(cr_);
  } else {
    cairo_fill(cr_);
  }
}

void Canvas::circle(Point center, double radius, Color stroke, double width, Dash dashed) {
  cairo_new_path(cr_);
  cairo_arc(cr_, center.x, center.y, radius, 0, 2 * M_PI);
  set_color(cr_, stroke);
  cairo_set_line_width(cr_, width);
  set_dash(cr_, dashed, width);
  cairo_stroke(cr_);
}

void Canvas::disk(Point center, double radius, Color fill) {
  cairo_new_path(cr_);
  cairo_arc(cr_, center.x, center.y, radius, 0, 2 * M_PI);
  set_color(cr_, fill);
  cairo_fill(cr_);
}

void Canvas::rect(double x, double y, double w, double h, Color fill) {
  cairo_new_path(cr_);
  cairo_rectangle(cr_, x, y, w, h);
  set_color(cr_, fill);
  cairo_fill(cr_);
}

double Canvas::text_width(const std::string& s, double size, bool bold) {
  cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, s.c_str(), &ext);
  return ext.x_advance;
}

void Canvas::text(Point at, const std::string& s, double size, Color c, Align align, double angle, bool bold) {
  const double w = text_width(s, size, bold);
  cairo_save(cr_);
  cairo_translate(cr_, at.x, at.y);
  cairo_rotate(cr_, -angle);
  const double dx = align == Align::left ? 0.0 : (align == Align::center ? -0.5 * w : -w);
  cairo_move_to(cr_, dx, 0);
  set_color(cr_, c);
  cairo_show_text(cr_, s.c_str());
  cairo_restore(cr_);
}

void Canvas::image(const std::vector<uint8_t>& rgb, int w, int h, double x, double y, double dw, double dh,
                   bool smooth) {
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_surface_flush(img);
  unsigned char* data = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  for (int j = 0; j < h; ++j) {
    auto* row = reinterpret_cast<uint32_t*>(data + size_t(j) * stride);
    for (int i = 0; i < w; ++i) {
      const uint8_t* p = &rgb[(size_t(j) * w + i) * 3];
      row[i] = (uint32_t(p[0]) << 16) | (uint32_t(p[1]) << 8) | uint32_t(p[2]);
    }
  }
  cairo_surface_mark_dirty(img);
  cairo_save(cr_);
  cairo_translate(cr_, x, y);
  cairo_scale(cr_, dw / w, dh / h);
  cairo_set_source_surface(cr_, img, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr_), smooth ? CAIRO_FILTER_BEST : CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr_, 0, 0, w, h);
  cairo_fill(cr_);
  cairo_restore(cr_);
  cairo_surface_destroy(img);
}

void Canvas::clip(double x, double y, double w, double h) {
  cairo_save(cr_);
  cairo_new_path(cr_);
  cairo_rectangle(cr_, x, y, w, h);
  cairo_clip(cr_);
}

void Canvas::unclip() { cairo_restore(cr_); }

void Canvas::finish() {
  check("finish");
  if (png_) {
    const cairo_status_t st = cairo_surface_write_to_png(surface_, tmp_path_.c_str());
    if (st != CAIRO_STATUS_SUCCESS) {
      std::remove(tmp_path_.c_str());
      throw InputError(fmt::format("{}: cannot write: {}", path_, cairo_status_to_string(st)));
    }
  } else {
    cairo_surface_finish(surface_);
    if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
      std::remove(tmp_path_.c_str());
      throw InputError(fmt::format("{}: cannot write: {}", path_, cairo_status_to_string(cairo_surface_status(surface_))));
    }
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_path_.c_str());
    throw InputError(fmt::format("{}: cannot write (rename failed)", path_));
  }
  finished_ = true;
}

}  // namespace facet::plot
