#pragma once
// The interactive 3D page of a workspace map (docs/workspace.md "The interactive page"): the
// viewer's template and shared script (scene_page.hpp) with the map's own panel and script. The
// map's cells arrive as a JSON block (made by arcik.workspace_page in Python); the scene's
// obstacles (meshes decimated for display) and the robot at its start are added here.

#include <string>

#include "arcik/io/scene.hpp"
#include "scene_page.hpp"

namespace arcik::viewer {

// Writes the page of `map_json` (the "workspace" block) for `scene` (for a robot alone:
// Scene(robot) with its start) to `html` atomically, complete or not at all. `three`:
// readThreeJs(). Throws PageError when map_json is not JSON.
void writeMapPage(const std::string& html, const std::string& map_json, const Scene& scene, const ThreeJs& three,
                  const std::string& title, const PageOptions& options = {});

}  // namespace arcik::viewer
