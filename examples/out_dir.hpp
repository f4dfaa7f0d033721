// The command line of the model-drawing examples: an optional `--out DIR` (default out/).
#pragma once

#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

namespace motif::examples {

/// The output folder, created; nothing (after printing the usage) for any other argument.
inline std::optional<std::filesystem::path> out_dir(int argc, char** argv, const char* program) {
  std::filesystem::path out = "out";
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::cerr << "usage: " << program << " [--out DIR]\n";
      return std::nullopt;
    }
  }
  std::filesystem::create_directories(out);
  return out;
}

}  // namespace motif::examples
