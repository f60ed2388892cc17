// paper_experiments: see program_mains.hpp and docs/experiments.md.
#include "program_mains.hpp"

int main(int argc, char** argv) { return arcik::app::paperExperimentsMain(argc, argv); }
