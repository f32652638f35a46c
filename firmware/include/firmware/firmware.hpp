// The firmware application: everything above the HAL. Built once as a library; a
// composition root per board hands it the HAL (Io) and the board's scaling.
//
// Three contexts, one core (docs/firmware.md):
//   speed_tick()  5 ms timer interrupt, highest priority
//   load_tick()   40 ms timer interrupt, preempted by the 5 ms one
//   background()  the main loop: operator link, parameter saves, tuner rebuilds
// Each member below is owned by one context; the hand-over objects are the only things
// two contexts touch, each with one writer and one reader.
#pragma once

#include <atomic>
#include <cstdint>

#include "control/incremental_pi.hpp"
#include "control/incremental_pid.hpp"
#include "control/self_tuner.hpp"
#include "firmware/config.hpp"
#include "firmware/cycle.hpp"
#include "firmware/faults.hpp"
#include "firmware/handover.hpp"
#include "firmware/io.hpp"
#include "firmware/line_assembler.hpp"
#include "firmware/motion.hpp"
#include "firmware/operator_commands.hpp"
#include "firmware/parameter_storage.hpp"
#include "firmware/production_log.hpp"
#include "firmware/records.hpp"
#include "hal/time.hpp"
#include "identification/kj_estimator.hpp"

namespace firmware {

inline constexpr hal::Duration kSpeedPeriod = hal::Duration::milliseconds(5);
inline constexpr hal::Duration kLoadPeriod = hal::Duration::milliseconds(40);
static_assert(kLoadPeriod == kTicksPerWindow * kSpeedPeriod, "40 ms is 8 x 5 ms");
inline constexpr char kVersion[] = "saw-feed 0.4.0";

// The tuner's configuration from the firmware's.
control::SelfTunerConfig<float> tuner_config(const Config& config);
control::PiConfig<float> speed_pi_config(const Config& config);
// The 40 ms loop's estimator and feed limits from the firmware's configuration (public
// so the pipeline's fuzz target drives exactly what the loop does).
identification::KjEstimatorConfig<float> estimator_config(const Config& config);
control::OutputLimits<float> feed_limits(const Config& config);

struct ParameterInfo;

class Firmware {
 public:
  Firmware(const Io& io, const Scaling& scaling, ProductionLog& production_log);
  Firmware(const Firmware&) = delete;
  Firmware& operator=(const Firmware&) = delete;
  Firmware(Firmware&&) = delete;
  Firmware& operator=(Firmware&&) = delete;
  ~Firmware() = default;

  // Loads the parameters, builds the tuner, puts the outputs in their safe state
  // (backup selected, drive off), and starts the watchdog and both timers.
  hal::Status start();
  void background();

  // Read-only views for tests and the bench (the background context's copies).
  const TickWindow& last_window() const { return bg_window_; }
  const FastStatus& status() const { return bg_status_; }
  StoreOutcome boot_store_outcome() const { return boot_store_; }
  const Config& staged_config() const { return bg_config_; }
  std::uint32_t telemetry_dropped() const { return bg_telemetry_dropped_; }

  // The interrupt entry points, public so a board's vector table (or a test acting
  // out a preemption) can call them.
  void speed_tick();
  void load_tick();

 private:
  // --- 5 ms context --------------------------------------------------------------
  struct FastInputs;
  // What the 5 ms loop derives from its configuration: computed once per change, not
  // every tick (docs/performance.md).
  struct FastLimits {
    std::uint32_t overcurrent_ticks = 1;
    std::uint32_t saw_low_ticks = 1;
    std::uint32_t saw_stuck_ticks = 1;
    std::uint32_t tach_lost_ticks = 1;
    std::uint32_t tach_still_ticks = 1;
    float entry_rpm = 0.0F;  // the entry feed, as a speed
    std::uint32_t backwards_ticks = 1;
    float prefilter_gain = 1.0F;  // 1 - exp(-T/tau) of the planned-move prefilter
  };
  static FastLimits fast_limits(const Config& c);
  void read_inputs(FastInputs& in);
  void screen_tachometer(FastInputs& in);
  void fast_checks(const FastInputs& in);
  void apply_outputs(const CycleOutputs& cycle, const FastInputs& in);
  void handle_commands(const FastInputs& in);
  void publish_sample(const FastInputs& in, const CycleOutputs& cycle);

  Config fast_config_{};
  FastLimits fast_limits_{};
  std::uint32_t fast_config_seq_ = 0;
  CarriageCycle cycle_{};
  DirectionInterlock interlock_{};
  Odometry odometry_{};
  SpeedRamp ramp_{};
  float filtered_reference_rpm_ = 0.0F;
  control::IncrementalPi<float> speed_pi_;
  FaultSet faults_{};
  Debounce overcurrent_{};
  Debounce saw_rail_{};
  Debounce saw_low_{};
  Debounce saw_stuck_{};
  Debounce tach_rail_{};
  Debounce tach_lost_{};
  float tach_frozen_charge_as_ = 0.0F;  // A s pushed while the tachometer reads the same count
  Debounce tach_backwards_{};
  Debounce drive_not_ready_{};
  hal::Counts last_saw_counts_ = 0;
  Debounce armature_rail_{};
  Debounce tach_still_{};             // the same count while a planned move runs
  float last_good_speed_rpm_ = 0.0F;  // the last tachometer sample a carriage could give
  std::uint32_t tach_leaps_ = 0;      // consecutive samples that were not
  hal::Counts last_tach_counts_ = 0;
  std::uint32_t ticks_ = 0;
  std::int64_t last_tick_us_ = -1;
  std::uint32_t last_store_writes_ = 0;
  std::uint32_t last_load_seq_ = 0;
  std::uint32_t load_stale_ticks_ = 0;
  std::uint32_t overruns_ = 0;
  std::uint32_t counted_overrun_window_ = 0;
  TickWindow building_{};
  std::uint32_t window_number_ = 0;
  bool window_saturated_ = false;
  LoadOutput fast_load_{};

