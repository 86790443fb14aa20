// See chain.hpp.
#include "chain.hpp"

#include "closure_model.hpp"

namespace nao_coop {

Chain::Chain(const std::string & model_text, const std::string & frame_10, const std::string & frame_11,
             double length_scale, double singular_sigma)
    : closure_(std::make_unique<ClosureModel>(model_text, frame_10, frame_11, length_scale, singular_sigma)),
      dynamics_(*closure_),
      paths_(*closure_),
      control_(*closure_),
      integrator_(*closure_, dynamics_) {}

Chain::~Chain() = default;

Closure & Chain::closure() { return *closure_; }

}  // namespace nao_coop
