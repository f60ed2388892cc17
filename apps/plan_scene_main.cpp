// plan_scene: see program_mains.hpp and docs/plan_scene.md.
#include "program_mains.hpp"

int main(int argc, char** argv) { return arcik::app::planSceneMain(argc, argv); }
