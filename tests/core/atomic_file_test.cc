#include "core/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/error.h"
#include "test_data.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Names(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Runs `body` in a forked child whose files may not grow beyond `max_bytes` (RLIMIT_FSIZE, so a
// write past it fails with EFBIG as on a full disk; SIGXFSZ ignored), and returns the child's
// exit code: 0 when `body` threw an Error containing `expected`, 1 when it returned, 2 when it
// threw another message (printed).
int InChildWithFileLimit(rlim_t max_bytes, const std::string& expected,
                         const std::function<void()>& body) {
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit = {max_bytes, max_bytes};
    setrlimit(RLIMIT_FSIZE, &limit);
    int code = 1;
    try {
      body();
    } catch (const Error& e) {
      code = std::string(e.what()).find(expected) != std::string::npos ? 0 : 2;
      if (code) fprintf(stderr, "unexpected error: %s\n", e.what());
    }
    _exit(code);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

TEST(AtomicFile, WritesAndReplaces) {
  const std::string dir = testing::TempDir("atomic_file_write");
  WriteStringAtomically(dir + "/a.txt", "one");
  WriteStringAtomically(dir + "/a.txt", "two");
  EXPECT_EQ(Read(dir + "/a.txt"), "two");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, AFailingWriterLeavesTheOldFileAndNoTemporary) {
  const std::string dir = testing::TempDir("atomic_file_throw");
  WriteStringAtomically(dir + "/a.txt", "old");
  EXPECT_THROW(WriteFileAtomically(dir + "/a.txt",
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw Error("stop");
                                   }),
               Error);
  EXPECT_EQ(Read(dir + "/a.txt"), "old");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, AFullDiskIsAnErrorThatLeavesTheOldFileAndNoTemporary) {
  const std::string dir = testing::TempDir("atomic_file_full");
  WriteStringAtomically(dir + "/a.bin", "old");
  const std::string big(256 * 1024, 'x');  // beyond the limit, and beyond the stream's buffer
  EXPECT_EQ(InChildWithFileLimit(64 * 1024, dir + "/a.bin: cannot write the file (File too large)",
                                 [&] { WriteStringAtomically(dir + "/a.bin", big); }),
            0);
  EXPECT_EQ(Read(dir + "/a.bin"), "old");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"a.bin"});
  // Smaller than the stream's buffer: the failure shows only at the flush.
  EXPECT_EQ(
      InChildWithFileLimit(100, dir + "/a.bin: cannot write the file",
                           [&] { WriteStringAtomically(dir + "/a.bin", std::string(1000, 'y')); }),
      0);
  EXPECT_EQ(Read(dir + "/a.bin"), "old");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"a.bin"});
  // Under the limit it is written.
  EXPECT_EQ(
      InChildWithFileLimit(64 * 1024, "", [&] { WriteStringAtomically(dir + "/a.bin", "new"); }),
      1);
  EXPECT_EQ(Read(dir + "/a.bin"), "new");
}

TEST(AtomicFile, StaleTemporariesAreThoseOfProcessesGone) {
  // A child's pid, once it has exited and been reaped, names no process.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  const std::string gone = std::to_string(child), alive = std::to_string(getppid());
  EXPECT_TRUE(IsStaleTemporary(".000001.tmp" + gone + ".jpg"));
  EXPECT_TRUE(IsStaleTemporary(".meshes.tmp" + gone + ".meshes"));
  EXPECT_TRUE(IsStaleTemporary(".a.b.tmp" + gone));
  EXPECT_FALSE(IsStaleTemporary(".000001.tmp" + alive + ".jpg"));  // still writing
  EXPECT_FALSE(IsStaleTemporary(".000001.tmp" + std::to_string(getpid()) + ".jpg"));
  EXPECT_FALSE(IsStaleTemporary("000001.tmp" + gone + ".jpg"));  // not hidden: not ours
  EXPECT_FALSE(IsStaleTemporary(".000001.tmpx.jpg"));
  EXPECT_FALSE(IsStaleTemporary(".a.tmp" + gone + ".jpg.part"));
  EXPECT_EQ(TemporaryPathFor("d/000001.jpg"), "d/.000001.tmp" + std::to_string(getpid()) + ".jpg");

  const std::string dir = testing::TempDir("atomic_file_stale");
  fs::create_directories(dir + "/images/cam01");
  fs::create_directories(dir + "/a/b/c");
  for (const std::string& path :
       {dir + "/.report.tmp" + gone + ".json", dir + "/images/cam01/.000001.tmp" + gone + ".jpg",
        dir + "/images/cam01/.000002.tmp" + alive + ".jpg", dir + "/images/cam01/000001.jpg",
        dir + "/a/b/c/.deep.tmp" + gone + ".png"})
    std::ofstream(path) << "x";
  EXPECT_EQ(RemoveStaleTemporaries(dir), 2);
  EXPECT_EQ(Names(dir + "/images/cam01"),
            (std::vector<std::string>{".000002.tmp" + alive + ".jpg", "000001.jpg"}));
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"a", "images"}));
  EXPECT_TRUE(fs::exists(dir + "/a/b/c/.deep.tmp" + gone + ".png"));  // below the depth
  EXPECT_EQ(RemoveStaleTemporaries(dir + "/absent"), 0);
}

TEST(AtomicFile, CheckOutputFolder) {
  const std::string dir = testing::TempDir("atomic_file_check");
  CheckOutputFolder(dir);                  // exists
  CheckOutputFolder(dir + "/new/deep");    // to be created: its nearest existing parent is checked
  EXPECT_FALSE(fs::exists(dir + "/new"));  // and nothing is created yet
  EXPECT_EQ(Names(dir), std::vector<std::string>{});
  std::ofstream(dir + "/file") << "x";
  try {
    CheckOutputFolder(dir + "/file/out");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir + "/file/out: cannot create files in the output folder ("));
    EXPECT_THAT(e.what(), HasSubstr("is not a folder"));
  }
  if (geteuid() != 0) {  // root writes anywhere
    fs::create_directories(dir + "/read_only");
    chmod((dir + "/read_only").c_str(), 0555);
    try {
      CheckOutputFolder(dir + "/read_only/out");
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("/read_only/out: cannot create files in the output folder "
                                      "(Permission denied)"));
    }
    chmod((dir + "/read_only").c_str(), 0755);
  }
  // A full disk: the probe's byte does not fit.
  EXPECT_EQ(
      InChildWithFileLimit(0, dir + ": cannot create files in the output folder (File too large)",
                           [&] { CheckOutputFolder(dir); }),
      0);
  EXPECT_EQ(Names(dir), std::vector<std::string>{"file"});  // no probe left behind
}

}  // namespace
}  // namespace deepcap
