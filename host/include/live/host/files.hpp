// Reading input files and writing outputs so that a failure leaves nothing half-written.
#ifndef LIVE_HOST_FILES_HPP
#define LIVE_HOST_FILES_HPP

#include <filesystem>
#include <string>
#include <vector>

#include "live/host/result.hpp"

namespace live {

// The whole file, or an error naming it and saying why it cannot be read.
Result<std::string> read_text_file(const std::filesystem::path& file);

// A set of output files written under temporary names and renamed into place by commit(); what
// was not committed is removed when the set is destroyed, so an error leaves no partial output.
class OutputFiles {
 public:
  OutputFiles() = default;
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // Where to write `final_path` until commit(); creates its directory.
  Result<std::filesystem::path> add(const std::filesystem::path& final_path);
  Status commit();

 private:
  struct Entry {
    std::filesystem::path temporary;
    std::filesystem::path final_path;
  };
  std::vector<Entry> entries_;
  std::vector<std::filesystem::path> created_directories_;
  bool committed_ = false;
};

}  // namespace live

#endif  // LIVE_HOST_FILES_HPP
