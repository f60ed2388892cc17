#pragma once
// Small rotation helpers shared by every layer (obstacle poses, scene files, goal orientations).
//
// Thread safety: reentrant free functions.

#include <Eigen/Core>

namespace arcik {

// Rotation from roll, pitch, yaw (rad; extrinsic x, then y, then z: R = Rz(yaw) Ry(pitch)
// Rx(roll), as in ROS / URDF).
Eigen::Matrix3d rotationFromRpy(const Eigen::Vector3d& rpy);

}  // namespace arcik
