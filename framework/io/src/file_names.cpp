#include "sqe/io/file_names.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace sqe {

std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string file_name_part(const std::string& text) {
  std::string name;
  for (char c : text) {
    if (c == '=') continue;
    const bool kept = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
                      c == '+' || c == '-';
    name.push_back(kept ? c : '_');
  }
  return name;
}

}  // namespace sqe
