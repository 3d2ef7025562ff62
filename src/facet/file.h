// facet/file.h — whole-file output that is never half-written.
//
//   write_file_atomic(path, bytes)   writes to ".<name>.facet-tmp-<pid>-<n>" beside the target, then
//                                    renames it over the target, so a reader sees the old file or
//                                    the complete new one. A symlink is written through; a target
//                                    that exists and is not a regular file is refused; an existing
//                                    file keeps its mode; temporaries of runs that were killed are
//                                    removed. Throws InputError naming the path when it cannot
//   lower_extension(path)            ".png" for "a/B.PNG": the extension, lower case, with its dot
//   read_input_file(path, what, max) the bytes of an input file: only a regular file is opened
//                                    (O_NONBLOCK, so a FIFO never blocks; fstat confirms it), and
//                                    one larger than `max` bytes is refused before it is read;
//                                    InputError "PATH: ..." naming `what` otherwise
//   kMaxInputBytes, kMaxTextBytes    the caps: 2 GiB for binary data, 256 MiB for text formats
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace facet {

inline constexpr size_t kMaxInputBytes = size_t(2) << 30;
inline constexpr size_t kMaxTextBytes = size_t(256) << 20;

std::string read_input_file(const std::string& path, std::string_view what, size_t max_bytes = kMaxInputBytes);

void write_file_atomic(const std::string& path, std::string_view bytes);
// Before long work whose result goes to `path`: throws the InputError write_file_atomic would
// ("cannot write: ..."), now, when its directory is missing or not writable.
void check_writable_destination(const std::string& path);
std::string lower_extension(const std::string& path);

}  // namespace facet
