#pragma once
/// \file
/// Module header: DH chains, the iCub arm, forward kinematics, Jacobian, inverse kinematics, frames.
#include <dtplan/kinematics/dh_chain.hpp>
#include <dtplan/kinematics/forward_kinematics.hpp>
#include <dtplan/kinematics/icub_arm.hpp>
#include <dtplan/kinematics/icub_frames.hpp>
#include <dtplan/kinematics/inverse_kinematics.hpp>
#include <dtplan/kinematics/jacobian.hpp>
#include <dtplan/kinematics/joint_constraints.hpp>
