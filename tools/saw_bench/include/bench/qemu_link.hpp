// The bench's end of the processor-in-the-loop link: qemu-system-arm running the
// mps2-an386 PIL image, with UART1 on QEMU's stdio through two pipes. Frames as in
// board/mps2-an386/include/board/mps2/pil_frame.hpp; every failure (a lost, corrupt,
// refused or out-of-sequence frame, a reset of the board, QEMU gone) ends the link with
// a message, never a skipped tick.
#pragma once

#include <sys/types.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "board/mps2/pil_frame.hpp"

namespace bench {

struct QemuOptions {
  std::string image;     // the saw-mps2-pil.elf
  int icount_shift = 6;  // 2^shift ns of virtual time per instruction
  int timeout_s = 900;   // QEMU runs under `timeout` for at most this
  int reply_timeout_ms = 10000;
};

// SysTick counts at 25 MHz to instructions at 2^shift ns each.
double instructions_from_systick(std::uint32_t counts, int icount_shift);

// The default image: the cortex-m4 preset's, in the source tree's build directory.
std::string default_pil_image();

class QemuLink {
 public:
  QemuLink() = default;
  QemuLink(const QemuLink&) = delete;
  QemuLink& operator=(const QemuLink&) = delete;
  QemuLink(QemuLink&&) = delete;
  QemuLink& operator=(QemuLink&&) = delete;
  ~QemuLink();

  // Starts QEMU and waits for the board's hello; false (see error()) if it does not come.
  bool start(const QemuOptions& options);
  // One tick: sends the sensor values, returns the board's answer. False ends the link.
  bool exchange(const board::mps2::pil::TickPayload& in, board::mps2::pil::OutputsPayload& out);
  // For the link's own tests: raw bytes in place of the next frame.
  bool send_raw(const std::uint8_t* bytes, std::size_t size);
  // The next frame from the board, whatever its type.
  bool receive(board::mps2::pil::Frame& frame);

  const std::string& error() const { return error_; }
  std::uint32_t next_sequence() const { return sequence_; }
  const board::mps2::pil::HelloPayload& hello() const { return hello_; }
  void stop();

 private:
  bool fail(const std::string& why);

  std::string qemu_messages() const;

  pid_t pid_ = -1;
  std::string stderr_path_;  // QEMU's own messages, quoted in a failure
  int to_board_ = -1;
  int from_board_ = -1;
  std::uint32_t sequence_ = 1;
  int reply_timeout_ms_ = 10000;
  board::mps2::pil::Decoder decoder_;
  // Bytes read from the pipe and not decoded yet: a read may take the next frame's start.
  std::array<std::uint8_t, 512> pending_{};
  std::size_t pending_at_ = 0;
  std::size_t pending_end_ = 0;
  board::mps2::pil::HelloPayload hello_{};
  std::string error_;
};

}  // namespace bench
