// Everything the firmware's contexts share, in one place: each mailbox has one writer
// context and the readers its comment names, and each context's type receives only the
// ends it uses (SpeedLoop::Ends, LoadLoop::Ends, Background::Ends). docs/firmware.md
// draws them.
#pragma once

#include <cstdint>

#include "control/self_tuner.hpp"
#include "firmware/config.hpp"
#include "firmware/derived_config.hpp"
#include "firmware/handover.hpp"
#include "firmware/records.hpp"

namespace firmware {

// A configuration as the background publishes it, with what the 5 ms loop derives from
// it, so that adopting a change costs that loop a copy only.
struct PublishedConfig {
  Config config;
  FastLimits fast;
};

// The self-tuner in use by the 40 ms loop, and a spare the background builds. A table
// takes tens of milliseconds to build, so it is built in the background, and only one
// that built is swapped in, with one atomic store. The 40 ms tick reads the index once
// per tick and never touches the spare; the background cannot run during that tick.
class TunerBank {
 public:
  class Builder {  // background
   public:
    explicit Builder(TunerBank& bank) : bank_(&bank) {}
    // Builds the spare for `config` and swaps it in if it builds; else nothing changes.
    control::TunerError rebuild(const control::SelfTunerConfig<float>& config) {
      const std::uint32_t spare = 1U - bank_->active_.load(std::memory_order_acquire);
      const control::TunerError error = bank_->tuners_[spare].configure(config);
      if (error == control::TunerError::none) {
        bank_->active_.store(spare, std::memory_order_release);
      }
      return error;
    }

   private:
    TunerBank* bank_;
  };

  class User {  // 40 ms
   public:
    explicit User(TunerBank& bank) : bank_(&bank) {}
    control::SelfTuner<float>& active() {
      return bank_->tuners_[bank_->active_.load(std::memory_order_acquire)];
    }

   private:
    TunerBank* bank_;
  };

  Builder builder() { return Builder(*this); }
  User user() { return User(*this); }

 private:
  control::SelfTuner<float> tuners_[2];
  std::atomic<std::uint32_t> active_{0};
};

struct Mailboxes {
  DoubleBuffer<PublishedConfig> config;  // background -> 5 ms and 40 ms
  SeqLock<TickWindow> window;            // 5 ms -> 40 ms and background, every 8th tick
  SeqLock<FastStatus> status;            // 5 ms -> background, every tick
  DoubleBuffer<LoadOutput> load;         // 40 ms -> 5 ms, every 40 ms
  Queue<CommandRequest, 8> commands;     // background -> 5 ms
  Queue<CommandReply, 8> replies;        // 5 ms -> background
  Queue<TelemetryRecord, 16> telemetry;  // 40 ms -> background
  Queue<BoardRecord, 4> boards;          // 40 ms -> background
  TunerBank tuners;                      // background builds, 40 ms uses
  // background -> 40 ms: when the operator link last brought a line, in ms since boot
  // (32-bit, compared by difference), and whether a remote host is in charge.
  Signal<std::uint32_t> link_activity_ms;
  Signal<bool> remote_control;
  // background -> 5 ms and 40 ms: odd while a parameter save is under way. A single-bank
  // flash stalls the CPU through a sector erase (the STM32F407's for up to 0.5 s), so
  // the first tick after it is late by design, not an overrun. Saves happen at rest only.
  Signal<std::uint32_t> store_writes;
};

}  // namespace firmware
