#pragma once
// The files of the editing page, built into the library (editor_assets.S.in): the page, its
// script and style, three.js and its orbit controls (from Debian's libjs-three at build time).
#include <cstddef>
#include <string>

namespace sqe::editor {

struct Asset {
  const char* data;
  size_t size;
  const char* content_type;
};

/// The asset served as /static/NAME (index.html as /), or null.
const Asset* find_asset(const std::string& name);

}  // namespace sqe::editor
