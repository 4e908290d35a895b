// Paths to test data. Tests that need ../shared or assimp-testmodels skip with a message when
// they are absent.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

namespace deepcap::testing {

inline std::string SharedPath(const std::string& relative) {
  return std::string(DEEPCAP_SHARED_DIR) + "/" + relative;
}
inline std::string DdcPath(const std::string& relative) {
  return SharedPath("data/ddc/" + relative);
}
inline std::string AssimpModelPath(const std::string& relative) {
  return std::string(DEEPCAP_ASSIMP_MODELS) + "/" + relative;
}
inline std::string SourcePath(const std::string& relative) {
  return std::string(DEEPCAP_SOURCE_DIR) + "/" + relative;
}

// A fresh temporary directory for a test's outputs, private to this process: ctest runs the
// tests of one program as parallel processes.
inline std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("deepcap_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace deepcap::testing

#define DEEPCAP_REQUIRE_FILE(path)                                                         \
  do {                                                                                     \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "test data not found: " << (path); \
  } while (0)
