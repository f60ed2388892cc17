#pragma once
// The interactive 3D page of a plan_scene result (docs/viewer.md): one self-contained HTML file
// that embeds the result JSON, what the display needs beyond it (every waypoint's backbone,
// frames, tendons, capsules and clearance, computed by the library), three.js and the viewer's
// own script, so that it works offline from disk. Presentation only, beside the JSON writer
// (scene_report.hpp); kept out of the library because it needs nlohmann_json.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "arcik/io/scene.hpp"
#include "arcik/io/scene_setup.hpp"

namespace arcik::viewer {

// The page could not be made: three.js is missing or unreadable (docs/errors.md E90), or the
// result JSON it is made from cannot be read (E91). A run-time failure: the programs exit 1.
struct PageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PageOptions {
  std::string title;                          // the page's title ("" : the scene's file name)
  std::size_t max_runs = 2000;                // run records drawn; more are left out, the page says so
  std::size_t max_mesh_triangles = 200000;    // per mesh, for display; larger meshes are decimated
  int samples_per_section = 16;               // backbone points per section of every waypoint
};

// Where three.js is read from: $ARCIK_THREE_DIR when set, else Debian's libjs-three
// (/usr/share/javascript/three): build/three.min.js and examples/js/controls/OrbitControls.js.
std::string threeJsDir();
// Reads both files; throws PageError (E90) naming the missing file and the package.
struct ThreeJs {
  std::string core, orbit_controls;
};
ThreeJs readThreeJs();

// Vertex clustering on a uniform grid, the grid refined as long as the result stays within
// `max_triangles` (Rossignac & Borrel 1993): vertices in one cell merge at their mean;
// triangles that collapse or repeat are dropped. A mesh within the budget is returned as is.
TriangleMesh decimateMesh(const TriangleMesh& mesh, std::size_t max_triangles);

// The page's data block: `result` (the JSON plan_scene wrote) with its run records cut to
// max_runs and its meshes decimated (each such obstacle says so in "display"), and "viewer":
// per waypoint of the motion its backbone, tip frame, section angles and lengths, tendon paths
// and displacements, capsule chain and clearance; the start's and every drawn run's capsules.
nlohmann::json pageData(nlohmann::json result, const Scene& scene, const SceneSetup& setup,
                        const PageOptions& options = {});

// What tells one kind of page from another in the common template (page_assets.hpp): the
// panel's HTML, style added to the common one, and the page's script (after arcikView's).
struct PageKind {
  const char* panel;
  const char* css;
  const char* script;
};
const PageKind& scenePage();  // a plan_scene result (page.js)
const PageKind& mapPage();    // a workspace map (map_page.js, docs/workspace.md)

// The whole HTML text for `data` (pageData), three.js inlined.
std::string pageHtml(const nlohmann::json& data, const ThreeJs& three, const std::string& title,
                     const PageKind& kind = scenePage());

// Reads the result JSON at `result_json` (as the program wrote it), builds the page and writes
// it to `html` atomically (complete or not at all). `three`: readThreeJs(), read by the program
// before its work, so that a missing package fails early.
void writeScenePage(const std::string& html, const std::string& result_json, const Scene& scene,
                    const SceneSetup& setup, const ThreeJs& three, const PageOptions& options = {});

}  // namespace arcik::viewer

namespace arcik {
struct SolveRecord;
}

namespace arcik::viewer {

// A page of paper_experiments' solves (experiment 1 or 2; no obstacles): every solve a run
// record (its configuration, backbone and tip; collision_free true, within_tolerance against
// `tolerance_mm`), the target of experiment 1 as the goal, the line's targets as points. The
// data block is built from the same records as exp1_runs.csv / exp2_points.csv.
void writeExperimentPage(const std::string& html, const Robot& robot, const std::vector<SolveRecord>& records,
                         int experiment, double tolerance_mm, const std::string& command_line, const ThreeJs& three,
                         const PageOptions& options = {});

}  // namespace arcik::viewer
