// The waveform converter's numbers (waveform_ring.hpp): the ADC2, DMA2 and TIM3 values
// against RM0090's field layout, the ring's arithmetic on literal NDTR and flag values,
// and the overrun rule against a model of the DMA that writes numbered pairs, with its
// flags rising a moment before or after NDTR moves, read at random intervals.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "board/stm32f407/board.hpp"
#include "board/stm32f407/registers.hpp"
#include "board/stm32f407/waveform_ring.hpp"

namespace {

using namespace board::stm32f407;  // NOLINT(google-build-using-namespace)
namespace dma = board::stm32f407::reg::dma;

constexpr std::uint32_t kPairs = 64U;  // the board's ring
constexpr std::uint32_t kHt = dma::kFlagHt;
constexpr std::uint32_t kTc = dma::kFlagTc;

// NDTR with the writer about to write `pair` (its current half).
constexpr std::uint32_t ndtr_at(std::uint32_t pair) {
  return 2U * kPairs - 2U * pair;
}
constexpr RingSnapshot seen(std::uint32_t ndtr, std::uint32_t flags) {
  return {ndtr, flags, false, true};
}

TEST(Stm32f407Waveform, RegisterValues) {
  // CR1: SCAN (bit 8), 12 bits. CR2: ADON (0), DMA (8), DDS (9), EXTSEL 1000 TIM3 TRGO
  // [27:24], EXTEN 01 rising [29:28].
  EXPECT_EQ(kWaveformAdcCr1, 0x00000100U);
  EXPECT_EQ(kWaveformAdcCr2, 0x18000301U);
  // SxCR: CHSEL 1 [27:25], PL 10 [17:16], MSIZE 01 [14:13], PSIZE 01 [12:11], MINC (10),
  // CIRC (8), DIR 00, EN clear.
  EXPECT_EQ(kWaveformDmaCr, 0x02022D00U);
  EXPECT_EQ(kWaveformDmaCr & dma::kCrEn, 0U);
  EXPECT_EQ(kWaveformDmaItems, 128U);
  EXPECT_EQ(reg::adc2::kDr, 0x4001214CU);  // SxPAR
}

TEST(Stm32f407Waveform, SequenceAndSampleTimes) {
  // L = 1 (two conversions); SQ1 = 13 [4:0], SQ2 = 14 [9:5] of SQR3.
  EXPECT_EQ(kWaveformSequence.value.sqr1, 0x00100000U);
  EXPECT_EQ(kWaveformSequence.value.sqr2, 0U);
  EXPECT_EQ(kWaveformSequence.value.sqr3, 0x000001CDU);
  // 28 cycles (code 2) for channels 13 [11:9] and 14 [14:12] of SMPR1.
  EXPECT_EQ(kWaveformSampleTimes.value.smpr1, 0x00002400U);
  EXPECT_EQ(kWaveformSampleTimes.value.smpr2, 0U);
}

TEST(Stm32f407Waveform, TriggerTimerAndTiming) {
  // TIM3 at 84 MHz: PSC 0, ARR 41999, 500 us.
  EXPECT_EQ(kWaveformTimer.value.psc, 0U);
  EXPECT_EQ(kWaveformTimer.value.arr, 41999U);
  EXPECT_EQ(timer_period_ns(kApb1TimerHz, kWaveformTimer.value), 500000U);
  EXPECT_EQ(kWaveformPeriod, hal::Duration::microseconds(500));
  // A pair: two conversions of 28 + 12 cycles at 21 MHz, 1.9 us apart.
  EXPECT_EQ(adc_sequence_ns(kAdcHz, kAdcSample.value, 1U), 1904U);
  EXPECT_EQ(adc_sequence_ns(kAdcHz, kAdcSample.value, 2U), 3809U);
}

TEST(Stm32f407WaveformRing, WritePairFromNdtr) {
  EXPECT_EQ(ring_write_pair(128U, kPairs), 0U);  // just started, or just wrapped
  EXPECT_EQ(ring_write_pair(127U, kPairs), 0U);  // pair 0's current in, its voltage not
  EXPECT_EQ(ring_write_pair(126U, kPairs), 1U);
  EXPECT_EQ(ring_write_pair(64U, kPairs), 32U);  // where HT rises
  EXPECT_EQ(ring_write_pair(2U, kPairs), 63U);
  EXPECT_EQ(ring_write_pair(1U, kPairs), 63U);
  EXPECT_EQ(ring_write_pair(0U, kPairs), 0U);  // the reload, should it ever read so
}

TEST(Stm32f407WaveformRing, NewPairsAreCounted) {
  const hal::Result<RingCursor> r = ring_advance({0U, 0U}, seen(ndtr_at(10U), 0U), kPairs);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value.write_pair, 10U);
  EXPECT_EQ(r.value.unread_pairs, 10U);
  // Pairs left unread last time add up.
  const hal::Result<RingCursor> more = ring_advance({10U, 6U}, seen(ndtr_at(20U), 0U), kPairs);
  ASSERT_TRUE(more.ok());
  EXPECT_EQ(more.value.unread_pairs, 16U);
  // Nothing new.
  const hal::Result<RingCursor> none = ring_advance({20U, 0U}, seen(ndtr_at(20U), 0U), kPairs);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none.value.unread_pairs, 0U);
}

