// Atomic file replacement: every output goes to a temporary name and is renamed, so a reader
// (or a killed run) never sees half a file.
#pragma once
#include <functional>
#include <ostream>
#include <fstream>
#include <string>

namespace emdem {

// Writes `content` to path via a temporary file and rename().
void atomic_write(const std::string& path, const std::string& content);
// Same, with the content written by `fill` into the temporary file (no copy in memory).
void atomic_write(const std::string& path, const std::function<void(std::ostream&)>& fill);
// path becomes a second name of the file `target` (a hard link, or a copy where the file system
// has none), replacing whatever path named before in one rename.
void atomic_link(const std::string& target, const std::string& path);
// The whole file (bytes as they are) into `out`; false when it cannot be opened.
bool read_file(const std::string& path, std::string& out);
// An input file opened for reading: an error naming the path unless it is a regular file that
// opens (a folder, a FIFO or a device is refused before anything reads it).
std::ifstream open_input(const std::string& path, const std::string& what, const std::string& fix,
                         std::ios::openmode mode = std::ios::in);
// Appends one row with a single write(), so the file holds the row whole or not at all.
void append_row(const std::string& path, const std::string& row);

// One process's claim on an output folder for as long as the object lives: an flock on
// DIR/.emdem-lock, which the kernel drops when the process ends however it ends (a killed run
// leaves no stale claim). Two runs writing the same folder would interleave their series and
// overwrite each other's checkpoints.
class FolderLock {
 public:
  // Takes the claim, or throws an Error naming the folder and the process that holds it.
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  // The process id that holds dir's claim, 0 when no process does.
  static long holder(const std::string& dir);

 private:
  int fd_ = -1;
};

}  // namespace emdem
