// facet/file.h — whole-file output that is never half-written.
//
//   write_file_atomic(path, bytes)   writes to "<path>.tmp-<pid>" then renames it over path, so a
//                                    reader sees the old file or the complete new one; throws
//                                    InputError naming the path when it cannot
//   lower_extension(path)            ".png" for "a/B.PNG": the extension, lower case, with its dot
#pragma once

#include <string>
#include <string_view>

namespace facet {

void write_file_atomic(const std::string& path, std::string_view bytes);
std::string lower_extension(const std::string& path);

}  // namespace facet