TEST(Stm32f407WaveformRing, BoundaryFlagsOnTheWay) {
  // Across the half with HT, across the wrap with TC.
  const hal::Result<RingCursor> half = ring_advance({28U, 0U}, seen(ndtr_at(38U), kHt), kPairs);
  ASSERT_TRUE(half.ok());
  EXPECT_EQ(half.value.unread_pairs, 10U);
  const hal::Result<RingCursor> wrap = ring_advance({60U, 0U}, seen(ndtr_at(6U), kTc), kPairs);
  ASSERT_TRUE(wrap.ok());
  EXPECT_EQ(wrap.value.write_pair, 6U);
  EXPECT_EQ(wrap.value.unread_pairs, 10U);
  // Across a boundary whose flag the last read already took (it rose early): fine.
  EXPECT_TRUE(ring_advance({28U, 0U}, seen(ndtr_at(38U), 0U), kPairs).ok());
}

TEST(Stm32f407WaveformRing, FlagsAtTheEdgesOfTheWay) {
  // The writer reached the boundary between the last read's flags and its NDTR: the flag
  // is found now, at the start of the way.
  EXPECT_TRUE(ring_advance({32U, 0U}, seen(ndtr_at(40U), kHt), kPairs).ok());
  EXPECT_TRUE(ring_advance({0U, 0U}, seen(ndtr_at(5U), kTc), kPairs).ok());
  // A flag up a moment before NDTR moves: one pair short of the boundary.
  EXPECT_TRUE(ring_advance({20U, 0U}, seen(ndtr_at(31U), kHt), kPairs).ok());
  EXPECT_TRUE(ring_advance({50U, 0U}, seen(ndtr_at(63U), kTc), kPairs).ok());
  // Two pairs short is not a moment: the writer went round.
  EXPECT_EQ(ring_advance({20U, 0U}, seen(ndtr_at(30U), kHt), kPairs).status, hal::Status::overrun);
  EXPECT_EQ(ring_advance({50U, 0U}, seen(ndtr_at(62U), kTc), kPairs).status, hal::Status::overrun);
}

TEST(Stm32f407WaveformRing, AWholePassIsAnOverrun) {
  // Back where it was, both flags up: a whole ring came.
  EXPECT_EQ(ring_advance({10U, 0U}, seen(ndtr_at(10U), kHt | kTc), kPairs).status,
            hal::Status::overrun);
  // A flag for a boundary not on the way: the writer passed it going round.
  EXPECT_EQ(ring_advance({10U, 0U}, seen(ndtr_at(12U), kHt), kPairs).status, hal::Status::overrun);
  EXPECT_EQ(ring_advance({10U, 0U}, seen(ndtr_at(12U), kTc), kPairs).status, hal::Status::overrun);
  // Both flags with both boundaries on the way (33 pairs): it cannot be told from a pass
  // and 33 pairs more, so it is an overrun too.
  EXPECT_EQ(ring_advance({31U, 0U}, seen(ndtr_at(0U), kHt | kTc), kPairs).status,
            hal::Status::overrun);
}

