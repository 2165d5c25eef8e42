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
// The whole file (bytes as they are) into `out`; false when it cannot be opened.
bool read_file(const std::string& path, std::string& out);
// An input file opened for reading: an error naming the path unless it is a regular file that
// opens (a folder, a FIFO or a device is refused before anything reads it).
std::ifstream open_input(const std::string& path, const std::string& what, const std::string& fix,
                         std::ios::openmode mode = std::ios::in);
// Appends one row with a single write(), so the file holds the row whole or not at all.
void append_row(const std::string& path, const std::string& row);

}  // namespace emdem
