#pragma once
// A scratch directory of the suite for files a test writes (FLEXCOND_TEST_WORK_DIR/<name>).
#include <filesystem>
#include <string>

namespace flexcond::test {

inline std::string work_dir(const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(FLEXCOND_TEST_WORK_DIR) / name;
  std::filesystem::create_directories(d);
  return d.string();
}

}  // namespace flexcond::test