TEST(Stm32f407WaveformRing, ARingUnreadIsAnOverrun) {
  // 49 left, 14 more: 63 unread, the most the ring holds whole.
  const hal::Result<RingCursor> full = ring_advance({10U, 49U}, seen(ndtr_at(24U), 0U), kPairs);
  ASSERT_TRUE(full.ok());
  EXPECT_EQ(full.value.unread_pairs, 63U);
  // One more and the writer is at the oldest unread pair.
  EXPECT_EQ(ring_advance({10U, 50U}, seen(ndtr_at(24U), 0U), kPairs).status, hal::Status::overrun);
}

TEST(Stm32f407WaveformRing, HardwareFaultsAreOverruns) {
  const std::uint32_t ndtr = ndtr_at(3U);
  EXPECT_TRUE(ring_advance({}, {ndtr, 0U, false, true}, kPairs).ok());
  EXPECT_EQ(ring_advance({}, {ndtr, 0U, true, true}, kPairs).status, hal::Status::overrun);
  EXPECT_EQ(ring_advance({}, {ndtr, 0U, false, false}, kPairs).status, hal::Status::overrun);
  EXPECT_EQ(ring_advance({}, seen(ndtr, dma::kFlagTe), kPairs).status, hal::Status::overrun);
  EXPECT_EQ(ring_advance({}, seen(ndtr, dma::kFlagDme), kPairs).status, hal::Status::overrun);
  EXPECT_EQ(ring_advance({}, seen(129U, 0U), kPairs).status, hal::Status::overrun);
  // The FIFO error flag means nothing in direct mode.
  EXPECT_TRUE(ring_advance({}, seen(ndtr, dma::kFlagFe), kPairs).ok());
}

TEST(Stm32f407WaveformRing, TakeTheOldestFirst) {
  const RingTake all = ring_take({10U, 5U}, 16U, kPairs);
  EXPECT_EQ(all.first_pair, 5U);
  EXPECT_EQ(all.pairs, 5U);
  EXPECT_EQ(all.rest.write_pair, 10U);
  EXPECT_EQ(all.rest.unread_pairs, 0U);
  // More than the caller takes: the oldest 16, across the ring's end; 4 stay.
  const RingTake some = ring_take({10U, 20U}, 16U, kPairs);
  EXPECT_EQ(some.first_pair, 54U);
  EXPECT_EQ(some.pairs, 16U);
  EXPECT_EQ(some.rest.unread_pairs, 4U);
  EXPECT_EQ(ring_take({10U, 20U}, 0U, kPairs).pairs, 0U);
}

// The DMA as the reader sees it: it writes pair n as the half-words 2n and 2n + 1 (so
// every value tells its sample number), counts NDTR down and reloads it, and raises HT
// and TC at the half and at the wrap, a moment before or after NDTR moves. A transfer is
// two steps, and a read can fall between them.
class FakeDma {
 public:
  FakeDma(std::uint32_t ring_pairs, bool flag_first)
      : items_(2U * ring_pairs), ring_(items_), flag_first_(flag_first), ndtr_(items_) {}

  void step() {
    const bool first = (half_steps_ % 2U) == 0U;
    if (first == flag_first_) {
      raise_flag();
    } else {
      ring_[position()] = written_++;
      ndtr_ = ndtr_ == 1U ? items_ : ndtr_ - 1U;
    }
    ++half_steps_;
  }
  void pairs(std::uint32_t n) {
    for (std::uint32_t i = 0; i < 4U * n; ++i) {
      step();
    }
  }
  std::uint32_t flags() const { return flags_; }
  std::uint32_t ndtr() const { return ndtr_; }
  void clear(std::uint32_t flags) { flags_ &= ~flags; }
  std::uint32_t at(std::uint32_t item) const { return ring_[item]; }

 private:
  std::uint32_t position() const { return items_ - ndtr_; }
  // The flag of the transfer that takes (or took) NDTR to the half or to the reload.
  void raise_flag() {
    const std::uint32_t after = flag_first_ ? ndtr_ - 1U : ndtr_ % items_;
    if (after == items_ / 2U) {
      flags_ |= kHt;
    }
    if (after == 0U) {
      flags_ |= kTc;
    }
  }

