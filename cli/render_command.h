#pragma once
// `sqe render`: a figure of several results of one rest mesh (also drawn by `sqe demo`).
#include <string>
#include <vector>

#include "figure_options.h"
#include "run_options.h"

namespace sqe::cli {

struct RenderRequest {
  std::string out_path;                   // .png or .svg (one panel per result), or .glb (one result)
  std::vector<std::string> result_paths;  // one panel each
  std::string rest_path;
  std::string handles_path;  // empty: no handles marked
  std::string titles;        // comma-separated; missing ones: the file names
  std::string energy;  // NAME[:key=value,...]; empty: the mesh kind's default (asap planar, arap surfaces and tets)
  std::string field = "energy";  // the colour: energy (--energy's density), isometric or conformal distortion
  FigureRequest figure;          // size, resolution, font, clipping, --view, --rest-outline
  // The subcommand and its line of --help (DeclaredCommand).
  static constexpr const char* command = "render";
  static constexpr const char* summary = "draw results of one rest mesh side by side";
};

/// Declares render's options bound to `request`.
void bind_render_options(RunOptions& options, RenderRequest& request);

/// Draws the figure; returns the summary line. Throws sqe::Error for bad input.
std::string render_results(const RenderRequest& request);

}  // namespace sqe::cli
