// The reference frame a calibration fixes. Tensions and slopes at the exit points depend only on each cable's
// end B_i - A_i and on gravity, so moving every exit point and every pose by one rigid motion that keeps the
// vertical (a translation and a rotation about z: 4 degrees of freedom) changes no measurement: that is the
// gauge, and no data can fix it. The catenary fit fixes it as a surveyor defines a frame: the reference
// cable's exit point stays where the robot file puts it, and the horizontal bearing from it to the bearing
// cable's exit point (the farthest one, for the best lever) stays the file's. Gravity and the slopes then fix
// the tilt. The straight-cable fit sees neither gravity nor slopes: lengths alone leave all 6 rigid degrees
// free, so it also fixes the bearing cable's height and the height of the cable farthest from that line.
#pragma once

#include "calibration/measurements.h"
#include "robot/robot_model.h"

namespace cdpr::calibration {

enum class CableModel { kElasticCatenary, kStraight };
const char* Name(CableModel model);

struct GaugeFrame {
  int reference_cable = 0;
  int bearing_cable = 0;
  int tilt_cable = 0;  // the straight fit's third point
  // Each exit point moves in the basis (d, p, z): d the horizontal unit vector from the reference to the
  // bearing cable, p = z x d.
  robot::Matrix3 basis = robot::Matrix3::Identity();
};

GaugeFrame MakeGaugeFrame(const robot::RobotModel& nominal);

// Whether the fit holds component `axis` (0: d, 1: p, 2: z) of cable `cable`'s exit point at the file's value.
bool IsFixedByGauge(const GaugeFrame& gauge, CableModel model, int cable, int axis);

// The rigid motion of the catenary gauge (translation, rotation about z) that puts exit points `truth` (a
// plant's) into the frame the fit reports in: the reference cable's point onto the file's, the bearing onto
// the file's. Applied to a point or a pose the same way, so truth and estimate compare.
struct GaugeTransform {
  robot::Matrix3 rotation = robot::Matrix3::Identity();
  robot::Vector3 translation = robot::Vector3::Zero();
  robot::Vector3 Apply(const robot::Vector3& x) const { return rotation * x + translation; }
  robot::Pose Apply(const robot::Pose& p) const { return {Apply(p.position_m), rotation * p.rotation}; }
};
GaugeTransform CatenaryGaugeTransform(const robot::RobotModel& nominal, const GaugeFrame& gauge,
                                      const CalibrationParameters& truth);

}  // namespace cdpr::calibration
