// The firmware application: everything above the HAL. Built once as a library; a
// composition root per board hands it the HAL (Io) and the board's scaling.
//
// Three contexts on one core (docs/firmware.md draws them), each a type that owns its
// state:
//   SpeedLoop   the 5 ms timer interrupt, highest priority
//   LoadLoop    the 40 ms timer interrupt, preempted by the 5 ms one
//   Background  the main loop: operator link, parameters, reports
// and the mailboxes between them (mailboxes.hpp), of which each context holds only the
// ends it uses. Firmware wires them and gives the boards their entry points.
#pragma once

#include <cstdint>

#include "firmware/background.hpp"
#include "firmware/io.hpp"
#include "firmware/load_loop.hpp"
#include "firmware/mailboxes.hpp"
#include "firmware/production_log.hpp"
#include "firmware/speed_loop.hpp"
#include "firmware/timing.hpp"
#include "hal/status.hpp"

namespace firmware {

class Firmware {
 public:
  Firmware(const Io& io, const Scaling& scaling, ProductionLog& production_log);
  Firmware(const Firmware&) = delete;
  Firmware& operator=(const Firmware&) = delete;
  Firmware(Firmware&&) = delete;
  Firmware& operator=(Firmware&&) = delete;
  ~Firmware() = default;

  // Puts the outputs in their safe state (backup selected, drive off), loads the
  // parameters, builds the tuner, starts both loops' state, then the watchdog and both
  // timers.
  hal::Status start();
  void background() { background_.run(); }

  // The interrupt entry points, public so a board's vector table (or a test acting out
  // a preemption) can call them; the timers call the loops directly.
  void speed_tick() { speed_.tick(); }
  void load_tick() { load_.tick(); }

  // Read-only views for tests and the bench: the background context's copies.
  const TickWindow& last_window() const { return background_.last_window(); }
  const FastStatus& status() const { return background_.status(); }
  StoreOutcome boot_store_outcome() const { return background_.boot_store_outcome(); }
  const Config& staged_config() const { return background_.staged_config(); }
  std::uint32_t telemetry_dropped() const { return background_.telemetry_dropped(); }

 private:
  Mailboxes boxes_;  // first: the contexts below take their ends from it
  SpeedLoop speed_;
  LoadLoop load_;
  Background background_;
  hal::Watchdog& watchdog_;
  hal::PeriodicTimer& speed_timer_;
  hal::PeriodicTimer& load_timer_;
};

}  // namespace firmware
