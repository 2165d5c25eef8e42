// Output files under a full disk, simulated by a file-size limit (RLIMIT_FSIZE, with SIGXFSZ
// ignored so that a write past it fails with EFBIG as a full disk's does with ENOSPC): a series
// row is whole or absent, and an atomic write leaves the previous file and no temporary one.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "emdem/core/error.hpp"
#include "emdem/util/files.hpp"

namespace fs = std::filesystem;
using namespace emdem;

namespace {

// The file-size limit set to `bytes` for the life of the object.
class SizeLimit {
 public:
  explicit SizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &old_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit r = old_;
    r.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &r);
  }
  ~SizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST(Files, ARowThatDoesNotFitIsNotWrittenAtAll) {
  const fs::path dir = fs::temp_directory_path() / "emdem_tests" / "files_full";
  fs::create_directories(dir);
  const fs::path series = dir / "series.csv";
  const std::string head = "time_s,step\n" + std::string(4000, 'a') + "\n";
  std::ofstream(series, std::ios::binary) << head;
  const std::string row = std::string(200, 'b') + "\n";
  {
    SizeLimit limit(head.size() + 100);  // room for half the row
    EXPECT_THROW(append_row(series.string(), row), Error);
    append_row(series.string(), "c\n");  // what fits still goes in
  }
  EXPECT_EQ(slurp(series), head + "c\n");
}

TEST(Files, AnAtomicWriteThatFailsKeepsTheOldFile) {
  const fs::path dir = fs::temp_directory_path() / "emdem_tests" / "files_full";
  fs::create_directories(dir);
  const fs::path out = dir / "snapshot.vtp";
  atomic_write(out.string(), std::string("old"));
  {
    SizeLimit limit(1000);
    try {
      atomic_write(out.string(), std::string(100000, 'x'));
      ADD_FAILURE() << "a write past the limit did not fail";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("previous version of the file is kept"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(slurp(out), "old");
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
}

// A folder claimed by one FolderLock refuses a second claim, naming the holder, until the first
// is released; the refused claim leaves the first in place.
TEST(Files, AFolderLockRefusesASecondClaimUntilReleased) {
  const fs::path dir = fs::temp_directory_path() / ("emdem_lock_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_EQ(FolderLock::holder(dir.string()), 0);
  {
    const FolderLock first(dir.string());
    EXPECT_EQ(FolderLock::holder(dir.string()), ::getpid());
    try {
      const FolderLock second(dir.string());
      ADD_FAILURE() << "a second claim on a held folder was taken";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("another emdem process (pid " + std::to_string(::getpid()) + ") writes this folder"),
                std::string::npos) << what;
      EXPECT_NE(what.find(dir.string()), std::string::npos) << what;
    }
    EXPECT_EQ(FolderLock::holder(dir.string()), ::getpid());
  }
  EXPECT_EQ(FolderLock::holder(dir.string()), 0);
  const FolderLock again(dir.string());
  EXPECT_EQ(FolderLock::holder(dir.string()), ::getpid());
}
