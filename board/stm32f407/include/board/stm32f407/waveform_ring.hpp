// The waveform converter's numbers: the ADC2 and DMA2 stream register values its driver
// programs, and the arithmetic that finds, from NDTR and the stream's flags, what the DMA
// wrote since the last read and whether the reader fell a ring behind. Pure constexpr
// with no register access, so the host tests check what the driver does (RM0090: ADC
// 13.13, DMA 10.3 and 10.5).
//
// The ring holds pairs. The DMA writes half-words in the sequence's order (current, then
// voltage) and counts NDTR down from twice the ring's pairs, reloading it as it wraps, so
// (items - NDTR) / 2 is the pair it writes next and every pair before it is whole. Its
// half-transfer (HT) and transfer-complete (TC) flags rise just as the writer reaches
// pair N/2 and pair 0, and stay up until the reader clears them.
//
// Overrun. The reader keeps where the writer was at its last read and how many whole
// pairs it left unread there. NDTR tells how far the writer has moved since, but only
// modulo the ring; the flags, cleared at every read, tell which of the two boundaries it
// has passed. A whole pass of the ring passes both, so a read that finds at most one flag
// knows the writer moved less than a ring, and exactly how far: if that leaves a ring or
// more unread, the oldest were overwritten. Both flags up is an overrun too, even when
// the writer moved only a little over half a ring, which both flags cannot tell from a
// pass and a half; so reads must come less than half a ring apart. A flag whose boundary
// is not on the writer's way since the last read means it went round as well. The flags
// are read before NDTR: a boundary the writer passes between the two reads shows in the
// position but not in the flags, and its flag is found at the next read, at the very
// start of the writer's way. One pair of slack at the end of the way allows for a flag
// that rises a moment before NDTR moves. The ADC's OVR flag, a transfer or direct-mode
// error, and a stream the DMA has switched off are overruns as well.
#pragma once

#include <cstddef>
#include <cstdint>

#include "board/stm32f407/adc_packing.hpp"
#include "board/stm32f407/board.hpp"
#include "board/stm32f407/registers.hpp"
#include "hal/status.hpp"

