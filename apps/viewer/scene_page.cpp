#include "scene_page.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include <Eigen/Geometry>

#include "app_support.hpp"
#include "arcik/io/atomic_file.hpp"
#include "arcik/kinematics/capsule_chain.hpp"
#include "arcik/kinematics/forward_kinematics.hpp"
#include "arcik/model/tendon.hpp"
#include "analysis/experiments.hpp"
#include "page_assets.hpp"

namespace arcik::viewer {

namespace {

constexpr const char* kDefaultThreeDir = "/usr/share/javascript/three";

bool readFile(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return false;
  text = s.str();
  return true;
}

// Rounded to 0.001 mm: the page needs no more, and it keeps the data block a third smaller.
double mm(double v) { return std::round(v * 1000.0) / 1000.0; }
nlohmann::json p3(const Eigen::Vector3d& v) { return {mm(v.x()), mm(v.y()), mm(v.z())}; }
nlohmann::json rows(const Eigen::Matrix3d& r) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) a.push_back({r(i, 0), r(i, 1), r(i, 2)});
  return a;
}

Eigen::VectorXd qOf(const nlohmann::json& j) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) q[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  return q;
}

nlohmann::json capsulesJson(const Robot& robot, const Eigen::VectorXd& q, int per_section) {
  nlohmann::json a = nlohmann::json::array();
  for (const Capsule& c : capsuleChain(robot, q, per_section)) a.push_back({p3(c.a), p3(c.b), mm(c.radius)});
  return a;
}

// The backbone sampled with twist-free frames: the base frame carried from sample to sample by
// the smallest rotation taking one tangent to the next (parallel transport, as the tendons are
// routed: arcik/model/tendon.hpp), whatever the robot's rotation convention.
struct Sampled {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Matrix3d> frames;
  std::vector<int> section;  // the section each sample lies in (a joint: the lower one)
};
Sampled sampleBackbone(const Robot& robot, const Eigen::VectorXd& q, int per_section) {
  Sampled s;
  Eigen::Matrix3d frame = robot.base().linear();
  for (int k = 0; k < robot.numSections(); ++k)
    for (int i = (k == 0 ? 0 : 1); i <= per_section; ++i) {
      const Eigen::Isometry3d pose = backbonePose(robot, q, k, double(i) / per_section);
      const Eigen::Vector3d tangent = pose.linear().col(2);
      frame = Eigen::Quaterniond::FromTwoVectors(frame.col(2), tangent).toRotationMatrix() * frame;
      s.points.push_back(pose.translation());
      s.frames.push_back(frame);
      s.section.push_back(k);
    }
  return s;
}

// What the page shows of one configuration: backbone, tip frame, section values, tendons
// (paths and displacements), capsule chain, clearance (null: nothing to collide with).
nlohmann::json frameJson(const Scene& scene, const SceneSetup& setup, CollisionChecker::Scratch& scratch,
                         const Eigen::VectorXd& q, int per_section) {
  const Robot& robot = scene.robot;
  const Sampled s = sampleBackbone(robot, q, per_section);
  nlohmann::json backbone = nlohmann::json::array();
  for (const auto& p : s.points) backbone.push_back(p3(p));
  nlohmann::json theta = nlohmann::json::array(), phi = nlohmann::json::array(), length = nlohmann::json::array(),
                 radius = nlohmann::json::array();
  for (int k = 0; k < robot.numSections(); ++k) {
    theta.push_back(robot.theta(q, k));
    phi.push_back(robot.phi(q, k));
    length.push_back(robot.length(q, k));
    radius.push_back(robot.section(k).radius);
  }
  const Eigen::Isometry3d tip = tipPose(robot, q);
  nlohmann::json tendons = nlohmann::json::array();
  for (const Tendon& t : robot.tendons()) {
    nlohmann::json path = nlohmann::json::array();
    const Eigen::Vector3d offset(t.radius * std::cos(t.angle), t.radius * std::sin(t.angle), 0.0);
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      if (s.section[i] > t.section) break;
      path.push_back(p3(s.points[i] + s.frames[i] * offset));
    }
    tendons.push_back(std::move(path));
  }
  const double clearance = setup.checker->closestPair(q, scratch).distance;
  nlohmann::json j = {{"q", std::vector<double>(q.data(), q.data() + q.size())},
                      {"backbone", std::move(backbone)},
                      {"tip", p3(tip.translation())},
                      {"tip_rotation", rows(tip.linear())},
                      {"section_theta", std::move(theta)},
                      {"section_phi", std::move(phi)},
                      {"section_length", std::move(length)},
                      {"section_radius", std::move(radius)},
                      {"tendons", std::move(tendons)},
                      {"capsules", capsulesJson(robot, q, scene.collision.capsules_per_section)},
                      {"clearance_mm", std::isfinite(clearance) ? nlohmann::json(clearance) : nlohmann::json(nullptr)}};
  if (!robot.tendons().empty()) {
    const Eigen::VectorXd d = tendonDisplacements(robot, q);
    j["tendon_displacements_mm"] = std::vector<double>(d.data(), d.data() + d.size());
  }
  return j;
}

