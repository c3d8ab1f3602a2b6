#include "editor_assets.h"

#include <cstring>

#define SQE_DECLARE_ASSET(name) extern "C" const char sqe_editor_asset_##name[], sqe_editor_asset_##name##_end[];
SQE_DECLARE_ASSET(index_html)
SQE_DECLARE_ASSET(editor_js)
SQE_DECLARE_ASSET(editor_css)
SQE_DECLARE_ASSET(three_js)
SQE_DECLARE_ASSET(orbit_controls_js)

namespace sqe::editor {
namespace {

struct NamedAsset {
  const char* name;
  Asset asset;
};

#define SQE_ASSET(file, name, type) \
  {file, {sqe_editor_asset_##name, static_cast<size_t>(sqe_editor_asset_##name##_end - sqe_editor_asset_##name), type}}

const NamedAsset kAssets[] = {
    SQE_ASSET("index.html", index_html, "text/html; charset=utf-8"),
    SQE_ASSET("editor.js", editor_js, "text/javascript; charset=utf-8"),
    SQE_ASSET("editor.css", editor_css, "text/css; charset=utf-8"),
    SQE_ASSET("three.min.js", three_js, "text/javascript; charset=utf-8"),
    SQE_ASSET("OrbitControls.js", orbit_controls_js, "text/javascript; charset=utf-8"),
};

}  // namespace

const Asset* find_asset(const std::string& name) {
  for (const NamedAsset& a : kAssets)
    if (name == a.name) return &a.asset;
  return nullptr;
}

}  // namespace sqe::editor
