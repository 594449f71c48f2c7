// One cable evaluation and one encoded Sync frame, through the installed headers only.
#include "consumer.h"

#include "cable/catenary.h"
#include "protocol/frames.h"

bool UnstrainedLengthOfLevelCable(float horizontal_force_n, float* length_m) {
  const cdpr::cable::PlaneEndpoint<float> end{20.0f, 0.0f};
  const cdpr::cable::CableProperties<float> cable{1.0f, 1.0e6f};
  cdpr::cable::CableEvaluation<float> e{};
  if (cdpr::cable::Evaluate(horizontal_force_n, end, cable, cdpr::cable::SeriesOrder::kThirdOrder, &e) !=
      cdpr::cable::Status::kOk) {
    return false;
  }
  *length_m = e.unstrained_length_m;
  return true;
}

bool EncodeSync(unsigned counter, unsigned char* first_byte, unsigned* id) {
  cdpr::protocol::Sync sync;
  sync.counter = static_cast<unsigned char>(counter);
  cdpr::hal::CanFrame frame;
  if (cdpr::protocol::Encode(sync, frame) != cdpr::hal::Status::kOk) return false;
  *first_byte = frame.data[0];
  *id = frame.id;
  return true;
}
