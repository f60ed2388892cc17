#pragma once
// Robots from the literature.
// Thread safety: reentrant; every call builds a new Robot.

#include "arcik/model/robot.hpp"

namespace arcik {

// The Dual-Cross-Module Sections Cable-Driven Continuum Robot (DCM-S-CDCR) of Amouri et al.
// 2023 as used by Djedili et al.: 4 modules of 90 mm, bending planes 0, pi/2, 0, pi/2, one
// bending angle each. The paper gives no bounds; [-2pi/3, 2pi/3] (see docs/model.md).
Robot dcmSCdcr(double backbone_radius = 0.0);

// A robot by preset name ("dcm_s_cdcr"); throws ModelError listing the known names.
Robot presetRobot(const std::string& name, double backbone_radius = 0.0);
std::vector<std::string> presetNames();

}  // namespace arcik
