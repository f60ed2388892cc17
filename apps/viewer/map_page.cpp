#include "map_page.hpp"

#include "arcik/io/atomic_file.hpp"
#include "arcik/io/scene_setup.hpp"
#include "scene_report.hpp"

namespace arcik::viewer {

void writeMapPage(const std::string& html, const std::string& map_json, const Scene& scene, const ThreeJs& three,
                  const std::string& title, const PageOptions& options) {
  nlohmann::json workspace;
  try {
    workspace = nlohmann::json::parse(map_json);
  } catch (const nlohmann::json::exception& e) {
    throw PageError("the map's data for the page " + html + " is not JSON (" + e.what() + ")");
  }
  nlohmann::json result = sceneGeometryJson(scene);
  result.erase("goal");  // a map has none; the page draws no goal marker
  result["program"] = "arcik_workspace";
  result["workspace"] = std::move(workspace);
  const SceneSetup setup = makeSceneSetup(scene);
  writeFileAtomically(html, pageHtml(pageData(std::move(result), scene, setup, options), three, title, mapPage()));
}

}  // namespace arcik::viewer
