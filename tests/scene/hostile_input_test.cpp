// Hostile input (issue 18): every regression file in tests/data/fuzz/ gets its one-line error
// (expected.txt), and inputs that are not regular files are refused without blocking.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include "facet/bsdf/merl.h"
#include "facet/error.h"
#include "facet/file.h"
#include "facet/image/image.h"
#include "facet/image/texture.h"
#include "facet/render/job.h"
#include "facet/scene/load.h"
#include "support/files.h"

namespace facet {
namespace {

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(' '), e = s.find_last_not_of(' ');
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::string error_of(const std::string& loader, const std::string& path) {
  try {
    if (loader == "scene") load_scene(path);
    else read_image(path, true);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// fn must throw an InputError whose message contains `text`.
template <typename F>
void expect_error_containing(F&& fn, const std::string& text, const std::string& what) {
  try {
    fn();
    ADD_FAILURE() << what << ": no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(HostileInput, EveryRegressionFileGetsItsOneLineError) {
  const std::string dir = std::string(FACET_SOURCE_DIR) + "/tests/data/fuzz/";
  std::ifstream list(dir + "expected.txt");
  ASSERT_TRUE(list) << dir << "expected.txt";
  int cases = 0;
  for (std::string line; std::getline(list, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string file, loader, expect;
    std::getline(fields, file, '|'), std::getline(fields, loader, '|'), std::getline(fields, expect);
    file = trim(file), loader = trim(loader), expect = trim(expect);
    const std::string msg = error_of(loader, dir + file);
    EXPECT_NE(msg.find(expect), std::string::npos) << file << ": " << msg;
    EXPECT_NE(msg.find(file), std::string::npos) << file << ": the message does not name the file: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << file;
    ++cases;
  }
  EXPECT_GE(cases, 15);
}

TEST(HostileInput, OnlyRegularFilesAreRead) {
  const std::string d = test::temp_dir("hostile");
  const std::string fifo = d + "pipe.obj";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // A FIFO nobody writes to would block open() forever; a device would be read without end.
  for (const std::string& path : {fifo, std::string("/dev/zero")})
    expect_error_containing([&] { read_input_file(path, "OBJ file"); }, "not a regular file", path);
  EXPECT_THROW(load_scene(fifo), InputError);
  const std::string scene = test::write_text(d + "zero.json", R"({"shapes": [{"type": "obj", "file": "/dev/zero"}]})");
  EXPECT_NE(error_of("scene", scene).find("not a regular file"), std::string::npos) << error_of("scene", scene);
  EXPECT_THROW(MerlBrdf::load("/dev/zero"), InputError);
  EXPECT_THROW(read_image(fifo, true), InputError);
  // A size cap is checked before reading.
  const std::string big = test::write_text(d + "big.txt", std::string(2000, 'x'));
  expect_error_containing([&] { read_input_file(big, "test file", 1000); }, "2000 bytes", big);
  ::unlink(fifo.c_str());
}

// The nearest-filter lookup converted an out-of-range float coordinate to int (undefined; the
// sanitizer build checks float-cast-overflow); the bilinear one clamped.
TEST(HostileInput, FarTextureCoordinatesStayDefined) {
  Texture t;
  t.width = 2, t.height = 2;
  t.texels = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1};
  for (bool nearest : {true, false}) {
    t.nearest = nearest;
    for (Wrap w : {Wrap::repeat, Wrap::clamp_to_edge, Wrap::mirrored_repeat}) {
      t.wrap_s = t.wrap_t = w;
      const auto c = t.lookup({1e20f, -1e20f});
      for (float v : c) EXPECT_TRUE(v >= 0 && v <= 1);
    }
  }
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Outputs: a symlink is written through, a device or FIFO is refused (not replaced), an existing
// file keeps its mode, and temporaries of killed runs are cleaned up.
TEST(HostileInput, AtomicWritesRespectWhatIsThere) {
  const std::string d = test::temp_dir("outputs");
  const std::string target = test::write_text(d + "target.csv", "old");
  const std::string link = d + "link.csv";
  ::unlink(link.c_str());
  ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0);
  write_file_atomic(link, "new");
  struct stat st {};
  ASSERT_EQ(::lstat(link.c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode)) << "the link was replaced by a file";
  EXPECT_EQ(slurp(target), "new");

  ASSERT_EQ(::chmod(target.c_str(), 0600), 0);
  write_file_atomic(target, "newer");
  ASSERT_EQ(::stat(target.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);

  const std::string fifo = d + "out.fifo";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {fifo, std::string("/dev/null")}) {
    expect_error_containing([&] { write_file_atomic(path, "x"); }, "not a regular file", path);
    ASSERT_EQ(::stat(path.c_str(), &st), 0);
    EXPECT_FALSE(S_ISREG(st.st_mode)) << path << " was replaced";
  }

  // A temporary named after a process that no longer exists goes; one of a live process stays.
  const std::string stale = test::write_text(d + ".target.csv.facet-tmp-999999999-0", "x");
  const std::string live = test::write_text(d + ".target.csv.facet-tmp-" + std::to_string(getpid()) + "-99", "x");
  write_file_atomic(target, "newest");
  EXPECT_NE(::access(stale.c_str(), F_OK), 0);
  EXPECT_EQ(::access(live.c_str(), F_OK), 0);
  ::unlink(live.c_str());
  ::unlink(fifo.c_str());
}

// A render's PNG and EXR carry the same run id (the PNG, written last, in a tEXt chunk); options
// that are NaN are refused, not taken.
TEST(HostileInput, RenderPairsAndOptions) {
  const std::string d = test::temp_dir("pair");
  RenderJob job;
  job.out = d + "pair.png";
  job.width = 8, job.height = 6, job.spp = 1;
  const RenderJobResult r = run_render_job(job, prepare(job));
  ASSERT_EQ(r.written.size(), 2u);
  const std::string png = slurp(d + "pair.png"), exr = slurp(d + "pair.exr");
  const size_t at = png.find("tEXtfacet:runId");
  ASSERT_NE(at, std::string::npos);
  ASSERT_GE(at, 4u);
  const auto byte = [&](size_t i) { return uint32_t(static_cast<unsigned char>(png[i])); };
  const uint32_t length = byte(at - 4) << 24 | byte(at - 3) << 16 | byte(at - 2) << 8 | byte(at - 1);
  const std::string id = png.substr(at + 16, length - 12);  // after "facet:runId" and its NUL
  EXPECT_GT(id.size(), 3u);
  EXPECT_NE(exr.find("facet:runId"), std::string::npos);
  EXPECT_NE(exr.find(id), std::string::npos) << id;
  EXPECT_NO_THROW(read_image(d + "pair.png", true));

  RenderJob bad = job;
  bad.exposure = std::nanf("");
  EXPECT_THROW(prepare(bad), InputError);
  bad = job;
  bad.film_limit_bytes = std::nan("");
  EXPECT_THROW(prepare(bad), InputError);
}

TEST(HostileInput, MessagesStayOnOneLine) {
  const InputError e("a\nb\rc" + std::string(1, '\0') + "d" + std::string(5000, 'x'));
  const std::string msg = e.what();
  EXPECT_EQ(msg.substr(0, 7), "a?b?c?d");
  EXPECT_LE(msg.size(), 2003u);
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace facet
