#pragma once
// The exception hierarchy of arcik: everything thrown derives from arcik::Error, so a host
// program can catch one type. Not converging is an outcome (SolveResult), never an exception.

#include <stdexcept>
#include <string>

namespace arcik {

// Thread safety: a value type; distinct objects may be used concurrently, one object not.
// Thread safety: reentrant; require() keeps no state.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A robot description that cannot describe a physical robot (non-positive length, empty,
// inverted or non-finite bounds, ...).
class ModelError : public Error {
 public:
  using Error::Error;
};

// A parameter outside its allowed range. `field()` names it, e.g. "PsoParams::inertia".
class ParameterError : public Error {
 public:
  ParameterError(std::string field, const std::string& message)
      : Error(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

// Throws ParameterError(field, message) when `ok` is false. Used by every validate().
inline void require(bool ok, const char* field, const std::string& message) {
  if (!ok) throw ParameterError(field, message);
}

}  // namespace arcik
