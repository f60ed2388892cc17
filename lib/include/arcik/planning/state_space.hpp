#pragma once
// The bridge between arcik configurations and OMPL states: one real dimension per robot
// variable, bounded by the robot's bounds.

#include <Eigen/Core>
#include <memory>
#include <ompl/base/State.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "arcik/model/robot.hpp"

namespace arcik {

// Thread safety: reentrant; every call builds a new space; toState writes only `state`.
// A RealVectorStateSpace with robot.numVariables() dimensions named like
// robot.variableNames() and bounded by the robot's bounds.
std::shared_ptr<ompl::base::RealVectorStateSpace> makeStateSpace(const Robot& robot);

// Copies between an OMPL RealVectorStateSpace state and a configuration of `dim` variables.
Eigen::VectorXd toConfiguration(const ompl::base::State* state, int dim);
void toState(const Eigen::VectorXd& q, ompl::base::State* state);

}  // namespace arcik
