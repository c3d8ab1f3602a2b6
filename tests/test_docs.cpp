// Every code block in docs/ that names its source (<!-- snippet: FILE#NAME -->) is the region
// between "// [snippet:NAME]" and "// [/snippet:NAME]" of that compiled file, so docs cannot rot.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace {

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string source_region(const std::string& path, const std::string& name) {
  const auto lines = lines_of(path);
  std::string region;
  bool inside = false;
  for (const auto& line : lines) {
    if (line.find("// [/snippet:" + name + "]") != std::string::npos) return region;
    if (inside) region += line + "\n";
    if (line.find("// [snippet:" + name + "]") != std::string::npos) inside = true;
  }
  return "(snippet " + name + " not found in " + path + ")";
}

TEST(Docs, SnippetsMatchTheirSources) {
  const std::string root = SQE_SOURCE_DIR;
  int checked = 0;
  std::vector<std::filesystem::path> pages{root + "/README.md"};
  for (const auto& entry : std::filesystem::directory_iterator(root + "/docs"))
    if (entry.path().extension() == ".md") pages.push_back(entry.path());
  for (const auto& page : pages) {
    const std::filesystem::directory_entry entry(page);
    const auto lines = lines_of(entry.path().string());
    for (size_t i = 0; i < lines.size(); ++i) {
      const std::string marker = "<!-- snippet: ";
      if (lines[i].rfind(marker, 0) != 0) continue;
      const std::string reference = lines[i].substr(marker.size(), lines[i].find(" -->") - marker.size());
      const auto hash = reference.find('#');
      ASSERT_NE(hash, std::string::npos) << entry.path() << ":" << i + 1;
      ASSERT_LT(i + 1, lines.size());
      ASSERT_EQ(lines[i + 1], "```cpp") << entry.path() << ":" << i + 2;
      std::string block;
      size_t j = i + 2;
      for (; j < lines.size() && lines[j] != "```"; ++j) block += lines[j] + "\n";
      EXPECT_EQ(block, source_region(root + "/" + reference.substr(0, hash), reference.substr(hash + 1)))
          << entry.path() << ":" << i + 1 << " quotes " << reference;
      ++checked;
    }
  }
  EXPECT_GE(checked, 3);
}

}  // namespace
