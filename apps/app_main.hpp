#pragma once
// What every arcik program does in main(): run, and turn an exception into one line on stderr
// and the documented exit code: 2 for bad input (command line, scene file, parameters, robot
// description, an output path refused before the work), 1 for a run-time failure (files,
// anything else).

#include <cstdio>
#include <exception>
#include <stdexcept>

#include "arcik/errors.hpp"
#include "arcik/io/atomic_file.hpp"
#include "arcik/io/scene.hpp"

namespace arcik::app {

// A command-line mistake found by the program itself (exit 2).
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <class Run>
int guardedMain(const char* program, Run&& run) {
  auto fail = [program](const std::exception& e, int code) {
    std::fprintf(stderr, "%s: error: %s\n", program, e.what());
    return code;
  };
  try {
    return run();
  } catch (const BadInput& e) {
    return fail(e, 2);
  } catch (const SceneError& e) {
    return fail(e, 2);
  } catch (const OutputPathError& e) {  // an output refused before the work (checkOutputs)
    return fail(e, 2);
  } catch (const ParameterError& e) {
    return fail(e, 2);
  } catch (const ModelError& e) {
    return fail(e, 2);
  } catch (const std::exception& e) {
    return fail(e, 1);
  }
}

}  // namespace arcik::app
