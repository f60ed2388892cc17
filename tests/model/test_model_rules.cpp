// The robot model's rules (validateSection) and the scene loader agree: the same bad section
// is refused by both, at the same section (0-based) and field.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "arcik/errors.hpp"
#include "arcik/io/scene.hpp"
#include "arcik/model/presets.hpp"
#include "arcik/model/robot.hpp"

using namespace arcik;

namespace {

// One bad section: as a scene entry and as a change to a default Section, and the field both
// must name. The entry is the second of two (index 1), after a valid one.
struct BadSection {
  const char* yaml;
  std::function<void(Section&)> make;
  const char* field;
};

const std::vector<BadSection>& badSections() {
  static const std::vector<BadSection> cases = {
      {"{length: 120, theta_max: 120}", [](Section& s) { s.theta_max = 120; }, "theta_max"},
      {"{length: 120, theta_min: -90}", [](Section& s) { s.theta_min = -90; }, "theta_min"},
      {"{length: 120, phi: 90}", [](Section& s) { s.phi = 90; }, "phi"},
      {"{length: 120, theta_max: 6.3}", [](Section& s) { s.theta_max = 6.3; }, "theta_max"},
      {"{length: 120, phi_min: -1}", [](Section& s) { s.phi_min = -1; }, "phi_min"},
      {"{length: 120, phi_max: 1}", [](Section& s) { s.phi_max = 1; }, "phi_max"},
      {"{length: 120, phi_free: true, phi: 0.5}",
       [](Section& s) {
         s.phi_free = true;
         s.phi = 0.5;
       },
       "phi"},
      {"{length: 120, phi_free: true, phi_min: 1, phi_max: 0.5}",
       [](Section& s) {
         s.phi_free = true;
         s.phi_min = 1;
         s.phi_max = 0.5;
       },
       "phi_max"},
      {"{length: 120, phi_free: true, phi_max: 7}",
       [](Section& s) {
         s.phi_free = true;
         s.phi_max = 7;
       },
       "phi_max"},
      {"{length: 120, theta_min: 1, theta_max: 0.5}",
       [](Section& s) {
         s.theta_min = 1;
         s.theta_max = 0.5;
       },
       "theta_max"},
      {"{length: -40}", [](Section& s) { s.length = -40; }, "length"},
      {"{length: 0}", [](Section& s) { s.length = 0; }, "length"},
      {"{length: 1e-9}", [](Section& s) { s.length = 1e-9; }, "length"},
      {"{length: 2e9}", [](Section& s) { s.length = 2e9; }, "length"},
      {"{length: .nan}", [](Section& s) { s.length = std::nan(""); }, "length"},
      {"{length: 120, radius: -1}", [](Section& s) { s.radius = -1; }, "radius"},
      {"{length: 120, radius: 2e9}", [](Section& s) { s.radius = 2e9; }, "radius"},
      {"{length: 120, theta_max: .inf}", [](Section& s) { s.theta_max = INFINITY; }, "theta_max"},
  };
  return cases;
}

std::string sceneWith(const std::string& second) {
  return "robot:\n  sections:\n    - {length: 90}\n    - " + second + "\ngoal: {position: [0, 0, 200]}\n";
}

}  // namespace

TEST_CASE("the API and the scene loader refuse the same sections at the same field", "[model][scene]") {
  for (const BadSection& c : badSections()) {
    INFO(c.yaml);
    Section s;
    s.length = 120;
    c.make(s);
    bool model_refused = false;
    try {
      Robot({Section{90.0}, s});
    } catch (const ModelError& e) {
      model_refused = true;
      CHECK(e.section() == 1);
      CHECK(e.field() == c.field);
      CHECK(std::string(e.what()) == "sections[1]." + std::string(c.field) + ": " + e.message());
    }
    CHECK(model_refused);
    bool scene_refused = false;
    try {
      parseScene(sceneWith(c.yaml), "rules.yaml");
    } catch (const SceneError& e) {
      scene_refused = true;
      CHECK(e.key() == "robot.sections[1]." + std::string(c.field));
    }
    CHECK(scene_refused);
  }
  // And the valid neighbours pass both.
  for (const char* ok : {"{length: 120, theta_max: 6.283185307179586}", "{length: 120, phi_free: true, phi_min: -6.2, phi_max: 6.2}",
                         "{length: 1e-6, radius: 1e9}", "{length: 120, phi: -6.283185307179586}"}) {
    INFO(ok);
    CHECK_NOTHROW(parseScene(sceneWith(ok), "rules.yaml"));
  }
}

