// The tests' main: each test process gets its own temporary directory.
//
// CTest runs every test case as its own process, several at once, and many tests write fixture
// files under testing::TempDir(). With one shared directory, two tests that write (or clear) the
// same name race: one test's fixture vanished under another (ObjScene.BadFilesAreRefused failed
// in CI that way). GoogleTest reads TEST_TMPDIR on each TempDir() call, so pointing it at a
// directory named by the process id gives every test its own files. The directory is removed when
// every test in the process passed and kept for inspection when one failed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const char* base = std::getenv("TEST_TMPDIR");
  std::error_code ec;
  const fs::path root = base && *base ? fs::path(base) : fs::temp_directory_path(ec);
  const fs::path dir = root / ("facet-test-" + std::to_string(::getpid()));
  fs::remove_all(dir, ec);
  fs::create_directories(dir, ec);
  if (!ec) ::setenv("TEST_TMPDIR", (dir.string() + "/").c_str(), 1);
  testing::InitGoogleTest(&argc, argv);
  const int rc = RUN_ALL_TESTS();
  if (rc == 0) fs::remove_all(dir, ec);
  return rc;
}
