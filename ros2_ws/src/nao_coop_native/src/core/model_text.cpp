// See closure_model.hpp: the model from pin.Model.saveToString()'s text.
#include <pinocchio/serialization.hpp>

#include "closure_model.hpp"

namespace nao_coop {

void load_model(const std::string & text, pinocchio::Model & model) { model.loadFromString(text); }

}  // namespace nao_coop
