// One record per board, in a fixed ring. It belongs to the composition root, not to the
// firmware object, so it survives a restart of the loops (and on the MCU it lives in
// RAM that start-up does not clear).
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/records.hpp"

namespace firmware {

class ProductionLog {
 public:
  static constexpr std::size_t kCapacity = 32;

  void append(const BoardRecord& r) {
    records_[(first_ + size_) % kCapacity] = r;
    if (size_ < kCapacity) {
      ++size_;
    } else {
      first_ = (first_ + 1) % kCapacity;
    }
    ++total_;
  }
  std::size_t size() const { return size_; }
  // Oldest first.
  const BoardRecord& operator[](std::size_t i) const { return records_[(first_ + i) % kCapacity]; }
  std::uint32_t total() const { return total_; }

 private:
  BoardRecord records_[kCapacity] = {};
  std::size_t first_ = 0;
  std::size_t size_ = 0;
  std::uint32_t total_ = 0;
};

}  // namespace firmware
