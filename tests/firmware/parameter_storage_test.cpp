// The parameters in the store: power cut at every byte of a save, corruption, defaults.
#include "firmware/parameter_storage.hpp"

#include <gtest/gtest.h>

#include "board/sim/sim_parameter_store.hpp"
#include "firmware/parameter_table.hpp"

namespace {

using firmware::Config;
using firmware::ParameterStorage;
using firmware::StoreOutcome;

Config changed(float setpoint) {
  Config c;
  c.current_setpoint_a = setpoint;
  c.control_weight = 0.7F;
  return c;
}

TEST(ParameterStorage, EmptyStoreBootsOnDefaultsWithoutComplaint) {
  board::sim::SimParameterStore store;
  ParameterStorage storage(store);
  const auto r = storage.load();
  EXPECT_EQ(r.outcome, StoreOutcome::empty);
  EXPECT_EQ(r.config.current_setpoint_a, Config{}.current_setpoint_a);
}

TEST(ParameterStorage, SavesAndLoadsTheNewestCopy) {
  board::sim::SimParameterStore store;
  ParameterStorage writer(store);
  writer.load();
  ASSERT_EQ(writer.save(changed(15.0F)), StoreOutcome::saved);
  ASSERT_EQ(writer.save(changed(16.0F)), StoreOutcome::saved);
  ASSERT_EQ(writer.save(changed(17.0F)), StoreOutcome::saved);
  ParameterStorage reader(store);
  const auto r = reader.load();
  EXPECT_EQ(r.outcome, StoreOutcome::loaded);
  EXPECT_EQ(r.config.current_setpoint_a, 17.0F);
  EXPECT_EQ(r.config.control_weight, 0.7F);
  EXPECT_EQ(r.sequence, 3U);
}

// A save cut off at every byte of its erase and programs: after the power returns the
// load finds either the previous copy or, if the cut came after the last byte, the new
// one. Never defaults, never a mixture.
TEST(ParameterStorage, PowerLossAtEveryByteKeepsAValidCopy) {
  const std::size_t record_bytes = 16 + firmware::kParameterCount * 4;
  const std::size_t total = board::sim::kParameterSectorBytes + record_bytes;
  for (std::size_t cut = 0; cut <= total; ++cut) {
    board::sim::SimParameterStore store;
    {
      ParameterStorage s(store);
      s.load();
      ASSERT_EQ(s.save(changed(15.0F)), StoreOutcome::saved);
      ASSERT_EQ(s.save(changed(16.0F)), StoreOutcome::saved);  // both sectors hold a copy
      store.cut_power_after(cut);
      const StoreOutcome o = s.save(changed(17.0F));
      ASSERT_EQ(o, cut < total ? StoreOutcome::write_failed : StoreOutcome::saved) << cut;
    }
    store.restore_power();
    ParameterStorage after(store);
    const auto r = after.load();
    ASSERT_EQ(r.outcome, StoreOutcome::loaded) << "cut at byte " << cut;
    ASSERT_EQ(r.config.current_setpoint_a, cut < total ? 16.0F : 17.0F) << "cut at byte " << cut;
  }
}

TEST(ParameterStorage, AFailedSaveIsRetriedIntoTheSameSector) {
  board::sim::SimParameterStore store;
  ParameterStorage s(store);
  s.load();
  ASSERT_EQ(s.save(changed(15.0F)), StoreOutcome::saved);
  store.cut_power_after(10);
  EXPECT_EQ(s.save(changed(16.0F)), StoreOutcome::write_failed);
  store.restore_power();
  EXPECT_EQ(s.save(changed(16.0F)), StoreOutcome::saved);
  ParameterStorage reader(store);
  EXPECT_EQ(reader.load().config.current_setpoint_a, 16.0F);
}

TEST(ParameterStorage, BothCopiesCorruptBootOnDefaultsAndSaySo) {
  board::sim::SimParameterStore store;
  ParameterStorage s(store);
  s.load();
  ASSERT_EQ(s.save(changed(15.0F)), StoreOutcome::saved);
  ASSERT_EQ(s.save(changed(16.0F)), StoreOutcome::saved);
  store.image()[30] ^= 0x01U;                                       // a bit flip in copy A
  store.image()[board::sim::kParameterSectorBytes + 100] ^= 0x80U;  // and one in copy B
  ParameterStorage reader(store);
  const auto r = reader.load();
  EXPECT_EQ(r.outcome, StoreOutcome::corrupt);
  EXPECT_EQ(r.config.current_setpoint_a, Config{}.current_setpoint_a);
}

TEST(ParameterStorage, OneCorruptCopyFallsBackToTheOther) {
  board::sim::SimParameterStore store;
  ParameterStorage s(store);
  s.load();
  ASSERT_EQ(s.save(changed(15.0F)), StoreOutcome::saved);  // sector 0
  ASSERT_EQ(s.save(changed(16.0F)), StoreOutcome::saved);  // sector 1, newer
  store.image()[board::sim::kParameterSectorBytes + 40] ^= 0x04U;
  ParameterStorage reader(store);
  const auto r = reader.load();
  EXPECT_EQ(r.outcome, StoreOutcome::loaded);
  EXPECT_EQ(r.config.current_setpoint_a, 15.0F);
}

TEST(ParameterStorage, AWholeCopyWithValuesOutOfRangeIsNotUsed) {
  board::sim::SimParameterStore store;
  ParameterStorage s(store);
  s.load();
  Config bad = changed(15.0F);
  bad.entry_feed_m_min = 12.0F;  // above the 8 m/min limit: validate() refuses it
  ASSERT_EQ(s.save(bad), StoreOutcome::saved);
  ParameterStorage reader(store);
  EXPECT_EQ(reader.load().outcome, StoreOutcome::corrupt);
}

}  // namespace
