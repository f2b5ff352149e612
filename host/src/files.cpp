#include "live/host/files.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace live {

namespace fs = std::filesystem;

Result<std::string> read_text_file(const fs::path& file) {
  std::error_code error;
  if (!fs::exists(file, error)) return Error{file.string() + ": no such file"};
  if (!fs::is_regular_file(file, error)) return Error{file.string() + ": not a regular file"};
  std::ifstream stream(file, std::ios::binary);
  if (!stream) return Error{file.string() + ": cannot be read: " + std::strerror(errno)};
  std::ostringstream text;
  text << stream.rdbuf();
  if (stream.bad()) return Error{file.string() + ": reading failed"};
  return text.str();
}

OutputFiles::~OutputFiles() {
  if (committed_) return;
  std::error_code error;
  for (const Entry& entry : entries_)
    fs::remove(entry.temporary, error);
  // Directories made for these outputs go too, when nothing else was put in them.
  for (auto it = created_directories_.rbegin(); it != created_directories_.rend(); ++it) {
    if (fs::is_empty(*it, error)) fs::remove(*it, error);
  }
}

Result<fs::path> OutputFiles::add(const fs::path& final_path) {
  std::error_code error;
  const fs::path directory =
      final_path.has_parent_path() ? final_path.parent_path() : fs::path(".");
  if (!fs::exists(directory, error)) {
    // Remember each level created, to remove them if the run fails.
    std::vector<fs::path> missing;
    for (fs::path p = directory; !p.empty() && !fs::exists(p, error); p = p.parent_path()) {
      missing.push_back(p);
      if (p == p.parent_path()) break;
    }
    if (!fs::create_directories(directory, error) && error) {
      return Error{directory.string() + ": cannot create the directory: " + error.message()};
    }
    created_directories_.insert(created_directories_.end(), missing.rbegin(), missing.rend());
  } else if (!fs::is_directory(directory, error)) {
    return Error{directory.string() + ": not a directory"};
  }
  if (fs::is_directory(final_path, error)) {
    return Error{final_path.string() + ": is a directory, expected a file name"};
  }
  fs::path temporary = final_path;
  temporary += ".tmp-" + std::to_string(::getpid());
  entries_.push_back(Entry{temporary, final_path});
  return temporary;
}

Status OutputFiles::commit() {
  for (const Entry& entry : entries_) {
    std::error_code error;
    fs::rename(entry.temporary, entry.final_path, error);
    if (error) {
      return Error{entry.final_path.string() + ": cannot be written: " + error.message()};
    }
  }
  committed_ = true;
  return success();
}

}  // namespace live
