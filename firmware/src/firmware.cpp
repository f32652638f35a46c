// The composition of the three contexts, and start-up.
#include "firmware/firmware.hpp"

namespace firmware {
namespace {

constexpr hal::Duration kWatchdogTimeout = hal::Duration::milliseconds(100);

void on_speed_timer(void* loop) {
  static_cast<SpeedLoop*>(loop)->tick();
}
void on_load_timer(void* loop) {
  static_cast<LoadLoop*>(loop)->tick();
}

SpeedLoop::Ends speed_ends(Mailboxes& b) {
  return {.config = b.config.reader(),
          .load = b.load.reader(),
          .window = b.window.writer(),
          .status = b.status.writer(),
          .commands = b.commands.consumer(),
          .replies = b.replies.producer(),
          .store_writes = b.store_writes.reader()};
}

LoadLoop::Ends load_ends(Mailboxes& b) {
  return {.config = b.config.reader(),
          .window = b.window.reader(),
          .load = b.load.writer(),
          .telemetry = b.telemetry.producer(),
          .boards = b.boards.producer(),
          .tuner = b.tuners.user(),
          .link_activity_ms = b.link_activity_ms.reader(),
          .remote_control = b.remote_control.reader(),
          .store_writes = b.store_writes.reader()};
}

Background::Ends background_ends(Mailboxes& b) {
  return {.parameters = {.config = b.config.writer(),
                         .tuners = b.tuners.builder(),
                         .store_writes = b.store_writes.writer()},
          .window = b.window.reader(),
          .status = b.status.reader(),
          .commands = b.commands.producer(),
          .replies = b.replies.consumer(),
          .telemetry = b.telemetry.consumer(),
          .boards = b.boards.consumer(),
          .link_activity_ms = b.link_activity_ms.writer(),
          .remote_control = b.remote_control.writer()};
}

}  // namespace

Firmware::Firmware(const Io& io, const Scaling& scaling, ProductionLog& production_log)
    : speed_(speed_io(io), scaling, speed_ends(boxes_)),
      load_(load_io(io), load_ends(boxes_)),
      background_(background_io(io), production_log, background_ends(boxes_)),
      watchdog_(io.watchdog),
      speed_timer_(io.speed_timer),
      load_timer_(io.load_timer) {}

hal::Status Firmware::start() {
  speed_.safe_outputs();
  const std::uint32_t boot_faults = background_.start();
  speed_.start(boot_faults);
  load_.start();
  hal::Status result = watchdog_.start(kWatchdogTimeout);
  if (result == hal::Status::ok) {
    result = speed_timer_.start(kSpeedPeriod, {on_speed_timer, &speed_});
  }
  if (result == hal::Status::ok) {
    result = load_timer_.start(kLoadPeriod, {on_load_timer, &load_});
  }
  return result;
}

}  // namespace firmware
