// The winch's sensor front end: the encoder, the tension and the slope sensor read once per cycle, checked
// against the configuration's ranges and for staleness, and the forward model's cable end from them. It
// says what it found (the cycle record's measured part, the first sensor fault); what the winch does about
// a fault is the controller's (its state table). Inline: the control cycle flattens it.
#pragma once

#include <cstdint>

#include "cable/cable_types.h"
#include "cable/forward_model.h"
#include "hal/cable_sensors.h"
#include "hal/drum_actuator.h"
#include "hal/finite.h"
#include "hal/status.h"
#include "protocol/frames.h"
#include "winch/config.h"
#include "winch/cycle_record.h"
#include "winch/fault.h"
#include "winch/slope_tangent.h"

namespace cdpr::winch {

// int64 to float is a library call on the M4 (about 40 instructions); values that fit take the int32 path.
inline float ToFloat(std::int64_t x) {
  if (x >= INT32_MIN && x <= INT32_MAX) return static_cast<float>(static_cast<std::int32_t>(x));
  return static_cast<float>(x);
}

inline float Seconds(std::int64_t ns) { return ToFloat(ns) * 1e-9f; }

// The first fault a cycle's readings showed (kNone: none), with its detail for the fault report.
struct SensorFault {
  FaultCode code = FaultCode::kNone;
  float detail = 0.0f;
};

// The three sensors a front end reads (the controller's HAL; the front end keeps no reference of its own).
struct CableSensors {
  hal::DrumEncoder& encoder;
  hal::TensionSensor& tension;
  hal::SlopeSensor& slope;
};

class SensorFrontEnd {
 public:
  // Out of the cycle, when the configuration changes.
  void Configure(const WinchConfig& c, std::int64_t sensor_timeout_ns) {
    meters_per_count_ = 6.28318530718f * c.drum_radius_m / c.encoder_counts_per_turn;
    // The gauges' calibration (winch/config.h): T = reading / (1 + g) - offset / (1 + g), one multiply-add a
    // reading (|g| <= 0.5, config.cc); the slope = reading - its offset.
    tension_scale_ = 1.0f / (1.0f + c.tension_gain_error);
    tension_bias_ = -c.tension_offset_n * tension_scale_;
    slope_bias_ = -c.slope_offset_rad;
    sensor_timeout_ns_ = sensor_timeout_ns;
  }

  // Reads the three sensors into `record` (measured length, tension, slope, measurements_valid). `relied_on`:
  // the winch holds or moves the cable, so a sensor that stopped delivering for sensor_timeout_s is a fault.
  // `tension_lost`: the winch goes on without its tension gauge (gauge_loss_fallback), so the gauge's silence,
  // a reading of it that is no number and its driver's error are no faults (the measurements stay invalid
  // while they last), and the other sensors' faults are named. A finite reading out of its range is still
  // the fault (IsTensionGaugeFault says why); one in its range is used. Taken by reference: only those paths
  // read it.
  SensorFault Read(const CableSensors& sensors, std::int64_t now_ns, bool relied_on, const bool& tension_lost,
                   const WinchConfig& config, CycleRecord& record) {
    SensorFault fault;
    bool valid = true;
    hal::EncoderReading encoder{};
    if (sensors.encoder.Read(encoder) == hal::Status::kOk) {
      record.measured_length_m = config.length_at_zero_count_m + ToFloat(encoder.counts) * meters_per_count_;
    } else {
      valid = false;
      Note(fault, FaultCode::kEncoderFault, kNoDetail);
    }

    // The ranges are the sensors' own, on their readings; the calibration then gives the cable's T and slope.
    const hal::Status ts = ReadInRange(sensors.tension, readings_.tension, &hal::TensionReading::tension_n, 0.0f,
                                       config.tension_sensor_max_n, kTensionCodes, tension_scale_, tension_bias_,
                                       now_ns, last_tension_ns_, record.tension_n, valid, tension_lost, fault);
    const hal::Status ss = ReadInRange(sensors.slope, readings_.slope, &hal::SlopeReading::slope_rad,
                                       config.slope_min_rad, config.slope_max_rad, kSlopeCodes, 1.0f, slope_bias_,
                                       now_ns, last_slope_ns_, record.slope_rad, valid, kNeverLost, fault);

    // A sample read this cycle is fresh: only a cycle without one can find it stale.
    if ((ts != hal::Status::kOk || ss != hal::Status::kOk) && relied_on) {
      if (now_ns - last_tension_ns_ > sensor_timeout_ns_) {
        valid = false;
        if (!tension_lost) Note(fault, FaultCode::kTensionSensorStale, Seconds(now_ns - last_tension_ns_));
      }
      if (now_ns - last_slope_ns_ > sensor_timeout_ns_) {
        valid = false;
        Note(fault, FaultCode::kSlopeSensorStale, Seconds(now_ns - last_slope_ns_));
      }
    }
    record.measurements_valid = valid;
    return fault;
  }

