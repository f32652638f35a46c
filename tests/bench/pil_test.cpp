// The processor-in-the-loop target: the mps2-an386 PIL image under QEMU against the
// virtual sawmill (saw-bench --target qemu). Needs the cortex-m4 preset's image: without
// it the tests skip, so that the host preset passes on a fresh clone, unless
// SAW_REQUIRE_PIL_IMAGE=1. tools/check builds the image first and sets that, so that
// there a missing image is a failure, never a skip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "bench/qemu_link.hpp"

namespace {
namespace pil = board::mps2::pil;

const std::string kScenarios = SAW_SOURCE_DIR "/tools/scenarios/";

class PilImage : public testing::Test {
 protected:
  void SetUp() override {
    const std::string image = bench::default_pil_image();
    if (std::filesystem::exists(image)) {
      return;
    }
    const std::string why = "no PIL image at " + image +
                            "; build it with: cmake --preset cortex-m4 && cmake --build "
                            "--preset cortex-m4 --target saw-mps2-pil";
    const char* const required = std::getenv("SAW_REQUIRE_PIL_IMAGE");
    if (required != nullptr && std::string(required) == "1") {
      FAIL() << why << " (SAW_REQUIRE_PIL_IMAGE=1: the image must be there)";
    }
    GTEST_SKIP() << why;
  }
};

using PilTarget = PilImage;

nlohmann::json run_saw_bench(const std::string& target, const std::filesystem::path& dir) {
  const std::string command = std::string(SAW_BENCH) + " --scenario " + kScenarios +
                              "paper-fig6.json --controller self-tuning --no-plot --target " +
                              target + " --out " + dir.string() + " > " + dir.string() +
                              ".log 2>&1";
  const int status = std::system(command.c_str());  // NOLINT(cert-env33-c): the tool under test
  EXPECT_EQ(status, 0) << command;
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in, nullptr, false);
}

TEST_F(PilTarget, PaperFig6AgreesWithTheHostTargetInEveryMetric) {
  const auto base = std::filesystem::temp_directory_path() / "saw_pil_test";
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  const nlohmann::json host = run_saw_bench("host", base / "host");
  const nlohmann::json qemu = run_saw_bench("qemu", base / "qemu");
  ASSERT_FALSE(host.is_discarded());
  ASSERT_FALSE(qemu.is_discarded());
  EXPECT_EQ(qemu["target"], "qemu");
  EXPECT_TRUE(qemu["passed"].get<bool>());
  EXPECT_EQ(qemu["faults"], host["faults"]);
  EXPECT_EQ(qemu["cut_complete"], host["cut_complete"]);
  EXPECT_EQ(qemu["returned"], host["returned"]);
  // Ratios within 0.01 absolute, the rest within 1 % relative. The overcurrent, the RMS
  // error and the overtravel within 5 %: the two targets' runs are not bit for bit the
  // same, and they part from 0.6 to 0.9 m, the cut's first rise, where the knot watch's
  // test sits near its threshold (on the host it takes two ceilings there: the estimate
  // is still 10 % low). The figures that integrate the error follow (3.7, 1.7 and 2.1 %
  // measured), where the cut's time, the peak and the feed stay within 0.3 %.
  for (const char* ratio : {"throughput_ratio", "kj_rms_rel_error"}) {
    EXPECT_NEAR(qemu[ratio].get<double>(), host[ratio].get<double>(), 0.01) << ratio;
  }
  for (const char* metric :
       {"cut_time_s", "oracle_cut_time_s", "current_peak_a", "mean_feed_m_min", "sim_time_s"}) {
    const double h = host[metric].get<double>();
    EXPECT_NEAR(qemu[metric].get<double>(), h, 0.01 * std::abs(h)) << metric;
  }
  for (const char* metric : {"current_rms_error_a", "overcurrent_a_s", "overtravel_m"}) {
    const double h = host[metric].get<double>();
    EXPECT_NEAR(qemu[metric].get<double>(), h, 0.05 * std::abs(h)) << metric;
  }
  // The costs were measured over the whole run: one per tick.
  const auto& k = qemu["instructions"];
  EXPECT_GT(k["speed_tick"]["ticks"].get<double>(), 0.99 * qemu["sim_time_s"].get<double>() * 200);
  EXPECT_NEAR(k["load_tick"]["ticks"].get<double>(), k["speed_tick"]["ticks"].get<double>() / 8,
              1.0);
  EXPECT_GT(k["speed_tick"]["worst"].get<double>(), k["speed_tick"]["mean"].get<double>());
  // The budgets (docs/performance.md): under -icount the counts are deterministic, so
  // this is a measurement, not a timing.
  EXPECT_LE(k["speed_tick"]["worst"].get<double>(), 2500.0);
  EXPECT_LE(k["load_tick"]["worst"].get<double>(), 20000.0);
  EXPECT_FALSE(host.contains("instructions"));
}

