// render / render_panels / write_gltf: the program's figures (PNG, SVG) and binary glTF of a
// result (sqe/render), with one value per element as the colour; tet meshes are drawn as their
// boundary surface, each face taking its tet's value.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include "array_checks.h"
#include "array_like.h"
#include "bindings.h"
#include "mesh_arrays.h"
#include "sqe/errors.h"
#include "sqe/mesh_validation.h"
#include "sqe/render/gltf.h"
#include "sqe/render/render.h"

namespace sqe::python {
namespace {

/// The drawing options every figure call takes.
struct FigureOptions {
  int width = 420, height = 420;
  std::string colorbar_label = "energy density";
  std::optional<double> low, high;
  bool edges = true;
  std::variant<std::string, std::pair<double, double>> view = std::string("default");
};

RenderOptions render_options(const FigureOptions& f) {
  RenderOptions o;
  if (f.width < 16 || f.height < 16 || f.width > 8192 || f.height > 8192)
    throw InvalidArgument("width and height must be in [16, 8192] pixels, got " + std::to_string(f.width) + " x " +
                          std::to_string(f.height));
  o.panel_width = f.width;
  o.panel_height = f.height;
  o.colorbar_label = f.colorbar_label;
  if (f.low) o.low = *f.low;
  if (f.high) o.high = *f.high;
  if (f.low && f.high && !(*f.high > *f.low)) throw InvalidArgument("high must be greater than low");
  o.draw_edges = f.edges;
  if (const auto* angles = std::get_if<std::pair<double, double>>(&f.view)) {
    o.azimuth_degrees = angles->first;
    o.elevation_degrees = angles->second;
  } else {
    const std::string& word = std::get<std::string>(f.view);
    if (word == "auto") o.principal_axes = true;
    else if (word != "default")
      throw InvalidArgument("view must be 'default', 'auto' or (azimuth, elevation) in degrees, got '" + word + "'");
  }
  return o;
}

/// One panel from arrays: V (N, 2 or 3), F (T, 3 or 4), values (T,) or None, vertex and element
/// index lists.
RenderPanel panel_of(const py::handle& V, const py::handle& F, const py::handle& values, const std::string& title,
                     const py::handle& handles, const py::handle& flipped) {
  const Mesh mesh = deformable_mesh_from_arrays(V, F);
  Eigen::VectorXd field;
  if (!values.is_none()) {
    const auto array = real_array(values, "values", "(T,) with T = " + std::to_string(mesh.element_count()),
                                  {mesh.element_count()});
    field = Eigen::Map<const Eigen::VectorXd>(array.data(), array.size());
  }
  const std::vector<Index> marked =
      handles.is_none() ? std::vector<Index>{} : index_vector(handles, "handles", "(H,)", -1, mesh.vertex_count());
  const std::vector<Index> bad =
      flipped.is_none() ? std::vector<Index>{} : index_vector(flipped, "flipped", "(K,)", -1, mesh.element_count());
  return element_panel(title, mesh, field, bad, marked);
}

void write_figure(const std::filesystem::path& path, const std::vector<RenderPanel>& panels, const FigureOptions& f) {
  const RenderOptions options = render_options(f);
  check_image_format(path.string());
  check_figure_size(path.string(), static_cast<long long>(panels.size()), options);
  py::gil_scoped_release unlocked;
  render_panels(path.string(), panels, options);
}

}  // namespace

void bind_render(py::module_& m) {
  const char* options_doc =
      "width, height: pixels per panel; colorbar_label; low, high: the colour scale (None: 0 and the 99th\n"
      "percentile of all values); edges: draw triangle edges; view (surfaces and tets): 'default' (azimuth\n"
      "30, elevation 20 degrees), 'auto' (the first panel's principal axes, then turned as the default) or\n"
      "(azimuth, elevation) in degrees. Written atomically; raises sqe.InvalidArgument for an extension other\n"
      "than .png or .svg, shapes that do not match.";
  m.def(
      "render",
      [](const std::filesystem::path& path, const ArrayLike& V, const ArrayLike& F, const OptionalArrayLike& values,
         const std::string& title, const OptionalArrayLike& handles, const OptionalArrayLike& flipped, int width,
         int height, const std::string& colorbar_label, const std::optional<double>& low,
         const std::optional<double>& high, bool edges, const std::variant<std::string, std::pair<double, double>>& view) {
        const FigureOptions f{width, height, colorbar_label, low, high, edges, view};
        write_figure(path, {panel_of(V, F, values, title, handles, flipped)}, f);
      },
      py::arg("path"), py::arg("V"), py::arg("F"), py::arg("values") = py::none(), py::arg("title") = "",
      py::arg("handles") = py::none(), py::arg("flipped") = py::none(), py::arg("width") = 420,
      py::arg("height") = 420, py::arg("colorbar_label") = "energy density", py::arg("low") = py::none(),
      py::arg("high") = py::none(), py::arg("edges") = true, py::arg("view") = "default",
      (std::string("A figure of one mesh as the program draws it, .png or .svg. V: (N, 2 or 3) in the drawn pose, F:\n"
                   "(T, 3) triangles (planar when z = 0, else shaded) or (T, 4) tets (their boundary, shaded); values:\n"
                   "(T,) per element (the colour, viridis; None: grey); handles: vertices marked; flipped: elements\n"
                   "outlined (e.g. report['flipped']). ") + options_doc)
          .c_str());
  m.def(
      "render_panels",
      [](const std::filesystem::path& path, const std::vector<py::dict>& panels, int width, int height,
         const std::string& colorbar_label, const std::optional<double>& low, const std::optional<double>& high,
         bool edges, const std::variant<std::string, std::pair<double, double>>& view) {
        if (panels.empty()) throw InvalidArgument("panels is empty: give at least one dict with V and F");
        std::vector<RenderPanel> drawn;
        for (size_t i = 0; i < panels.size(); ++i) {
          const py::dict& p = panels[i];
          for (const auto& item : p) {
            const std::string key = py::str(item.first);
            if (key != "V" && key != "F" && key != "values" && key != "title" && key != "handles" && key != "flipped")
              throw InvalidArgument("panels[" + std::to_string(i) + "]: unknown key '" + key +
                                    "' (keys: V, F, values, title, handles, flipped)");
          }
          if (!p.contains("V") || !p.contains("F"))
            throw InvalidArgument("panels[" + std::to_string(i) + "] needs V and F");
          auto get = [&](const char* key) -> py::object { return p.contains(key) ? py::object(p[key]) : py::none(); };
          const std::string title = p.contains("title") ? py::str(p["title"]).cast<std::string>() : "";
          drawn.push_back(panel_of(p["V"], p["F"], get("values"), title, get("handles"), get("flipped")));
        }
        write_figure(path, drawn, FigureOptions{width, height, colorbar_label, low, high, edges, view});
      },
      py::arg("path"), py::arg("panels"), py::arg("width") = 420, py::arg("height") = 420,
      py::arg("colorbar_label") = "energy density", py::arg("low") = py::none(), py::arg("high") = py::none(),
      py::arg("edges") = true, py::arg("view") = "default",
      (std::string("Several panels side by side with one colour scale (the program's `render`, `deform --png`).\n"
                   "panels: dicts with V, F and optionally values, title, handles, flipped, as render() takes them.\n") +
       options_doc)
          .c_str());
  m.def(
      "write_gltf",
      [](const std::filesystem::path& path, const ArrayLike& V, const ArrayLike& F, const OptionalArrayLike& values,
         const OptionalArrayLike& flipped, const std::optional<double>& low, const std::optional<double>& high) {
        const RenderPanel panel = panel_of(V, F, values, "", py::none(), flipped);
        GltfOptions options;
        if (low) options.low = *low;
        if (high) options.high = *high;
        py::gil_scoped_release unlocked;
        write_gltf(path.string(), panel.mesh, panel.values, panel.flipped, options);
      },
      py::arg("path"), py::arg("V"), py::arg("F"), py::arg("values") = py::none(), py::arg("flipped") = py::none(),
      py::arg("low") = py::none(), py::arg("high") = py::none(),
      "Binary glTF 2.0 (.glb) of a mesh for browser viewers and Blender: positions, flat normals and the\n"
      "per-element values (T,) as vertex colours (viridis; low, high as render's), flipped elements red.\n"
      "Tets (F of shape (T, 4)): the boundary surface, each face its tet's value. Written atomically.");
}

}  // namespace sqe::python
