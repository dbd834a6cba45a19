#include "yolotag/commanded_acceleration.hpp"

namespace yolotag {

CommandedAccelerationChannel::~CommandedAccelerationChannel() = default;

}  // namespace yolotag
