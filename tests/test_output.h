// patchlight — tests: a fresh, empty folder under the build tree's test output folder
// (PATCHLIGHT_TEST_OUTPUT_DIR, set by tests/CMakeLists.txt) for tests that write files.
#pragma once

#include <filesystem>
#include <string>

namespace patchlight::test {

/// PATCHLIGHT_TEST_OUTPUT_DIR/name, removed with its contents if it existed, then created.
inline std::filesystem::path FreshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(PATCHLIGHT_TEST_OUTPUT_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace patchlight::test