  std::uint32_t items_;
  std::vector<std::uint32_t> ring_;
  bool flag_first_;
  std::uint32_t ndtr_;
  std::uint32_t flags_ = 0U;
  std::uint32_t written_ = 0U;
  std::uint64_t half_steps_ = 0U;
};

// The driver's read against the model: flags first, maybe a step of the DMA in between,
// then NDTR; the boundary flags it saw cleared; the pairs taken oldest first.
class Reader {
 public:
  explicit Reader(std::uint32_t ring_pairs) : pairs_(ring_pairs) {}

  hal::Status read(FakeDma& dma_model, bool step_between, std::vector<std::uint32_t>& out) {
    const std::uint32_t flags = dma_model.flags();
    if (step_between) {
      dma_model.step();
    }
    const hal::Result<RingCursor> next =
        ring_advance(cursor_, seen(dma_model.ndtr(), flags), pairs_);
    if (!next.ok()) {
      return next.status;
    }
    dma_model.clear(flags & kRingBoundaryFlags);
    const RingTake take = ring_take(next.value, pairs_, pairs_);
    for (std::uint32_t i = 0; i < take.pairs; ++i) {
      const std::uint32_t pair = (take.first_pair + i) % pairs_;
      const std::uint32_t current = dma_model.at(2U * pair);
      EXPECT_EQ(dma_model.at(2U * pair + 1U), current + 1U) << "a torn pair";
      out.push_back(current / 2U);
    }
    cursor_ = take.rest;
    return hal::Status::ok;
  }

 private:
  std::uint32_t pairs_;
  RingCursor cursor_{};
};

// A fixed sequence of pseudo-random numbers, the same every run.
class Lcg {
 public:
  std::uint32_t below(std::uint32_t n) {
    state_ = state_ * 1664525U + 1013904223U;
    return (state_ >> 8U) % n;
  }

 private:
  std::uint32_t state_ = 12345U;
};

TEST(Stm32f407WaveformRing, ModelReadsWithinHalfARingLoseNothing) {
  for (const bool flag_first : {false, true}) {
    FakeDma model(kPairs, flag_first);
    Reader reader(kPairs);
    Lcg random;
    std::vector<std::uint32_t> got;
    for (int read = 0; read < 20000; ++read) {
      model.pairs(random.below(31U));  // 0 .. 30 pairs, and maybe half a transfer more
      for (std::uint32_t s = random.below(4U); s > 0U; --s) {
        model.step();
      }
      ASSERT_EQ(reader.read(model, random.below(2U) == 1U, got), hal::Status::ok)
          << "read " << read << (flag_first ? ", flag first" : ", NDTR first");
    }
    ASSERT_GT(got.size(), 20000U);
    for (std::size_t i = 0; i < got.size(); ++i) {
      ASSERT_EQ(got[i], i) << "pairs in order, none lost";
    }
  }
}

TEST(Stm32f407WaveformRing, ModelNeverMissesALap) {
  // A ring or more between two reads is always an overrun; between half a ring and a ring
  // it may be either, but never pairs out of order.
  for (const bool flag_first : {false, true}) {
    Lcg random;
    for (int trial = 0; trial < 2000; ++trial) {
      FakeDma model(kPairs, flag_first);
      Reader reader(kPairs);
      std::vector<std::uint32_t> got;
      model.pairs(random.below(kPairs));
      ASSERT_EQ(reader.read(model, false, got), hal::Status::ok);
      const std::uint32_t gap = 32U + random.below(3U * kPairs);
      model.pairs(gap);
      const hal::Status s = reader.read(model, random.below(2U) == 1U, got);
      if (gap >= kPairs) {
        EXPECT_EQ(s, hal::Status::overrun) << "gap " << gap;
      } else if (s == hal::Status::ok) {
        for (std::size_t i = 1; i < got.size(); ++i) {
          EXPECT_EQ(got[i], got[i - 1U] + 1U) << "gap " << gap;
        }
      }
    }
  }
}

}  // namespace
