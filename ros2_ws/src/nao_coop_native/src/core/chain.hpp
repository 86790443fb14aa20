// The closed two-arm chain in compiled code: one closure workspace (closure_model.hpp) and the
// parts that compute on it, each a class of its own (composition: each part holds the
// workspace by reference):
//
// - closure(): positions, rates, whole paths (closure.hpp);
// - dynamics(): CLIDM, the KKT direct dynamics, constraintDynamics (dynamics.hpp);
// - paths(): the study's per-path evaluation and the redundant study's arrays (path_evaluation.hpp);
// - control(): the controller's cycle (control_cycle.hpp);
// - integrator(): RK4 + projection, the sim driver's cycle (integrator.hpp).
//
// They follow the Python references step by step, so that both give the same numbers to
// rounding; tests/dynamics/test_kernel.py holds them together. No Pinocchio in this header.
#pragma once

#include <memory>
#include <string>

#include "closure.hpp"
#include "control_cycle.hpp"
#include "dynamics.hpp"
#include "integrator.hpp"
#include "path_evaluation.hpp"

namespace nao_coop {

class Chain {
 public:
  // model_text: pin.Model.saveToString() of a grasped model (it has frames frame_10, frame_11).
  Chain(const std::string & model_text, const std::string & frame_10, const std::string & frame_11,
        double length_scale, double singular_sigma);
  ~Chain();
  Chain(const Chain &) = delete;
  Chain & operator=(const Chain &) = delete;

  Closure & closure();
  Dynamics & dynamics() { return dynamics_; }
  PathEvaluation & paths() { return paths_; }
  ControlCycle & control() { return control_; }
  Integrator & integrator() { return integrator_; }

 private:
  std::unique_ptr<ClosureModel> closure_;  // declared first: the parts below refer to it
  Dynamics dynamics_;
  PathEvaluation paths_;
  ControlCycle control_;
  Integrator integrator_;
};

}  // namespace nao_coop
