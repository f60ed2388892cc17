#pragma once
// Scene-loading helpers shared by the scene reader's translation units (internal).

#include <cstddef>
#include <string>

#include "arcik/io/scene.hpp"

namespace arcik {

namespace detail {
// Obstacle::validate() on scene.obstacles[i], a ParameterError turned into a SceneError at the
// obstacle's key ("obstacles[1].radius").
void validateSceneObstacle(const Scene& scene, std::size_t i);
// "CollisionOptions::safety_margin" -> "safety_margin".
std::string fieldName(const std::string& field);
// The offset of the first byte of `s` that is not part of a valid UTF-8 sequence, npos if none.
std::size_t invalidUtf8At(const std::string& s);
// Input as it may be echoed in a message: valid UTF-8 kept, other bytes and control characters
// as \xNN, cut after about max_bytes with "... (N bytes)".
std::string shown(const std::string& s, std::size_t max_bytes = 64);
}  // namespace detail

}  // namespace arcik
