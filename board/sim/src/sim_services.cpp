#include "board/sim/sim_services.hpp"
#include "board/sim/sim_parameter_store.hpp"

namespace board::sim {

std::size_t SimSerialPort::inject(const std::vector<std::uint8_t>& bytes) {
  return to_firmware_.push(bytes.data(), bytes.size());
}

std::vector<std::uint8_t> SimSerialPort::take_output() {
  std::vector<std::uint8_t> out(from_firmware_.size());
  from_firmware_.pop(out.data(), out.size());
  return out;
}

std::size_t SimSerialPort::do_write(const std::uint8_t* data, std::size_t size) {
  const std::size_t written = from_firmware_.push(data, size);
  overflowed_ += size - written;
  return written;
}

hal::Status SimWatchdog::do_start(hal::Duration timeout) {
  if (timeout <= hal::Duration{}) {
    return hal::Status::out_of_range;
  }
  timeout_ = timeout;
  last_service_ = clock_.current();
  started_ = true;
  return hal::Status::ok;
}

void SimWatchdog::do_service() {
  last_service_ = clock_.current();
  expired_ = false;
}

void SimWatchdog::check() {
  if (!started_ || expired_ || clock_.current() - last_service_ <= timeout_) {
    return;
  }
  expired_ = true;
  if (missed_ == 0) {
    first_miss_ = clock_.current();
  }
  ++missed_;
}

bool SimParameterStore::spend_byte() {
  if (!powered_) {
    return false;
  }
  if (budget_) {
    if (*budget_ == 0) {
      powered_ = false;
      return false;
    }
    --*budget_;
  }
  return true;
}

hal::Status SimParameterStore::do_read(std::size_t address, std::uint8_t* buffer,
                                       std::size_t size) {
  if (!powered_) {
    return hal::Status::power_lost;
  }
  if (address > kBytes || size > kBytes - address) {
    return hal::Status::out_of_range;
  }
  for (std::size_t i = 0; i < size; ++i) {
    buffer[i] = image_[address + i];
  }
  return hal::Status::ok;
}

hal::Status SimParameterStore::do_program(std::size_t address, const std::uint8_t* data,
                                          std::size_t size) {
  if (address > kBytes || size > kBytes - address) {
    return hal::Status::out_of_range;
  }
  for (std::size_t i = 0; i < size; ++i) {
    if (!spend_byte()) {
      return hal::Status::power_lost;
    }
    image_[address + i] &= data[i];  // NOR flash: programming only clears bits
    ++programmed_;
  }
  return hal::Status::ok;
}

hal::Status SimParameterStore::do_erase_sector(std::size_t sector) {
  if (sector >= kParameterSectors) {
    return hal::Status::out_of_range;
  }
  if (erase_hook_) {
    erase_hook_();
  }
  const std::size_t base = sector * kParameterSectorBytes;
  for (std::size_t i = 0; i < kParameterSectorBytes; ++i) {
    if (!spend_byte()) {
      return hal::Status::power_lost;
    }
    image_[base + i] = 0xFF;
  }
  ++erased_;
  return hal::Status::ok;
}

}  // namespace board::sim
