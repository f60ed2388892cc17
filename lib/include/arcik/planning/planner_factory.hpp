#pragma once
// OMPL geometric planners by name, for scene files and command lines.

#include <ompl/base/Planner.h>
#include <string>
#include <vector>

namespace arcik {

// Thread safety: reentrant; every call builds a new planner, which belongs to one planning query.
// "rrtconnect" (default), "rrt", "rrtstar", "informedrrtstar", "prm", "prmstar", "lazyprm",
// "bitstar", "kpiece1", "bkpiece1", "lbkpiece1", "est", "biest", "sbl", "fmt", "trrt", "bitrrt",
// "stride", "pdst" (case-insensitive). Throws ParameterError("planner", ...) listing the names.
ompl::base::PlannerPtr makePlanner(const std::string& name, const ompl::base::SpaceInformationPtr& si);
std::vector<std::string> plannerNames();

}  // namespace arcik