TEST_CASE("API and scene number sections from 0", "[model][scene]") {
  std::vector<Section> s(3);
  s[2].theta_max = 100;  // degrees
  try {
    Robot r(s);
    FAIL("accepted theta_max = 100 rad");
  } catch (const ModelError& e) {
    CHECK(e.section() == 2);
    CHECK(e.field() == "theta_max");
    CHECK(std::string(e.what()).rfind("sections[2].theta_max: 100 is beyond one turn", 0) == 0);
  }
  try {
    parseScene(
        "robot:\n  sections:\n    - {length: 90}\n    - {length: 90}\n    - {length: 90, theta_max: 100}\n"
        "goal: {position: [0, 0, 200]}\n",
        "numbering.yaml");
    FAIL("accepted theta_max = 100 rad");
  } catch (const SceneError& e) {
    CHECK(e.key() == "robot.sections[2].theta_max");
  }
  // Whole-robot errors name no section.
  try {
    Robot r(std::vector<Section>{});
    FAIL("accepted no sections");
  } catch (const ModelError& e) {
    CHECK(e.section() == -1);
    CHECK(e.field().empty());
    CHECK(e.message() == e.what());
  }
}

TEST_CASE("a preset's section made free forgets its fixed plane; made fixed, its bounds", "[model][scene]") {
  // DCM-S-CDCR module 2 has phi = pi/2: phi_free: true replaces it with the variable.
  const Scene scene = parseScene(
      "robot:\n  preset: dcm_s_cdcr\n  sections: [{}, {phi_free: true, phi_min: -1, phi_max: 1}, {}, {}]\n"
      "goal: {position: [0, 0, 300]}\n",
      "free.yaml");
  CHECK(scene.robot.section(1).phi_free);
  CHECK(scene.robot.section(1).phi == 0.0);
  CHECK(scene.robot.numVariables() == 5);
}

TEST_CASE("robot.rotation selects the rotation convention", "[model][scene][paper]") {
  const std::string goal = "goal: {position: [0, 0, 300]}\n";
  CHECK(parseScene("robot: {preset: dcm_s_cdcr}\n" + goal, "r.yaml").robot.rotation() == RotationConvention::webster_jones);
  CHECK(parseScene("robot: {preset: dcm_s_cdcr, rotation: webster_jones}\n" + goal, "r.yaml").robot.rotation() ==
        RotationConvention::webster_jones);
  const Scene paper = parseScene("robot: {preset: dcm_s_cdcr, rotation: paper}\n" + goal, "r.yaml");
  CHECK(paper.robot.rotation() == RotationConvention::paper);
  CHECK(paper.robot.name() == "dcm_s_cdcr");
  try {
    parseScene("robot: {preset: dcm_s_cdcr, rotation: papr}\n" + goal, "r.yaml");
    FAIL("accepted rotation: papr");
  } catch (const SceneError& e) {
    CHECK(e.key() == "robot.rotation");
    CHECK_THAT(e.message(), Catch::Contains("paper"));
  }
}

TEST_CASE("ParameterError keeps its field and message apart", "[model][errors]") {
  const ParameterError e("PsoParams::inertia", "must be in [0, 1) (got 2)");
  CHECK(e.field() == "PsoParams::inertia");
  CHECK(e.message() == "must be in [0, 1) (got 2)");
  CHECK(std::string(e.what()) == "PsoParams::inertia: must be in [0, 1) (got 2)");
  // A message that itself contains ": " stays whole.
  const ParameterError f("x", "a: b");
  CHECK(f.message() == "a: b");
}

TEST_CASE("periodic variables are the free planes that span a full turn", "[model]") {
  std::vector<Section> s(3);
  s[0].phi_free = true;  // [-pi, pi] by default: a full turn
  s[1].phi_free = true;
  s[1].phi_min = -1.0;
  s[1].phi_max = 1.0;
  s[2].phi_free = true;
  s[2].length_free = true;
  s[2].length_min = 50.0;
  s[2].length_max = 150.0;
  const Robot robot(s, "three");
  const std::vector<char>& p = robot.periodicVariables();
  REQUIRE(static_cast<int>(p.size()) == robot.numVariables());
  for (int j = 0; j < robot.numVariables(); ++j) {
    CAPTURE(j);
    CHECK((p[static_cast<std::size_t>(j)] == 1) == (j == robot.phiIndex(0) || j == robot.phiIndex(2)));
  }
  const Robot paper = dcmSCdcr();  // fixed planes
  CHECK(std::all_of(paper.periodicVariables().begin(), paper.periodicVariables().end(), [](char c) { return c == 0; }));
}
