// The lumped cable's small-oscillation natural frequencies about its present shape (meant for a cable at
// rest in equilibrium): the generalised eigenproblem K phi = omega^2 M phi of the free nodes, K the stiffness
// of the segments' elastic and geometric terms, M the lumped masses. Damping and drag are left out.
#pragma once

#include <string>

#include "cable_dynamics/lumped_cable.h"

namespace cdpr::cable_dynamics {

struct NaturalFrequencies {
  double out_of_plane_hz = 0.0;            // lowest mode moving mostly across the vertical plane of A and B
  double in_plane_symmetric_hz = 0.0;      // lowest in-plane mode symmetric about mid-span
  double in_plane_antisymmetric_hz = 0.0;  // lowest in-plane mode antisymmetric about mid-span
};

// The vertical plane through A and B must exist (A and B not on one vertical). "" on success.
std::string ComputeNaturalFrequencies(const LumpedCable& cable, NaturalFrequencies* out);

}  // namespace cdpr::cable_dynamics
