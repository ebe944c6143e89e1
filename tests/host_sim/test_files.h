// Input files for host_sim tests, written under the build tree (one folder per suite).
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace glidepath::host {

// Writes `text` to GLIDEPATH_BINARY_DIR/folder/name, replacing what was there; returns its path.
inline std::string WriteTestFile(const std::string& folder, const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::path(GLIDEPATH_BINARY_DIR) / folder;
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / name;
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  return file.string();
}

}  // namespace glidepath::host
