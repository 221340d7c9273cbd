// The generated message haf_grasp/Grasp is `haf_grasp::Grasp` in C++, which collides with the
// core's `haf_grasp::Grasp` struct (types.hpp). Include this header instead of
// <haf_grasp/Grasp.h> (and before any action header): it renames the message's typedef to
// haf_grasp::GraspMsg (the template haf_grasp::Grasp_<>, the pointer typedefs GraspPtr /
// GraspConstPtr and the wire format are unchanged).
#pragma once

#ifdef HAF_GRASP_MESSAGE_GRASP_H
#error "haf_grasp/Grasp.h was included before haf_grasp/ros/grasp_msg.hpp"
#endif
#define Grasp GraspMsg
#include <haf_grasp/Grasp.h>
#undef Grasp
#include <haf_grasp/CalcGraspsAction.h>