namespace board::stm32f407 {

// --- Register values --------------------------------------------------------------------
inline constexpr std::uint32_t kWaveformDmaItems = 2U * kWaveformRingPairs;  // DMA_SxNDTR
static_assert(kWaveformRingPairs >= 4U && kWaveformRingPairs % 2U == 0U,
              "the half-transfer flag falls between two pairs");
static_assert(kWaveformDmaItems <= reg::dma::kMaxItems);
static_assert(kWaveformDmaStream < reg::dma::kStreams &&
              kWaveformDmaChannel <= reg::dma::kMaxChannel);

// ADC_CR1: 12 bits (RES 00), the whole regular sequence on each trigger (SCAN), no
// interrupts: the reader polls.
inline constexpr std::uint32_t kWaveformAdcCr1 = reg::adc::kCr1Scan;
// ADC_CR2: on; a DMA request for every conversion, kept up past the stream's last item
// (DDS) so the circular stream never stalls; the sequence starts on TIM3 TRGO's rising
// edge. With DMA set the ADC detects an overrun (OVR) even with EOCS at 0.
inline constexpr std::uint32_t kWaveformAdcCr2 =
    reg::adc::kCr2Adon | reg::adc::kCr2Dma | reg::adc::kCr2Dds |
    (reg::adc::kExtselTim3Trgo << reg::adc::kCr2ExtselShift) |
    (reg::adc::kExtenRising << reg::adc::kCr2ExtenShift);
// DMA_SxCR without EN: ADC2's channel, peripheral to memory (DIR 00), half-words on both
// sides, the memory address stepping on, circular, high priority. The FIFO stays in
// direct mode (DMA_SxFCR at reset).
inline constexpr std::uint32_t kWaveformDmaCr =
    (kWaveformDmaChannel << reg::dma::kCrChselShift) |
    (reg::dma::kPriorityHigh << reg::dma::kCrPlShift) |
    (reg::dma::kSizeHalfWord << reg::dma::kCrMsizeShift) |
    (reg::dma::kSizeHalfWord << reg::dma::kCrPsizeShift) | reg::dma::kCrMinc | reg::dma::kCrCirc;

// Rank 1 the current, rank 2 the voltage; both with the other inputs' sample time.
constexpr hal::Result<AdcRegularSequence> waveform_sequence() {
  const std::uint8_t channels[] = {kPhaseCurrentInput.channel, kPhaseVoltageInput.channel};
  return adc_regular_sequence(channels, 2U);
}
constexpr hal::Result<AdcSampleTimes> waveform_sample_times() {
  const hal::Result<AdcSampleTimes> current =
      adc_with_sample_time({0U, 0U}, kPhaseCurrentInput.channel, kAdcSample.value);
  return current.ok()
             ? adc_with_sample_time(current.value, kPhaseVoltageInput.channel, kAdcSample.value)
             : current;
}
inline constexpr hal::Result<AdcRegularSequence> kWaveformSequence = waveform_sequence();
inline constexpr hal::Result<AdcSampleTimes> kWaveformSampleTimes = waveform_sample_times();
static_assert(kWaveformSequence.ok() && kWaveformSampleTimes.ok(),
              "channels and codes within RM0090's fields");

// --- The ring -----------------------------------------------------------------------------
// The flags a read consumes; the error flags are cleared only by a restart.
inline constexpr std::uint32_t kRingBoundaryFlags = reg::dma::kFlagHt | reg::dma::kFlagTc;

struct RingCursor {
  std::uint32_t write_pair = 0U;    // the pair the DMA was writing at the last read
  std::uint32_t unread_pairs = 0U;  // whole pairs before it that the reader has not taken
};

// What a read sees of the hardware.
struct RingSnapshot {
  std::uint32_t ndtr;          // DMA_SxNDTR: items still to come before the wrap
  std::uint32_t stream_flags;  // the stream's DMA_LISR/HISR flags, shifted to bit 0
  bool converter_overrun;      // ADC_SR OVR
  bool stream_enabled;         // DMA_SxCR EN, which the DMA clears on a transfer error
};

// The pair the DMA writes next, for NDTR in 1 .. 2 x ring_pairs (0 reads as the wrap).
constexpr std::uint32_t ring_write_pair(std::uint32_t ndtr, std::uint32_t ring_pairs) {
  const std::uint32_t items = 2U * ring_pairs;
  return ((items - ndtr) % items) / 2U;
}

// Whether the writer, moving `advance` pairs on from pair `from`, reached pair `boundary`:
// from its very start to one pair beyond its end.
constexpr bool ring_reaches(std::uint32_t from, std::uint32_t advance, std::uint32_t boundary,
                            std::uint32_t ring_pairs) {
  return (boundary + ring_pairs - from) % ring_pairs <= advance + 1U;
}

// The cursor after the writer's move since the last read, or overrun (the rule above).
constexpr hal::Result<RingCursor> ring_advance(RingCursor last, RingSnapshot s,
                                               std::uint32_t ring_pairs) {
  constexpr hal::Result<RingCursor> kOverrun{{}, hal::Status::overrun};
  constexpr std::uint32_t kErrors = reg::dma::kFlagTe | reg::dma::kFlagDme;
  if (s.converter_overrun || !s.stream_enabled || (s.stream_flags & kErrors) != 0U ||
      s.ndtr > 2U * ring_pairs) {
    return kOverrun;
  }
  const std::uint32_t write_pair = ring_write_pair(s.ndtr, ring_pairs);
  const std::uint32_t advance = (write_pair + ring_pairs - last.write_pair) % ring_pairs;
  const bool half = (s.stream_flags & reg::dma::kFlagHt) != 0U;
  const bool wrapped = (s.stream_flags & reg::dma::kFlagTc) != 0U;
  const bool round =
      (half && wrapped) ||
      (half && !ring_reaches(last.write_pair, advance, ring_pairs / 2U, ring_pairs)) ||
      (wrapped && !ring_reaches(last.write_pair, advance, 0U, ring_pairs));
  const std::uint32_t unread = last.unread_pairs + advance;
  if (round || unread >= ring_pairs) {
    return kOverrun;
  }
  return {{write_pair, unread}, hal::Status::ok};
}

// The oldest unread pairs, at most `capacity`: where they start (they may wrap at the
// ring's end), how many, and the cursor once they are taken.
struct RingTake {
  std::uint32_t first_pair;
  std::uint32_t pairs;
  RingCursor rest;
};

constexpr RingTake ring_take(RingCursor c, std::size_t capacity, std::uint32_t ring_pairs) {
  const std::uint32_t pairs =
      capacity < c.unread_pairs ? static_cast<std::uint32_t>(capacity) : c.unread_pairs;
  return {(c.write_pair + ring_pairs - c.unread_pairs) % ring_pairs,
          pairs,
          {c.write_pair, c.unread_pairs - pairs}};
}

}  // namespace board::stm32f407
