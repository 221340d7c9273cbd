#include "haf_grasp/sim/error.hpp"

namespace haf_grasp {
namespace sim {

SimError::SimError(SimErrorCode code, const std::string& message)
    : std::runtime_error(message), code_(code) {}

}  // namespace sim
}  // namespace haf_grasp
