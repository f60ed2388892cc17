// The page of a workspace map (arcik.workspace_page, docs/workspace.md "The interactive page"):
// three.js found and read as the viewer's programs do ($ARCIK_THREE_DIR, else Debian's
// libjs-three; docs/errors.md E90), the page made by the viewer (apps/viewer/map_page.hpp) and
// written atomically.

#include <memory>
#include <string>

#include "arcik/errors.hpp"
#include "arcik/io/scene.hpp"
#include "common.hpp"
#include "viewer/map_page.hpp"

namespace arcik::python {

namespace {

// The viewer's PageError (a std::runtime_error) as arcik.Error, like the library's errors.
template <class F>
auto pageCall(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const viewer::PageError& e) {
    throw Error(e.what());
  }
}

void writeMap(const std::string& path, const std::string& map_json, const Scene& scene, const std::string& title,
              std::size_t max_mesh_triangles) {
  pageCall([&] {
    viewer::PageOptions options;
    options.max_mesh_triangles = max_mesh_triangles;
    viewer::writeMapPage(path, map_json, scene, viewer::readThreeJs(), title, options);
  });
}

}  // namespace

void bindViewer(py::module_& m) {
  using namespace pybind11::literals;
  m.def("three_js_dir", &viewer::threeJsDir,
        "Where the pages read three.js from: $ARCIK_THREE_DIR when set, else /usr/share/javascript/three "
        "(Debian's libjs-three).");
  m.def("check_three_js", [] { pageCall([] { viewer::readThreeJs(); }); },
        "Raises arcik.Error naming the missing file and the package when the pages cannot read three.js "
        "(docs/errors.md E90); returns None otherwise.");
  const char* doc =
      "Writes the interactive page of a workspace map: map_json is the page's 'workspace' block "
      "(arcik.workspace_page.page_data as JSON), drawn with the scene's obstacles (meshes above "
      "max_mesh_triangles decimated for display) and its robot at the start, or a robot alone at q = 0. "
      "Written atomically. Raises arcik.Error without three.js (E90), OutputPathError for a path that "
      "cannot be written.";
  m.def("write_map_page",
        [](const std::string& path, const std::string& map_json, const Scene& scene, const std::string& title,
           std::size_t max_mesh_triangles) { writeMap(path, map_json, scene, title, max_mesh_triangles); },
        "path"_a, "map_json"_a, "scene"_a, "title"_a, "max_mesh_triangles"_a = 200000, doc);
  m.def("write_map_page",
        [](const std::string& path, const std::string& map_json, const Robot& robot, const std::string& title,
           std::size_t max_mesh_triangles) {
          Scene scene(robot);
          scene.path = robot.name();
          scene.start = Eigen::VectorXd::Zero(robot.numVariables());
          writeMap(path, map_json, scene, title, max_mesh_triangles);
        },
        "path"_a, "map_json"_a, "robot"_a, "title"_a, "max_mesh_triangles"_a = 200000, doc);
}

}  // namespace arcik::python
