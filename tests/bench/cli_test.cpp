// saw-bench's command line: what it accepts, and that it refuses everything else with
// a message rather than guessing.
#include "bench/cli.hpp"

#include <gtest/gtest.h>

namespace {

using bench::Controller;
using bench::Mode;
using Args = std::vector<std::string>;

bench::Options accepted(const Args& args) {
  const auto parsed = bench::parse_command_line(args);
  EXPECT_TRUE(parsed.options) << parsed.error;
  return parsed.options.value_or(bench::Options{});
}

std::string refused(const Args& args) {
  const auto parsed = bench::parse_command_line(args);
  EXPECT_FALSE(parsed.options);
  return parsed.error;
}

TEST(BenchCommandLine, AScenarioRun) {
  const auto o = accepted({"--scenario", "s.json", "--controller", "fixed-pid", "--out", "d",
                           "--target", "host", "--no-plot", "--set", "control_weight=2"});
  EXPECT_EQ(o.mode, Mode::single);
  EXPECT_EQ(o.scenario_path, "s.json");
  ASSERT_EQ(o.controllers.size(), 1U);
  EXPECT_EQ(o.controllers[0], Controller::fixed_pid);
  EXPECT_EQ(o.out_dir, "d");
  EXPECT_EQ(o.target, "host");
  EXPECT_FALSE(o.plot);
  EXPECT_EQ(o.settings, Args{"SET control_weight 2"});
}

TEST(BenchCommandLine, AWholeLogRun) {
  const Args base = {"--scenario", "log.json", "--controller", "self-tuning", "--out", "d"};
  EXPECT_FALSE(accepted(base).all_passes) << "the first pass only, unless asked";
  Args all = base;
  all.insert(all.end(), {"--passes", "all"});
  EXPECT_TRUE(accepted(all).all_passes);
  Args first = base;
  first.insert(first.end(), {"--passes", "first"});
  EXPECT_FALSE(accepted(first).all_passes);
  Args bad = base;
  bad.insert(bad.end(), {"--passes", "3"});
  EXPECT_NE(refused(bad).find("--passes wants all or first"), std::string::npos);
  EXPECT_NE(refused({"--scenario", "log.json", "--controller", "constant-feed", "--out", "d",
                     "--passes", "all"})
                .find("searched over whole runs"),
            std::string::npos);
  EXPECT_NE(refused({"--population", "3", "--seed", "1", "--controller", "all", "--out", "d",
                     "--passes", "all"})
                .find("searched over whole runs"),
            std::string::npos)
      << "all controllers include constant-feed";
  EXPECT_TRUE(accepted({"--population", "3", "--seed", "1", "--controller", "self-tuning,fixed-pid",
                        "--out", "d", "--passes", "all"})
                  .all_passes);
}

TEST(BenchCommandLine, AQemuRun) {
  const auto o = accepted({"--scenario", "s.json", "--controller", "self-tuning", "--out", "d",
                           "--target", "qemu", "--image", "pil.elf", "--icount-shift", "4"});
  EXPECT_EQ(o.target, "qemu");
  EXPECT_EQ(o.image, "pil.elf");
  EXPECT_EQ(o.icount_shift, 4);
  // Without them: the cortex-m4 preset's image, shift 6.
  const auto d = accepted(
      {"--scenario", "s.json", "--controller", "self-tuning", "--out", "d", "--target", "qemu"});
  EXPECT_TRUE(d.image.empty());
  EXPECT_EQ(d.icount_shift, 6);
}

TEST(BenchCommandLine, APopulationRun) {
  const auto o = accepted({"--population", "1000", "--seed", "7", "--controller",
                           "self-tuning,fixed-pid", "--out", "p", "--threads", "2"});
  EXPECT_EQ(o.mode, Mode::population);
  EXPECT_EQ(o.population, 1000);
  EXPECT_EQ(o.seed, 7U);
  EXPECT_EQ(o.threads, 2);
  EXPECT_EQ(o.controllers,
            (std::vector<Controller>{Controller::self_tuning, Controller::fixed_pid}));
  const auto all =
      accepted({"--population", "5", "--seed", "0", "--controller", "all", "--out", "p"});
  EXPECT_EQ(all.controllers.size(), 4U);
  EXPECT_TRUE(all.log_features);  // the logs as mills see them, unless told otherwise
  EXPECT_FALSE(accepted({"--population", "5", "--seed", "0", "--controller", "all", "--out", "p",
                         "--logs", "knots"})
                   .log_features);
  EXPECT_TRUE(accepted({"--population", "5", "--seed", "0", "--controller", "all", "--out", "p",
                        "--logs", "mill"})
                  .log_features);
}

TEST(BenchCommandLine, HelpNeedsNothingElse) {
  EXPECT_EQ(accepted({"--help"}).mode, Mode::help);
}

TEST(BenchCommandLine, RefusesWhatItDoesNotKnow) {
  const Args base = {"--scenario", "s.json", "--controller", "self-tuning", "--out", "d"};
  const auto with = [&](Args extra) {
    Args a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  EXPECT_NE(refused(with({"--colour"})).find("unknown option '--colour'"), std::string::npos);
  EXPECT_NE(refused(with({"--target", "kvm"})).find("unknown target 'kvm'"), std::string::npos);
  EXPECT_NE(refused(with({"--image", "x.elf"})).find("--image is for --target qemu"),
            std::string::npos);
  EXPECT_NE(refused(with({"--target", "qemu", "--icount-shift", "11"})).find("0 to 10"),
            std::string::npos);
  EXPECT_NE(refused({"--population", "3", "--seed", "1", "--controller", "all", "--out", "d",
                     "--target", "qemu"})
                .find("a population runs on the host target"),
            std::string::npos);
  EXPECT_NE(refused(with({"--target"})).find("--target needs a value"), std::string::npos);
  EXPECT_NE(refused(with({"--set", "control_weight"})).find("name=value"), std::string::npos);
  EXPECT_NE(refused(with({"--set", "=2"})).find("name=value"), std::string::npos);
  EXPECT_NE(refused(with({"--seed", "3"})).find("--seed is for --population"), std::string::npos);
  EXPECT_NE(refused(with({"--logs", "knots"})).find("--logs is for --population"),
            std::string::npos);
  EXPECT_NE(refused({"--population", "3", "--seed", "1", "--controller", "all", "--out", "d",
                     "--logs", "pine"})
                .find("--logs wants knots or mill"),
            std::string::npos);
  EXPECT_NE(refused({"--scenario", "s.json", "--controller", "pid", "--out", "d"})
                .find("unknown controller 'pid'"),
            std::string::npos);
  EXPECT_NE(
      refused({"--scenario", "s.json", "--controller", "all", "--out", "d"}).find("one controller"),
      std::string::npos);
  EXPECT_NE(refused({"--controller", "self-tuning", "--out", "d"}).find("--scenario"),
            std::string::npos);
  EXPECT_NE(refused({"--scenario", "s.json", "--out", "d"}).find("--controller"),
            std::string::npos);
  EXPECT_NE(refused({"--scenario", "s.json", "--controller", "self-tuning"}).find("--out"),
            std::string::npos);
}

TEST(BenchCommandLine, RefusesABadPopulation) {
  const auto population = [](Args extra) {
    Args a = {"--controller", "self-tuning", "--out", "p"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  for (const char* n : {"0", "-5", "12x", "", "1e3"}) {
    EXPECT_FALSE(bench::parse_command_line(population({"--population", n, "--seed", "1"})).options)
        << n;
  }
  EXPECT_NE(refused(population({"--population", "10"})).find("needs --seed"), std::string::npos);
  EXPECT_NE(refused(population({"--population", "10", "--seed", "1", "--scenario", "s.json"}))
                .find("no --scenario"),
            std::string::npos);
  EXPECT_NE(refused(population({"--population", "10", "--seed", "1", "--threads", "0"}))
                .find("--threads"),
            std::string::npos);
  EXPECT_NE(refused({"--population", "10", "--seed", "1", "--controller", "fixed-pid,fixed-pid",
                     "--out", "p"})
                .find("twice"),
            std::string::npos);
}

}  // namespace
