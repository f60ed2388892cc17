#pragma once
// The documented ranges of every scalar length, tolerance, weight and time that arcik accepts,
// shared by the scene loader and the library's validate() functions (docs/scene_format.md).
// Beyond them the arithmetic stops being honest: squared lengths of 1e155 mm overflow, a
// section of 1e-300 mm has an infinite curvature, a time limit of 1e308 s wraps in <chrono>.

namespace arcik {

// Coordinates, lengths, radii, sizes, margins and tolerances, mm: 1000 km (a unit mistake
// beyond that; squares of sums of a few such values stay far below the double range).
constexpr double kMaxMillimetres = 1e9;
// The shortest section, mm (1 nm): shorter ones are unit mistakes, and curvature theta / length
// would overflow for the tiniest doubles.
constexpr double kMinSectionLengthMm = 1e-6;
// Collision penalty weight and closeness weight (a penetration of 1e9 mm squared, times this,
// stays finite).
constexpr double kMaxWeight = 1e12;
// Mesh scale factor.
constexpr double kMaxMeshScale = 1e9;
// Planning: the smallest motion tolerance (mm) and waypoint spacing (rad), so that step counts
// stay within int; the largest waypoint spacing (rad).
constexpr double kMinMotionToleranceMm = 1e-6;
constexpr double kMinWaypointSpacingRad = 1e-6;
constexpr double kMaxWaypointSpacingRad = 1e3;
// Section angles (phi, theta and phi bounds), rad: the range of the fast reduced sin/cos
// (the FK's internal fast math). Sections may curl beyond a full turn, but bounds of 1e300 let
// the solvers wander where every configuration is as useless as any other. Scene files are
// stricter: |angle| <= 2 pi there (larger values are degrees written by mistake).
constexpr double kMaxAngleRad = 1e5;
// Population size times the number of variables: the solvers keep a few population matrices
// (about 60 bytes per entry at the most, GA), so this bounds a solve's memory near 1.2 GB. A
// population of 10^6 on a 1000-section robot would need over 100 GB.
constexpr long long kMaxPopulationEntries = 20000000;
// Time limits: 1e6 s (11.6 days) for a planning query, 1e9 ms for an IK solve (the same).
constexpr double kMaxTimeLimitS = 1e6;
constexpr double kMaxTimeLimitMs = 1e9;

}  // namespace arcik