class PilLink : public PilImage {
 protected:
  void SetUp() override {
    PilImage::SetUp();
    if (IsSkipped() || HasFailure()) {
      return;
    }
    bench::QemuOptions o;
    o.image = bench::default_pil_image();
    o.timeout_s = 60;
    o.reply_timeout_ms = 5000;
    ASSERT_TRUE(link_.start(o)) << link_.error();
    EXPECT_EQ(link_.hello().reset_cause, static_cast<std::uint8_t>(pil::ResetCause::power_on));
  }

  // A tick of a carriage at rest with every contact healthy.
  static pil::TickPayload idle_tick() {
    pil::TickPayload t;
    t.saw_current_counts = 0;
    t.tachometer_counts = 2048;
    t.armature_current_counts = 2048;
    t.input_levels = 0xC3;  // e-stop closed, drive ready, at loading, limits closed
    return t;
  }

  pil::NakPayload expect_nak() {
    pil::Frame f;
    EXPECT_TRUE(link_.receive(f)) << link_.error();
    pil::NakPayload nak;
    EXPECT_EQ(f.type, pil::Type::nak);
    EXPECT_TRUE(pil::parse(f, nak));
    return nak;
  }

  bench::QemuLink link_;
};

TEST_F(PilLink, ACorruptFrameIsRefusedAndTheBoardStaysSafe) {
  pil::OutputsPayload out;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(link_.exchange(idle_tick(), out)) << link_.error();
  }
  std::uint8_t bytes[pil::kMaxFrameBytes];
  const std::size_t n =
      pil::encode(pil::make_frame(pil::Type::tick, link_.next_sequence(), idle_tick()), bytes);
  bytes[10] ^= 0x40U;  // a sensor byte flipped on the wire
  ASSERT_TRUE(link_.send_raw(bytes, n));
  const pil::NakPayload nak = expect_nak();
  EXPECT_EQ(nak.error, pil::LinkError::bad_crc);
  EXPECT_EQ(nak.expected_sequence, link_.next_sequence());
  // A good frame after it is refused too: the board has let go of the drive for good.
  EXPECT_FALSE(link_.exchange(idle_tick(), out));
  EXPECT_NE(link_.error().find("refused"), std::string::npos) << link_.error();
}

TEST_F(PilLink, ALostFrameIsASequenceErrorNotASkip) {
  pil::OutputsPayload out;
  ASSERT_TRUE(link_.exchange(idle_tick(), out)) << link_.error();
  std::uint8_t bytes[pil::kMaxFrameBytes];
  // Tick 3 where tick 2 was due: tick 2 was lost.
  const std::size_t n =
      pil::encode(pil::make_frame(pil::Type::tick, link_.next_sequence() + 1, idle_tick()), bytes);
  ASSERT_TRUE(link_.send_raw(bytes, n));
  const pil::NakPayload nak = expect_nak();
  EXPECT_EQ(nak.error, pil::LinkError::bad_sequence);
  EXPECT_EQ(nak.expected_sequence, 2U);
}

TEST_F(PilLink, TheBoardRunsTheLoopsOnlyOnTicksAndTheFortyMsLoopEveryEighth) {
  pil::OutputsPayload out;
  int load_ticks = 0;
  for (int i = 1; i <= 80; ++i) {
    ASSERT_TRUE(link_.exchange(idle_tick(), out)) << link_.error();
    const bool ran = (out.flags & pil::kLoadTickRan) != 0U;
    EXPECT_EQ(ran, i % 8 == 0) << "tick " << i;
    load_ticks += ran ? 1 : 0;
    EXPECT_GT(out.speed_tick_cost, 0U);
  }
  EXPECT_EQ(load_ticks, 10);
  // Out of reset and with the computer not selected, the drive is off.
  EXPECT_EQ(out.output_levels & 0x07U, 0U);
}

}  // namespace