// A triangle by its vertices, rotated to start at the smallest index (one key per orientation).
struct TriangleKey {
  int a, b, c;
  bool operator==(const TriangleKey& o) const { return a == o.a && b == o.b && c == o.c; }
};
struct TriangleKeyHash {
  std::size_t operator()(const TriangleKey& k) const {
    std::uint64_t h = static_cast<std::uint32_t>(k.a);
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint32_t>(k.b);
    h = h * 0x9E3779B97F4A7C15ULL ^ static_cast<std::uint32_t>(k.c);
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// Script text inside <script>: the element ends at "</script" in any case, and "<!--" changes
// how the rest is parsed (HTML Living Standard, 4.12.1.3 "Restrictions for contents of script
// elements"). In JavaScript "</script" can only stand in a string, comment or regular expression,
// where "<\/script" means the same; "<!--" is refused (no script of ours has it).
std::string scriptText(const std::string& text) {
  if (text.find("<!--") != std::string::npos) throw PageError("a script for the page contains '<!--'");
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 7 < text.size() && text[i + 1] == '/') {
      std::string word = text.substr(i + 2, 6);
      for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (word == "script") out += '\\';
    }
  }
  return out;
}

// JSON inside <script type="application/json">: '<' stands only in strings, where \u003c is the
// same character, so the data can never end the element.
std::string jsonScriptText(const std::string& json) { return replaceAll(json, "<", "\\u003c"); }

std::string htmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Puts `value` where the template says `marker`, once; a template without it is a build error
// of ours, not the user's.
void fill(std::string& page, const std::string& marker, const std::string& value) {
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) throw std::logic_error("viewer template: no " + marker);
  page.replace(at, marker.size(), value);
}

}  // namespace

std::string threeJsDir() {
  const char* env = std::getenv("ARCIK_THREE_DIR");
  return env && *env ? env : kDefaultThreeDir;
}

ThreeJs readThreeJs() {
  const std::string dir = threeJsDir();
  ThreeJs t;
  const std::string core = dir + "/build/three.min.js", orbit = dir + "/examples/js/controls/OrbitControls.js";
  if (!readFile(core, t.core) || t.core.empty())
    throw PageError("the page needs three.js: cannot read " + core + " (Debian package libjs-three)");
  if (!readFile(orbit, t.orbit_controls) || t.orbit_controls.empty())
    throw PageError("the page needs three.js's OrbitControls: cannot read " + orbit + " (Debian package libjs-three)");
  return t;
}

