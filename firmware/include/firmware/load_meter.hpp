// The saw's load as the 40 ms loop measures it (identification/load_measure.hpp): the
// window's saw current from the transducer, or with the waveform measure the waveform
// path's cycle RMS current, and the operator's setpoint in the same measure. It tracks what it
// needs of the idling saw while the blade surely runs free: the no-load current from the
// transducer, and its active and reactive parts from the waveform path.
#pragma once

#include "firmware/config.hpp"
#include "firmware/records.hpp"
#include "identification/load_measure.hpp"

namespace firmware {

class LoadMeter {
 public:
  struct Reading {
    float load_a;                         // in the measure in use
    float setpoint_a;                     // the operator's, in that measure, before the override
    identification::LoadMeasure measure;  // in use: the waveform measure falls back to
                                          // the linearised one while no mains cycles come
    float no_load_current_a;              // the one that measure used
    identification::LoadMeasureConfig<float> config;  // the stator current to load_a
  };

  void start(const Config& c);
  Reading measure(const TickWindow& w, float saw_current_a, const Config& c);

  float no_load_current_a() const { return no_load_current_a_; }
  float no_load_active_a() const { return no_load_active_a_; }
  float no_load_reactive_a() const { return no_load_reactive_a_; }

 private:
  void track(const TickWindow& w, float saw_current_a, const Config& c);

  float no_load_current_a_ = 18.0F;
  float no_load_active_a_ = 0.0F;
  float no_load_reactive_a_ = 0.0F;
  bool idled_on_mains_ = false;  // the waveform path has measured the idling saw
};

}  // namespace firmware
