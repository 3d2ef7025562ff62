// facet/image/decode.cpp — see decode.h. Both libraries report errors through a callback that must
// not return; each decoder below longjmps back to its own setjmp, in a function that holds no
// object with a destructor (so the jump skips none), then throws.
#include "facet/image/decode.h"

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>
#include <jpeglib.h>
#include <png.h>

#include "facet/error.h"

namespace facet {

namespace {

// The largest expansion each format's coding allows (see decode_png, decode_jpeg).
constexpr size_t kMaxDeflateRatio = 1032, kMaxJpegRatio = 4096;

}  // namespace

namespace {

// ---- PNG ---------------------------------------------------------------------------------------

struct PngSource {
  const uint8_t* bytes;
  size_t size, pos;
  char message[200];
};

void png_read_memory(png_structp png, png_bytep out, png_size_t n) {
  auto* s = static_cast<PngSource*>(png_get_io_ptr(png));
  if (n > s->size - s->pos) png_error(png, "truncated file");
  std::memcpy(out, s->bytes + s->pos, n);
  s->pos += n;
}

[[noreturn]] void png_on_error(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngSource*>(png_get_error_ptr(png));
  std::snprintf(s->message, sizeof s->message, "%s", message);
  png_longjmp(png, 1);
}

void png_on_warning(png_structp, png_const_charp) {}

// Returns false with source->message set on a decoding error, or with it empty and the header's
// size in `out` when that size is beyond the limit (the caller reports it: check_image_size).
// libpng allocates a chunk's declared length before it reads the chunk (a 108-byte file declaring a
// 1.8 GB tEXt chunk took 1.8 GB): the chunks are walked first, and one that claims more bytes than
// the file has left is refused.
bool png_chunks_fit(PngSource* source) {
  size_t pos = 8;
  while (pos <= source->size && source->size - pos >= 8) {  // pos passes the end by up to 4 (a last CRC cut off)
    const uint8_t* c = source->bytes + pos;
    const uint32_t length = uint32_t(c[0]) << 24 | uint32_t(c[1]) << 16 | uint32_t(c[2]) << 8 | c[3];
    if (length > source->size - pos - 8) {
      char type[5] = {};
      for (int i = 0; i < 4; ++i) type[i] = c[4 + i] >= 0x20 && c[4 + i] < 0x7f ? char(c[4 + i]) : '?';
      std::snprintf(source->message, sizeof source->message, "byte %zu: chunk '%s' declares %u bytes, %zu are left (truncated)", pos,
                    type, unsigned(length), source->size - pos - 8);
      return false;
    }
    if (std::memcmp(c + 4, "IEND", 4) == 0) break;
    pos += 12 + size_t(length);  // length, type, data, CRC
  }
  return true;
}

bool decode_png(PngSource* source, DecodedImage* out) {
  if (!png_chunks_fit(source)) return false;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, source, png_on_error, png_on_warning);
  if (!png) return std::snprintf(source->message, sizeof source->message, "out of memory"), false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return std::snprintf(source->message, sizeof source->message, "out of memory"), false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, source, png_read_memory);
  png_set_user_limits(png, 65536, 65536);
  png_set_chunk_malloc_max(png, size_t(32) << 20);  // decompressed metadata (zTXt, iTXt, iCCP)
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  out->width = int(w), out->height = int(h);  // at most 65536 (png_set_user_limits)
  if (!image_size_ok(w, h)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  // Deflate expands at most 1032:1: a file too short to hold its rows (each one filter byte plus
  // its packed pixels, 7 more per row for Adam7's passes) is refused before anything is allocated.
  const size_t packed_row = (size_t(w) * png_get_bit_depth(png, info) * png_get_channels(png, info) + 7) / 8;
  if (size_t(h) * (packed_row + 8) > kMaxDeflateRatio * source->size + 4096) {  // png_short_8192.png
    std::snprintf(source->message, sizeof source->message, "%zu bytes cannot hold a %ux%u image (truncated)", source->size, unsigned(w),
                  unsigned(h));
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_expand(png);  // palette → RGB, grey below 8 bits → 8, tRNS → alpha
  if (png_get_bit_depth(png, info) == 16) png_set_swap(png);  // PNG is big-endian
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out->channels = png_get_channels(png, info);
  out->bits = png_get_bit_depth(png, info);
  const size_t row = png_get_rowbytes(png, info);
  if (out->channels < 1 || out->channels > 4 || (out->bits != 8 && out->bits != 16) ||
      row != size_t(w) * size_t(out->channels) * size_t(out->bits / 8))
    png_error(png, "unsupported pixel layout");
  out->data.assign(row * h, 0);
  for (int pass = 0; pass < passes; ++pass)
    for (png_uint_32 y = 0; y < h; ++y) png_read_row(png, out->data.data() + row * y, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

// ---- JPEG --------------------------------------------------------------------------------------

struct JpegError {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

[[noreturn]] void jpeg_on_error(j_common_ptr c) {
  auto* e = reinterpret_cast<JpegError*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}

void jpeg_on_message(j_common_ptr, int) {}

// A progressive JPEG may hold thousands of tiny scans, each costing a pass over the whole image:
// more than 1000 is refused (libjpeg-turbo's own fuzzers stop at 500).
void jpeg_on_progress(j_common_ptr c) {
  if (c->is_decompressor && reinterpret_cast<j_decompress_ptr>(c)->input_scan_number > 1000) {
    auto* e = reinterpret_cast<JpegError*>(c->err);
    std::snprintf(e->message, sizeof e->message, "more than 1000 progressive scans");
    std::longjmp(e->jump, 1);
  }
}

bool decode_jpeg(const uint8_t* bytes, size_t size, DecodedImage* out, JpegError* err) {
  jpeg_decompress_struct cinfo;
  cinfo.err = jpeg_std_error(&err->manager);
  err->manager.error_exit = jpeg_on_error;
  err->manager.emit_message = jpeg_on_message;
  jpeg_progress_mgr progress{};
  progress.progress_monitor = jpeg_on_progress;
  if (setjmp(err->jump)) {
    jpeg_destroy_decompress(&cinfo);
    return false;
  }
  jpeg_create_decompress(&cinfo);
  cinfo.progress = &progress;
  cinfo.mem->max_memory_to_use = long(512) << 20;
  jpeg_mem_src(&cinfo, bytes, static_cast<unsigned long>(size));
  jpeg_read_header(&cinfo, TRUE);
  out->width = int(cinfo.image_width), out->height = int(cinfo.image_height);  // at most 65500
  if (!image_size_ok(cinfo.image_width, cinfo.image_height)) {  // reported by the caller
    jpeg_destroy_decompress(&cinfo);
    return false;
  }
  // Every 8×8 block of every component costs at least one bit (its DC code), so a JPEG expands at
  // most 64·8 output bytes per component bit, less with chroma subsampling: 4096:1 bounds them all.
  if (size_t(cinfo.image_width) * cinfo.image_height * size_t(cinfo.num_components) > kMaxJpegRatio * size + 4096) {
    std::snprintf(err->message, sizeof err->message, "%zu bytes cannot hold a %ux%u image (truncated)", size, unsigned(cinfo.image_width),
                  unsigned(cinfo.image_height));
    jpeg_destroy_decompress(&cinfo);
    return false;
  }
  if (cinfo.jpeg_color_space == JCS_CMYK || cinfo.jpeg_color_space == JCS_YCCK) {
    std::snprintf(err->message, sizeof err->message, "CMYK JPEG images are not supported");
    jpeg_destroy_decompress(&cinfo);
    return false;
  }
  cinfo.out_color_space = cinfo.num_components == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_start_decompress(&cinfo);
  out->width = int(cinfo.output_width), out->height = int(cinfo.output_height);
  out->channels = cinfo.output_components, out->bits = 8;
  const size_t row = size_t(out->width) * size_t(out->channels);
  out->data.assign(row * size_t(out->height), 0);
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW line = out->data.data() + row * cinfo.output_scanline;
    if (jpeg_read_scanlines(&cinfo, &line, 1) != 1) break;  // a suspending source cannot occur in memory
  }
  jpeg_destroy_decompress(&cinfo);  // not finish: trailing bytes after the image do not matter
  return true;
}

}  // namespace

DecodedImage decode_image(const uint8_t* bytes, size_t size, const std::string& name) {
  static constexpr uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  DecodedImage out;
  if (size >= 8 && std::memcmp(bytes, kPng, 8) == 0) {
    PngSource source{bytes, size, 0, {}};
    if (!decode_png(&source, &out)) {
      if (!source.message[0]) check_image_size(name, out.width, out.height);
      throw InputError(fmt::format("{}: PNG: {}", name, source.message));
    }
  } else if (size >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff) {
    JpegError err{};
    if (!decode_jpeg(bytes, size, &out, &err)) {
      if (!err.message[0]) check_image_size(name, out.width, out.height);
      throw InputError(fmt::format("{}: JPEG: {}", name, err.message));
    }
  } else {
    throw InputError(fmt::format("{}: not a PNG or JPEG image (unknown signature)", name));
  }
  return out;
}

}  // namespace facet