  // Forward model: papers/000 (1a)/(1b) at s = 0 solved for B, from |tau_A|, tan(slope at A) and L0, when
  // this cycle's measurements are valid; sets estimate_valid, tbx, B, and nu (21) and eta (36) of the
  // measured cable (sensor at A, forward model at B).
  static void EstimateCable(const cable::CableProperties<float>& cable, CycleRecord& record) {
    record.estimate_valid = false;
    if (record.measurements_valid) {
      cable::CableEndEstimate<float> estimate;  // written on kOk only (no memset per cycle)
      const cable::Status ms = cable::EstimateCableEnd(record.tension_n, TangentOfSlope(record.slope_rad),
                                                       record.measured_length_m, cable, &estimate);
      if (ms == cable::Status::kOk) {
        record.estimate_valid = true;
        record.horizontal_force_n = estimate.horizontal_force_n;
        record.estimated_end = estimate.end;
        record.nu = cable.weight_per_length_n_per_m * estimate.end.span_m / estimate.horizontal_force_n;
        const float max_tension = estimate.tension_b_n > record.tension_n ? estimate.tension_b_n : record.tension_n;
        record.eta = max_tension / cable.axial_stiffness_n;
      } else {
        record.model_status = ms;
      }
    }
    if (!record.estimate_valid) record.warnings |= warning::kEstimateInvalid;
  }

 private:
  static constexpr float kNoDetail = __builtin_nanf("");
  static constexpr bool kNeverLost = false;  // the slope sensor: the winch never goes on without it
  struct FaultCodes {
    FaultCode not_finite, out_of_range, sensor_fault;
  };
  static constexpr FaultCodes kTensionCodes{FaultCode::kTensionNotFinite, FaultCode::kTensionOutOfRange,
                                            FaultCode::kTensionSensorFault};
  static constexpr FaultCodes kSlopeCodes{FaultCode::kSlopeNotFinite, FaultCode::kSlopeOutOfRange,
                                          FaultCode::kSlopeSensorFault};

  // One sensor's newest sample: finite and in [lo, hi] it becomes `value` = scale x sample + bias, fresh at
  // now_ns. Nothing new (kUnavailable) keeps the previous value, valid once there was one; a broken reading or
  // sensor is a fault, but for a reading that is no number or the driver's error where the winch goes on
  // without the sensor (`lost`, read on those paths only).
  template <typename Sensor, typename Reading>
  static hal::Status ReadInRange(Sensor& sensor, Reading& reading, float Reading::*field, float lo, float hi,
                                 const FaultCodes& codes, float scale, float bias, std::int64_t now_ns,
                                 std::int64_t& last_ns, float& value, bool& valid, const bool& lost,
                                 SensorFault& fault) {
    const hal::Status status = sensor.Read(reading);
    const float x = reading.*field;
    if (status == hal::Status::kOk) {
      // One test on the cycle's path: a NaN fails both comparisons, an infinity one of them (lo and hi are
      // the validated configuration's, finite); only a rejected reading asks which it was.
      if (x >= lo && x <= hi) {
        value = scale * x + bias;
        last_ns = now_ns;
      } else {
        valid = false;
        if (hal::IsFinite(x)) {
          Note(fault, codes.out_of_range, x);
        } else if (!lost) {
          Note(fault, codes.not_finite, x);
        }
      }
    } else if (status == hal::Status::kUnavailable) {
      valid = valid && last_ns != 0;
    } else {
      valid = false;
      if (!lost) Note(fault, codes.sensor_fault, kNoDetail);
    }
    return status;
  }
  // The first cause is the one reported (the winch stops for it; later ones of the cycle change nothing).
  static void Note(SensorFault& fault, FaultCode code, float detail) {
    if (fault.code == FaultCode::kNone) fault = SensorFault{code, detail};
  }

  float meters_per_count_ = 0.0f;
  float tension_scale_ = 1.0f, tension_bias_ = 0.0f, slope_bias_ = 0.0f;
  std::int64_t sensor_timeout_ns_ = 0;
  std::int64_t last_tension_ns_ = 0;
  std::int64_t last_slope_ns_ = 0;
  // Where the gauges' drivers write this cycle's samples (Read: kOk writes the newest); kept, not cleared each
  // cycle, which would cost the cycle stores for values no path reads before a driver's kOk.
  struct Readings {
    hal::TensionReading tension;
    hal::SlopeReading slope;
  } readings_;
};

}  // namespace cdpr::winch
