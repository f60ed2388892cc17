#pragma once
// A complete OMPL SpaceInformation for a robot among obstacles, for users with their own
// ompl::geometric::SimpleSetup (or planners, goals, objectives): the state space of the robot's
// variables and bounds (state_space.hpp), the collision validity checker and the tube motion
// validator (validity_checker.hpp), both from one tolerance, and OMPL's own interpolation
// resolution matched to it; set up. MotionPlanner builds its space information with it.
//
//   auto si = arcik::makeSpaceInformation(checker, 0.5);
//   ompl::geometric::SimpleSetup ss(si);
//   ss.setStartAndGoalStates(start, goal);
//   ss.setPlanner(std::make_shared<ompl::geometric::RRTConnect>(si));
//   ss.solve(1.0);

#include <atomic>
#include <memory>
#include <ompl/base/SpaceInformation.h>

#include "arcik/collision/collision_world.hpp"

namespace arcik {

// motion_tolerance_mm (PlannerOptions::motion_tolerance_mm, in [1e-6, 1e9]): the clearance every
// valid state keeps and the tube motion allowed between two checked states of a motion, so
// checked motions are collision-free in between. `stop` (not owned; nullptr = never) ends
// motion checks early (they then report invalid). Throws ParameterError for a null checker or a
// tolerance out of range.
// Thread safety: reentrant; the returned object is OMPL's (its validity checker and motion
// validator are thread-safe).
ompl::base::SpaceInformationPtr makeSpaceInformation(std::shared_ptr<const CollisionChecker> checker,
                                                     double motion_tolerance_mm,
                                                     const std::atomic<bool>* stop = nullptr);

}  // namespace arcik
