#pragma once
// Handle files with regions: besides "index x y [z]" lines, a line may select vertices of the rest
// mesh by a box, a sphere or the boundary and fix them, move them rigidly, or name the region of
// interest outside which everything stays fixed. The grammar is in docs/handles.md.
#include <istream>
#include <string>

#include "sqe/handles.h"
#include "sqe/mesh.h"

namespace sqe {

/// Reads a handle file (explicit lines and region lines) for `rest`; handle positions have
/// rest.dimension() coordinates. Regions select rest vertices; `fixed` keeps them at their rest
/// positions, `moved` gives them the transformed rest positions, `roi R` fixes every vertex outside
/// R. Handles come in line order (a region's vertices by increasing index; the roi's fixed
/// vertices where its line is). Throws ParseError "FILE:LINE: ..." for malformed lines, bad or
/// non-finite numbers, the wrong number of coordinates, a region that selects no vertex or every
/// vertex, 'boundary loop K' out of range, or a vertex constrained by two lines (both named).
HandleSet read_handles(const std::string& path, const Mesh& rest);

/// As above with handle positions of `dimension` coordinates (pins of a surface: 2). Region lines
/// then need a mesh whose coordinates past `dimension` are all zero (a planar mesh in z = 0).
HandleSet read_handles(const std::string& path, const Mesh& rest, int dimension);

/// The parser behind read_handles: lines of `in`, `source` names them in messages
/// ("SOURCE:LINE: ...").
HandleSet parse_handles(std::istream& in, const std::string& source, const Mesh& rest, int dimension);

/// True when `word` starts a region line ("fixed", "moved", "roi").
bool is_region_keyword(const std::string& word);

}  // namespace sqe