TriangleMesh decimateMesh(const TriangleMesh& mesh, std::size_t max_triangles) {
  if (mesh.triangles.size() <= max_triangles || mesh.vertices.empty()) return mesh;
  Eigen::Vector3d lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double extent = std::max((hi - lo).maxCoeff(), 1e-9);
  TriangleMesh best;
  // Cells per axis: start where the surface (about 2 n^2 triangles on n^2 cells per face pair)
  // fits the budget, refine by 1.25 while it still does.
  int cells = std::max(2, static_cast<int>(std::sqrt(double(max_triangles) / 12.0)));
  for (int attempt = 0; attempt < 24; ++attempt, cells = static_cast<int>(cells * 1.25) + 1) {
    const double h = extent / cells;
    std::unordered_map<long long, int> cell_of;
    std::vector<int> remap(mesh.vertices.size());
    TriangleMesh m;
    std::vector<int> members;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const Eigen::Vector3d c = (mesh.vertices[i] - lo) / h;
      const long long key = (static_cast<long long>(c.x()) * 4194304LL + static_cast<long long>(c.y())) * 4194304LL +
                            static_cast<long long>(c.z());
      auto [it, fresh] = cell_of.emplace(key, static_cast<int>(m.vertices.size()));
      if (fresh) {
        m.vertices.push_back(Eigen::Vector3d::Zero());
        members.push_back(0);
      }
      remap[i] = it->second;
      m.vertices[static_cast<std::size_t>(it->second)] += mesh.vertices[i];
      ++members[static_cast<std::size_t>(it->second)];
    }
    for (std::size_t i = 0; i < m.vertices.size(); ++i) m.vertices[i] /= members[i];
    std::unordered_set<TriangleKey, TriangleKeyHash> seen;
    for (const auto& t : mesh.triangles) {
      const int a = remap[static_cast<std::size_t>(t[0])], b = remap[static_cast<std::size_t>(t[1])],
                c = remap[static_cast<std::size_t>(t[2])];
      if (a == b || b == c || a == c) continue;
      // One key per triangle and orientation, whatever vertex it starts at.
      const int lo_i = std::min({a, b, c});
      const int first = lo_i == a ? a : lo_i == b ? b : c;
      const int second = first == a ? b : first == b ? c : a;
      const int third = first == a ? c : first == b ? a : b;
      if (!seen.insert({first, second, third}).second) continue;
      m.triangles.push_back(Eigen::Vector3i(a, b, c));
    }
    if (m.triangles.size() > max_triangles) break;
    best = std::move(m);
  }
  if (best.triangles.empty()) {  // even the coarsest grid was too fine: keep every k-th triangle
    const std::size_t step = (mesh.triangles.size() + max_triangles - 1) / max_triangles;
    best.vertices = mesh.vertices;
    for (std::size_t i = 0; i < mesh.triangles.size(); i += step) best.triangles.push_back(mesh.triangles[i]);
  }
  return best;
}

