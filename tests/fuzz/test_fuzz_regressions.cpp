// Replays every input the fuzzers ever found a bug with (fuzz/regressions/, docs/hardening.md)
// through the harnesses' own checks, plus the seed corpus, so a fixed bug stays fixed.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "../fuzz/fuzz_checks.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
  return files;
}

std::string bytesOf(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("fuzz regressions and seeds: scene loader", "[fuzz][scene]") {
  const fs::path src(ARCIK_SOURCE_DIR);
  // The harness runs inside scenes/, where the seeds' relative mesh paths exist.
  const fs::path cwd = fs::current_path();
  fs::current_path(src / "scenes");
  int n = 0;
  for (const auto& dir : {src / "fuzz/regressions/scene", src / "scenes", src / "tests/scenes/broken"})
    for (const auto& f : filesIn(dir)) {
      INFO(f.string());
      CHECK_NOTHROW(arcik::fuzz::checkScene(bytesOf(f)));
      ++n;
    }
  fs::current_path(cwd);
  CHECK(n > 40);
}

TEST_CASE("fuzz regressions and seeds: STL reader", "[fuzz][mesh]") {
  const fs::path src(ARCIK_SOURCE_DIR);
  int n = 0;
  for (const auto& dir : {src / "fuzz/regressions/stl", src / "fuzz/seeds/stl", src / "scenes/meshes"})
    for (const auto& f : filesIn(dir)) {
      INFO(f.string());
      CHECK_NOTHROW(arcik::fuzz::checkStl(bytesOf(f)));
      ++n;
    }
  CHECK(n >= 5);
}

TEST_CASE("fuzz regressions and seeds: capsule-mesh distances", "[fuzz][mesh]") {
  // Plates with a vertex on a capsule end (the base, the straight first section's end, the
  // tip), triangles degenerate or collinear with the axis, an STL plate at the base.
  const fs::path src(ARCIK_SOURCE_DIR);
  int n = 0;
  for (const auto& dir : {src / "fuzz/regressions/mesh", src / "fuzz/seeds/mesh"})
    for (const auto& f : filesIn(dir)) {
      INFO(f.string());
      CHECK_NOTHROW(arcik::fuzz::checkMesh(bytesOf(f)));
      ++n;
    }
  CHECK(n >= 5);
  // Every STL seed through the STL mode of the harness, too.
  for (const auto& f : filesIn(src / "fuzz/seeds/stl")) {
    INFO(f.string());
    CHECK_NOTHROW(arcik::fuzz::checkMesh(std::string(1, '\x1f') + bytesOf(f)));
  }
}

// Found by fuzz_scene in its first minute: yaml-cpp 0.7's LoadAll loops forever (allocating)
// on a ',' outside a flow collection. parseScene must answer with a syntax error at the comma.
TEST_CASE("a stray ',' is a YAML syntax error, not a hang", "[fuzz][scene]") {
  struct Case {
    const char* text;
    int line, column;
  };
  for (const Case& c : {Case{",", 1, 1}, Case{", a", 1, 1}, Case{"# comment\n  ,\n", 2, 3}}) {
    INFO(c.text);
    try {
      arcik::parseScene(c.text, "s.yaml");
      FAIL("parsed");
    } catch (const arcik::SceneError& e) {
      CHECK(e.line() == c.line);
      CHECK(e.column() == c.column);
      CHECK(e.message() == "YAML syntax error: unexpected ',' outside a [list] or {map}");
    }
  }
  // After a complete document the comma starts a second one: still an error, still no hang.
  CHECK_THROWS_AS(arcik::parseScene("robot: {preset: dcm_s_cdcr}\ngoal: {position: [0, 0, 300]}\n---\n,", "s.yaml"),
                  arcik::SceneError);
}