  // --- 40 ms context -------------------------------------------------------------
  void adopt_config_for_load();
  void run_identification_and_control(const TickWindow& w, float load_current_a, float speed_rpm);
  void track_board(const TickWindow& w, float load_current_a, float feed_rpm, float kj);
  void publish_telemetry(const TickWindow& w, float load_current_a);
  std::uint32_t slow_checks(const TickWindow& w);

  Config load_config_{};
  std::uint32_t load_config_seq_ = 0;
  identification::KjEstimator<float> estimator_{};
  control::IncrementalPid<float> load_pid_;
  control::PidCoefficients<float> coefficients_{0.0F, 0.0F, 0.0F};
  float no_load_current_a_ = 18.0F;
  CycleState previous_state_ = CycleState::idle;
  std::uint32_t last_window_number_ = 0;
  std::uint32_t last_window_ticks_ = 0;
  bool window_seen_ = false;
  std::uint32_t load_store_writes_ = 0;
  std::uint32_t stall_excused_windows_ = 0;
  bool overran_ = false;
  bool estimate_invalid_ = false;  // the last K_j estimate was not a positive number
  std::uint32_t low_current_windows_ = 0;
  bool current_seen_in_cut_ = false;  // the load current has built up since the cut (re)started
  float feed_rpm_ = 0.0F;
  BoardRecord board_{};
  std::uint32_t board_windows_ = 0;
  float board_feed_sum_ = 0.0F;
  float board_current_sum_ = 0.0F;
  float board_kj_sum_ = 0.0F;

  // --- background context --------------------------------------------------------
  void handle_line(const char* line, std::size_t length);
  void handle_reply(const CommandReply& reply);
  void send(const char* text, std::size_t length);
  void reply_ok(const char* text);
  void reply_error(ErrorCode error, const char* message);
  void flush_tx();
  void drain_records();
  void rebuild_tuner_if_needed(const Config& before);
  void publish_config();
  void forward_command(CycleCommand c);
  void handle_set(const char* name, std::size_t name_length, const char* value,
                  std::size_t value_length);
  void handle_get(const char* name, std::size_t name_length);
  void send_status();
  void send_faults();
  void send_params();
  void send_log();
  void continue_listing();
  void send_parameter_line(const ParameterInfo& p);
  void send_board_line(const BoardRecord& r);
  void send_telemetry(const TelemetryRecord& r);

  Config bg_config_{};
  ParameterStorage storage_;
  StoreOutcome boot_store_ = StoreOutcome::unavailable;
  LineAssembler assembler_{};
  bool awaiting_reply_ = false;
  std::uint32_t next_command_id_ = 1;
  std::int64_t awaiting_since_us_ = 0;
  std::uint32_t pending_id_ = 0;
  bool telemetry_on_ = false;
  std::uint32_t bg_telemetry_dropped_ = 0;
  TickWindow bg_window_{};
  FastStatus bg_status_{};
  std::uint8_t tx_[2048] = {};
  // The longest line the firmware sends, "OK " included (a production-log record is ~170).
  static constexpr std::size_t kMaxLineBytes = 240;
  enum class Listing : std::uint8_t { none, params, log };
  Listing listing_ = Listing::none;  // a PARAMS or LOG answer still going out
  std::size_t listing_next_ = 0;     // parameter index, or board number
  std::size_t listing_end_ = 0;
  std::size_t tx_size_ = 0;

  // --- shared, one writer and one reader each ------------------------------------
  // The background derives the 5 ms loop's limits when it publishes, so adopting a
  // change costs that loop a copy only.
  struct PublishedConfig {
    Config config;
    FastLimits fast;
  };
  DoubleBuffer<PublishedConfig> config_box_;       // background -> 5 ms and 40 ms
  SeqLock<TickWindow> window_box_;                 // 5 ms -> 40 ms and background
  SeqLock<FastStatus> status_box_;                 // 5 ms -> background, every tick
  DoubleBuffer<LoadOutput> load_box_;              // 40 ms -> 5 ms
  SpscQueue<CommandRequest, 8> commands_;          // background -> 5 ms
  SpscQueue<CommandReply, 8> replies_;             // 5 ms -> background
  SpscQueue<TelemetryRecord, 16> telemetry_;       // 40 ms -> background
  SpscQueue<BoardRecord, 4> board_records_;        // 40 ms -> background
  control::SelfTuner<float> tuners_[2];            // background builds the spare ...
  std::atomic<std::uint32_t> active_tuner_{0};     // ... and swaps it in, 40 ms reads
  std::atomic<std::uint32_t> last_link_rx_ms_{0};  // background -> 40 ms (32-bit: lock-free
                                                   // on the Cortex-M4; compared by difference)
  std::atomic<bool> remote_control_{false};        // background -> 40 ms
  // background -> 5 ms: odd while a parameter save is under way. A single-bank flash
  // stalls the CPU through a sector erase (the STM32F407's for up to 0.5 s), so the
  // first tick after it is late by design, not an overrun. Saves happen at rest only.
  std::atomic<std::uint32_t> store_writes_{0};

  Io io_;
  Scaling scaling_;
  ProductionLog& production_log_;
};

}  // namespace firmware