nlohmann::json pageData(nlohmann::json result, const Scene& scene, const SceneSetup& setup, const PageOptions& options) {
  const Robot& robot = scene.robot;
  nlohmann::json display;
  // Meshes: the JSON holds them whole; the page a version within the triangle budget.
  if (result.contains("obstacles")) {
    for (auto& o : result["obstacles"]) {
      if (o.value("type", "") != "mesh" || o["triangles"].size() <= options.max_mesh_triangles) continue;
      TriangleMesh full;
      for (const auto& v : o["vertices"]) full.vertices.emplace_back(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
      for (const auto& t : o["triangles"]) full.triangles.emplace_back(t[0].get<int>(), t[1].get<int>(), t[2].get<int>());
      const TriangleMesh shown = decimateMesh(full, options.max_mesh_triangles);
      nlohmann::json v = nlohmann::json::array(), t = nlohmann::json::array();
      for (const auto& p : shown.vertices) v.push_back(p3(p));
      for (const auto& tri : shown.triangles) t.push_back({tri[0], tri[1], tri[2]});
      o["vertices"] = std::move(v);
      o["triangles"] = std::move(t);
      o["display"] = {{"decimated_from_triangles", full.triangles.size()}, {"triangles", shown.triangles.size()}};
    }
  }
  const std::size_t runs_in_file = result.contains("runs") ? result["runs"].size() : 0;
  if (runs_in_file > options.max_runs) {
    result["runs"].erase(result["runs"].begin() + static_cast<std::ptrdiff_t>(options.max_runs), result["runs"].end());
    display["runs_left_out"] = runs_in_file - options.max_runs;
  }
  display["runs_in_file"] = runs_in_file;

  auto scratch = setup.checker->makeScratch();
  const int per_section = options.samples_per_section;
  nlohmann::json frames = nlohmann::json::array();
  if (result.contains("trajectory") && result["trajectory"].is_object())
    for (const auto& w : result["trajectory"]["waypoints"])
      frames.push_back(frameJson(scene, setup, scratch, qOf(w["q"]), per_section));
  nlohmann::json run_capsules = nlohmann::json::array();
  for (const auto& r : result.value("runs", nlohmann::json::array()))
    run_capsules.push_back(capsulesJson(robot, qOf(r["q"]), scene.collision.capsules_per_section));
  display["frames"] = std::move(frames);
  display["start"] = frameJson(scene, setup, scratch, scene.start, per_section);
  if (result.contains("best") && result["best"].is_object())
    display["best"] = frameJson(scene, setup, scratch, qOf(result["best"]["q"]), per_section);
  display["run_capsules"] = std::move(run_capsules);
  display["section_radius"] = nlohmann::json::array();
  for (const Section& s : robot.sections()) display["section_radius"].push_back(s.radius);
  display["max_mesh_triangles"] = options.max_mesh_triangles;
  result["viewer"] = std::move(display);
  return result;
}

const PageKind& scenePage() {
  static const PageKind kind{kScenePanelHtml, "", kPageJs};
  return kind;
}

const PageKind& mapPage() {
  static const PageKind kind{kMapPanelHtml, kMapPageCss, kMapPageJs};
  return kind;
}

std::string pageHtml(const nlohmann::json& data, const ThreeJs& three, const std::string& title, const PageKind& kind) {
  std::string page = kPageHtml;
  fill(page, "@@PANEL@@", kind.panel);
  page = replaceAll(page, "@@TITLE@@", htmlEscape(title));
  fill(page, "/*@@CSS@@*/", std::string(kPageCss) + kind.css);
  fill(page, "/*@@THREE@@*/", scriptText(three.core));
  fill(page, "/*@@ORBIT@@*/", scriptText(three.orbit_controls));
  fill(page, "/*@@COMMON@@*/", scriptText(kViewCommonJs));
  fill(page, "/*@@VIEWER@@*/", scriptText(kind.script));
  fill(page, "@@DATA@@", jsonScriptText(app::jsonText(data, -1)));
  return page;
}

void writeScenePage(const std::string& html, const std::string& result_json, const Scene& scene, const SceneSetup& setup,
                    const ThreeJs& three, const PageOptions& options) {
  std::string text;
  if (!readFile(result_json, text)) throw PageError("cannot read the result " + result_json + " for the page " + html);
  nlohmann::json result;
  try {
    result = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw PageError("the result " + result_json + " is not JSON (" + e.what() + "); page " + html + " not made");
  }
  text.clear();
  const std::string title =
      options.title.empty()
          ? "arcik: " + std::filesystem::path(result.value("scene", std::string("scene"))).filename().string() +
                (result.contains("label") ? " (" + result.value("label", std::string()) + ")" : "")
          : options.title;
  writeFileAtomically(html, pageHtml(pageData(std::move(result), scene, setup, options), three, title));
}

void writeExperimentPage(const std::string& html, const Robot& robot, const std::vector<SolveRecord>& records,
                         int experiment, double tolerance_mm, const std::string& command_line, const ThreeJs& three,
                         const PageOptions& options) {
  Scene scene(robot);
  scene.path = "paper_experiments: experiment " + std::to_string(experiment);
  scene.start = Eigen::VectorXd::Zero(robot.numVariables());
  std::vector<const SolveRecord*> mine;
  for (const SolveRecord& r : records)
    if (r.experiment == experiment) mine.push_back(&r);
  if (!mine.empty()) scene.goal.position = mine.back()->target;
  scene.goal.tolerance = tolerance_mm;
  const SceneSetup setup = makeSceneSetup(scene);

  nlohmann::json result;
  result["program"] = "paper_experiments";
  result["scene"] = scene.path;
  result["command_line"] = command_line;
  result["obstacles"] = nlohmann::json::array();
  result["goal"] = {{"position", p3(scene.goal.position)}, {"tolerance", tolerance_mm}, {"type", "position"}};
  nlohmann::json runs = nlohmann::json::array(), targets = nlohmann::json::array();
  std::size_t within = 0;
  for (const SolveRecord* r : mine) {
    const SolveResult& s = r->result;
    nlohmann::json backbone = nlohmann::json::array();
    const Matrix3X pts = backbonePoints(robot, s.q, options.samples_per_section);
    for (int j = 0; j < pts.cols(); ++j) backbone.push_back(p3(pts.col(j)));
    within += s.error_mm <= tolerance_mm;
    runs.push_back({{"run", r->run},
                    {"solver", r->solver},
                    {"point", r->point},
                    {"seed", r->seed},
                    {"q", std::vector<double>(s.q.data(), s.q.data() + s.q.size())},
                    {"tip", p3(s.tip)},
                    {"tip_rotation", rows(s.tip_rotation)},
                    {"error_mm", s.error_mm},
                    {"collision_free", true},
                    {"within_tolerance", s.error_mm <= tolerance_mm},
                    {"backbone", std::move(backbone)}});
    if (targets.empty() || targets.back() != p3(r->target)) targets.push_back(p3(r->target));
  }
  result["runs"] = std::move(runs);
  result["targets"] = std::move(targets);
  result["summary"] = {{"runs", mine.size()}, {"within_tolerance", within}};
  const std::string title = "arcik: paper_experiments, experiment " + std::to_string(experiment);
  writeFileAtomically(html, pageHtml(pageData(std::move(result), scene, setup, options), three, title));
}

}  // namespace arcik::viewer
