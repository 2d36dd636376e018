// Random argument lists for every subcommand, run on the real binary, as a careless user or a
// broken script would pass them: flags without values, repeated or unknown flags, values such as
// nan, inf, -0, 1e308, huge integers and empty strings, paths that do not exist, files where a
// folder is expected and the other way round, unreadable folders (not as root, where chmod does
// not stop reading: there a share of the cases runs as user nobody, through setpriv, for whom
// they are unreadable and the scratch folder is not writable).
// Every invocation must end with an exit code of the table in docs/reliability.md, never a
// signal, and an error must be one line on stderr (cli_runner.hpp: invocation_problem).
//
// FLUIDBED_FUZZ_CASES sets the argument lists per subcommand (default 20, a few seconds in all);
// FLUIDBED_FUZZ_SEED changes the lists; FLUIDBED_FUZZ_VERBOSE prints each with its outcome.
// The figures of `plot` and `analyze` are drawn by a stand-in for Python (FLUIDBED_PYTHON) that
// fails as a broken script would, with a traceback on stderr, in milliseconds instead of the
// seconds matplotlib takes; FLUIDBED_FUZZ_PYTHON=real uses the real one. Everything a case may write goes to a scratch folder,
// which is also the working folder, so default output paths ("runs/...") land there too.
// Nothing that would really run long is offered: times are tiny or invalid, the configs hold a
// few particles on a grid of a few cells, and `bench` never gets a usable settled bed.
#include <gtest/gtest.h>

#include "cli_runner.hpp"
#include "scratch_dir.hpp"

#include <sys/stat.h>

#include <cstdlib>
#include <functional>
#include <map>
#include <random>

#include "fluidbed/run/preflight.hpp"

namespace fluidbed {
namespace {

namespace fs = std::filesystem;
using fluidbed::testing::CliOutcome;
using fluidbed::testing::invocation_problem;
using fluidbed::testing::run_cli;
using Rng = std::mt19937_64;

int fuzz_cases() {
  const char* env = std::getenv("FLUIDBED_FUZZ_CASES");
  return env && *env ? std::max(1, std::atoi(env)) : 20;
}

std::uint64_t fuzz_seed(const std::string& subcommand) {
  const char* env = std::getenv("FLUIDBED_FUZZ_SEED");
  const std::uint64_t base = env && *env ? std::strtoull(env, nullptr, 10) : 20240616;
  return base ^ std::hash<std::string>{}(subcommand);
}

const char* kDemConfig = R"({
  "domain": {"size": [0.03, 0.03, 0.06]},
  "particles": {"shape": {"length": 0.012, "width": 0.003}, "density": 1297,
                "initial": {"type": "generate", "count": 4, "region": {"min": [0, 0, 0.01], "max": [0.03, 0.03, 0.05]},
                            "settle": {"enabled": false}}},
  "time": {"end": 0.0002},
  "output": {"snapshot_interval": 0.0001, "checkpoint_interval": 0.0001}
})";

const char* kCoupledConfig = R"({
  "domain": {"size": [0.03, 0.03, 0.06]},
  "particles": {"shape": {"length": 0.012, "width": 0.003}, "density": 1297,
                "initial": {"type": "generate", "count": 4, "region": {"min": [0, 0, 0.01], "max": [0.03, 0.03, 0.05]},
                            "settle": {"enabled": false}}},
  "gas": {"enabled": true, "cells": [2, 2, 4], "dt": 1e-4, "inlet_velocity": 0.5},
  "analysis": {"heights": [0.01, 0.03]},
  "time": {"end": 0.0005},
  "output": {"snapshot_interval": 0.0001}
})";

const char* kGasOnlyConfig = R"({
  "domain": {"size": [0.03, 0.03, 0.06]},
  "gas": {"enabled": true, "cells": [2, 2, 4], "dt": 1e-4, "inlet_velocity": 0.5},
  "time": {"end": 0.0003}
})";

// Unusual but plausible mistakes the checks before the run must catch.
const char* kHugeGridConfig = R"({
  "domain": {"size": [0.03, 0.03, 0.06]},
  "particles": {"shape": {"length": 0.012, "width": 0.003}, "density": 1297,
                "initial": {"type": "generate", "count": 4, "settle": {"enabled": false}}},
  "gas": {"enabled": true, "cells": [100000, 100000, 100000]},
  "time": {"end": 0.001}
})";
const char* kHugeEndConfig = R"({
  "domain": {"size": [0.03, 0.03, 0.06]},
  "particles": {"shape": {"length": 0.012, "width": 0.003}, "density": 1297,
                "initial": {"type": "generate", "count": 4, "settle": {"enabled": false}}},
  "time": {"end": 1e300}
})";

// Values that are wrong for almost any option. No finite number above 1e-3 that a time option
// would take (0x10 is 16 for strtod, 1e3 is 1000 s): those would start real runs.
const std::vector<std::string> kGarbage = {
    "", "nan", "NaN", "-nan", "inf", "-inf", "infinity", "-0", "0", "-1", "-5", "1e308", "-1e308", "1e-308",
    "4.9e-324", "1e300", "9e15", "99999999999999999999999", "-99999999999999999999", "9223372036854775808",
    "abc", "1,5", " 1", "1 ", "--", "-", "--bogus", std::string(300, '9'), "\xff\xfe", "0.5.5", "1e", "e5", "+"};

class CliFuzz : public fluidbed::testing::ScratchDirTest {
 protected:
  CliFuzz() : ScratchDirTest("fluidbed_fuzz_") {}

  void SetUp() override {
    ScratchDirTest::SetUp();
    root_ = ::geteuid() == 0;
    dem_ = write("dem.json", kDemConfig).string();
    coupled_ = write("coupled.json", kCoupledConfig).string();
    gas_only_ = write("gas_only.json", kGasOnlyConfig).string();
    huge_grid_ = write("huge_grid.json", kHugeGridConfig).string();
    huge_end_ = write("huge_end.json", kHugeEndConfig).string();
    bad_json_ = write("bad.json", "{\"domain\": ").string();
    empty_ = write("empty.json", "").string();
    notes_ = write("notes.txt", "not a config\n").string();
    truncated_h5_ = write("truncated.h5", "\x89HDF\r\n\x1a\n").string();
    fs::create_directories(dir_ / "empty_dir");
    empty_dir_ = (dir_ / "empty_dir").string();
    missing_ = (dir_ / "missing" / "nothing.json").string();
    const char* python = std::getenv("FLUIDBED_FUZZ_PYTHON");
    if (!(python && std::string(python) == "real")) {
      const fs::path stub = write("python_stub", "#!/bin/sh\n"
                                                 "[ \"$1\" = -c ] && exit 0\n"
                                                 "echo 'Traceback (most recent call last):' >&2\n"
                                                 "echo '  File \"'\"$1\"'\", line 1' >&2\n"
                                                 "echo 'RuntimeError: the stand-in for Python draws nothing' >&2\n"
                                                 "exit 1\n");
      fs::permissions(stub, fs::perms::owner_all);
      env_.push_back("FLUIDBED_PYTHON=" + stub.string());
    }
    as_nobody_ = root_ && fs::exists("/usr/bin/setpriv");
    // Created everywhere, so that the lists are the same whoever runs them; for root without
    // setpriv they are just readable.
    {
      fs::create_directories(dir_ / "locked");
      write("locked_config.json", kDemConfig);
      fs::permissions(dir_ / "locked", fs::perms::none);
      fs::permissions(dir_ / "locked_config.json", fs::perms::none);
    }
  }
  void TearDown() override {
    if (fs::exists(dir_ / "locked")) {
      fs::permissions(dir_ / "locked", fs::perms::owner_all);
      fs::permissions(dir_ / "locked_config.json", fs::perms::owner_all);
    }
    ScratchDirTest::TearDown();
  }

  // A finished run to resume, analyse, export and plot.
  std::string make_run(const std::string& config, const std::string& name) {
    const fs::path out = dir_ / name;
    const CliOutcome r = run_cli({"run", config, "--threads", "1", "--output", out.string()}, dir_, 120.0, env_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out.string();
  }

  // Paths of every sort: the good ones first, then the mistakes.
  std::vector<std::string> bad_paths() const {
    std::vector<std::string> p = {"", missing_, notes_, notes_ + "/inside", empty_dir_, dir_.string(), truncated_h5_};
    p.push_back((dir_ / "locked").string());
    p.push_back((dir_ / "locked_config.json").string());
    return p;
  }

  struct Option {
    std::string name;
    std::vector<std::string> good;  // valid values (or the good paths)
    int values = 1;                 // how many values it takes; 0: a flag; -1: one or more
    double bad_fraction = 0.25;     // how often a value comes from kGarbage or the bad paths
    bool path = false;              // bad values from bad_paths() as well as kGarbage
  };
  struct Spec {
    std::string subcommand;
    std::vector<Option> positionals;  // each with values = 1 or -1
    std::vector<Option> options;
  };

  std::string value_for(const Option& o, Rng& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto pick = [&](const std::vector<std::string>& pool) { return pool[rng() % pool.size()]; };
    if (!o.good.empty() && u(rng) >= o.bad_fraction) return pick(o.good);
    if (o.path && u(rng) < 0.7) return pick(bad_paths());
    return pick(kGarbage);
  }

  void emit(const Option& o, Rng& rng, std::vector<std::string>& group, bool with_name) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (with_name) group.push_back(o.name);
    if (o.values == 0) return;
    int n = o.values > 0 ? o.values : (u(rng) < 0.6 ? 1 : 2 + static_cast<int>(rng() % 2));
    const double r = u(rng);
    if (r < 0.05) n = 0;  // the value forgotten
    else if (r < 0.09) n += 1;  // one too many
    for (int i = 0; i < n; ++i) group.push_back(value_for(o, rng));
  }

  std::vector<std::string> argument_list(const Spec& s, Rng& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::vector<std::string>> groups;
    for (const Option& p : s.positionals) {
      if (u(rng) < 0.07) continue;  // the required argument forgotten
      std::vector<std::string> g;
      emit(p, rng, g, false);
      if (!g.empty()) groups.push_back(g);
    }
    // Up to four different options; now and then one given twice.
    std::vector<std::size_t> order(s.options.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    order.resize(std::min<std::size_t>(order.size(), rng() % 5));
    if (!order.empty() && u(rng) < 0.08) order.push_back(order[rng() % order.size()]);
    for (const std::size_t i : order) {
      std::vector<std::string> g;
      emit(s.options[i], rng, g, true);
      groups.push_back(g);
    }
    if (u(rng) < 0.04) groups.push_back({u(rng) < 0.5 ? "--no-such-option" : "stray"});
    if (u(rng) < 0.02) groups.push_back({u(rng) < 0.5 ? "--help" : "-h"});
    // Positionals usually first, as people write them; sometimes anywhere.
    if (u(rng) < 0.3) std::shuffle(groups.begin(), groups.end(), rng);
    else if (groups.size() > s.positionals.size()) std::shuffle(groups.begin() + static_cast<std::ptrdiff_t>(std::min(groups.size(), s.positionals.size())), groups.end(), rng);
    std::vector<std::string> args;
    if (!s.subcommand.empty()) args.push_back(s.subcommand);
    for (const auto& g : groups) args.insert(args.end(), g.begin(), g.end());
    return args;
  }

  static std::string shown(const std::vector<std::string>& args) {
    std::string text = "fluidbed";
    for (const auto& a : args) text += " '" + a + "'";
    return text;
  }

  // Runs the lists; returns the number of cases per exit code.
  std::map<int, int> fuzz(const Spec& s) {
    Rng rng(fuzz_seed(s.subcommand));
    Rng who(fuzz_seed(s.subcommand) + 1);  // apart, so that the lists do not depend on it
    std::map<int, int> codes;
    const int cases = fuzz_cases();
    const auto start = std::chrono::steady_clock::now();
    int failures = 0;
    const bool verbose = std::getenv("FLUIDBED_FUZZ_VERBOSE") != nullptr;  // every list and its outcome
    for (int i = 0; i < cases; ++i) {
      const std::vector<std::string> args = argument_list(s, rng);
      std::vector<std::string> prefix;
      if (std::uniform_real_distribution<double>(0.0, 1.0)(who) < 0.15 && as_nobody_) {
        prefix = {"/usr/bin/setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"};
      }
      const CliOutcome r = run_cli(args, dir_, 120.0, env_, prefix);
      const std::string problem = invocation_problem(r, args);
      if (!problem.empty() && failures++ < 20) {
        ADD_FAILURE() << problem << "\n  " << (prefix.empty() ? "" : "(as nobody) ") << shown(args) << "\n  exit " << r.exit_code << ", stderr:\n"
                      << r.err << "  stdout (end): " << r.out.substr(r.out.size() > 400 ? r.out.size() - 400 : 0);
      }
      ++codes[r.exit_code];
      if (verbose) std::cout << r.exit_code << (prefix.empty() ? "  " : "  (as nobody) ") << shown(args) << "\n   " << r.err.substr(0, 300) << "\n";
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ostringstream summary;
    summary << "[fuzz] " << (s.subcommand.empty() ? "(no subcommand)" : s.subcommand) << ": " << cases
            << " argument lists in " << wall << " s; exit codes";
    for (const auto& [code, n] : codes) summary << " " << code << ": " << n;
    std::cout << summary.str() << std::endl;
    RecordProperty("cases", cases);
    RecordProperty("wall_s", std::to_string(wall));
    return codes;
  }

  // A generator that only ever produced usage errors, or never one, would test little.
  static void expect_both_kinds(const std::map<int, int>& codes) {
    int usage = 0, past = 0;
    for (const auto& [code, n] : codes) (code == 2 ? usage : past) += n;
    EXPECT_GT(usage, 0) << "no argument list was rejected";
    EXPECT_GT(past, 0) << "every argument list was rejected";
  }

  Option threads(const std::string& name = "--threads") const {
    return {name, {"1", "2", std::to_string(hardware_threads() + 1)}, 1, 0.2};
  }
  // Tiny simulated times only.
  static Option tiny_time(const std::string& name) { return {name, {"0", "0.0001", "0.0003", "1e-7"}, 1, 0.2}; }

  bool root_ = false, as_nobody_ = false;
  std::vector<std::string> env_;
  std::string dem_, coupled_, gas_only_, huge_grid_, huge_end_, bad_json_, empty_, notes_, truncated_h5_, empty_dir_,
      missing_;
};

TEST_F(CliFuzz, Run) {
  const std::string dem_run = make_run(dem_, "dem_run");
  const std::string coupled_run = make_run(coupled_, "coupled_run");
  Spec s{"run",
         {{"config", {dem_, dem_, dem_, coupled_, gas_only_, huge_grid_, huge_end_, bad_json_, empty_}, 1, 0.2, true}},
         {threads(),
          {"--output", {(dir_ / "out_a").string(), (dir_ / "out_b").string(), (dir_ / "new/deep/out").string()}, 1, 0.25, true},
          tiny_time("--end"),
          {"--resume", {dem_run, coupled_run}, 1, 0.3, true},
          {"--restart", {dem_run + "/checkpoint.h5", coupled_run + "/checkpoint.h5"}, 1, 0.3, true}}};
  expect_both_kinds(fuzz(s));
}

TEST_F(CliFuzz, Closures) {
  Spec s{"closures",
         {},
         {{"--re", {"1", "688", "1e-6", "1e6", "0.5"}, 1, 0.25},
          {"--re", {"1", "100"}, 1, 0.1},  // --re is required: offered twice as often
          {"--eps", {"1", "0.5", "1e-6", "0.4"}, 1, 0.25},
          {"--alpha", {"0", "45", "90", "30.5"}, -1, 0.2},
          {"--csv", {}, 0},
          {"--config", {dem_, coupled_, gas_only_}, 1, 0.3, true},
          {"--drag-voidage-exponent", {"1-chi", "2-chi", "3-chi", "2-CHI"}, 1, 0.25}}};
  expect_both_kinds(fuzz(s));
}

TEST_F(CliFuzz, Expansion) {
  const std::string dem_run = make_run(dem_, "dem_run");
  const std::string coupled_run = make_run(coupled_, "coupled_run");
  Spec s{"expansion",
         {{"run_dir", {coupled_run, coupled_run, dem_run}, -1, 0.3, true}},
         {{"--from", {"0", "0.0001", "0.0002", "1"}, 1, 0.25},
          {"--to", {"0.0003", "0.0005", "1"}, 1, 0.25},
          {"--csv", {}, 0}}};
  expect_both_kinds(fuzz(s));
}

TEST_F(CliFuzz, Analyze) {
  const std::string dem_run = make_run(dem_, "dem_run");
  const std::string coupled_run = make_run(coupled_, "coupled_run");
  Spec s{"analyze",
         {{"run_dir", {coupled_run, coupled_run, dem_run}, -1, 0.3, true}},
         {{"--from", {"0", "0.0001", "0.0002", "1"}, 1, 0.25},
          {"--to", {"0.0003", "0.0005", "1"}, 1, 0.25},
          {"--heights", {"0.01", "0.02", "0", "100"}, -1, 0.2},
          {"--row-y", {"0", "0.01", "0.03", "0.02"}, 2, 0.2},
          {"--source", {"auto", "online", "snapshots"}, 1, 0.2},
          {"--case", {"A", "B", "a,b", ""}, -1, 0.2},
          {"--out", {(dir_ / "analysis_out").string()}, 1, 0.3, true},
          {"--no-plots", {}, 0}}};
  expect_both_kinds(fuzz(s));
}

TEST_F(CliFuzz, Sweep) {
  const std::string sweep = write("sweep.json", R"({"base": ")" + dem_ + R"(", "output_dir": ")" +
                                                    (dir_ / "sweep_out").string() + R"(", "end_time": 0.0001,
      "runs": [{"name": "a", "override": {"particles.initial.seed": 2}}, {"name": "b", "override": {}}]})")
                                .string();
  Spec s{"sweep",
         {{"sweep_file", {sweep, sweep, bad_json_, empty_, dem_}, 1, 0.2, true}},
         {{"--jobs", {"1", "2", "3"}, 1, 0.25},
          threads(),
          {"--end", {"0.0001", "0.0002"}, 1, 0.2},
          {"--from", {"0", "0.0001", "1"}, 1, 0.25},
          {"--to", {"0.0001", "0.0002", "1"}, 1, 0.25},
          {"--no-plots", {}, 0},
          {"--no-analysis", {}, 0},
          {"--run", {"a", "b"}, 1, 0.3},
          {"--slurm", {}, 0},
          {"--partition", {"debug", "short,long"}, 1, 0.3},
          {"--time", {"00:10:00", "2-00", "30"}, 1, 0.3},
          {"--cpus-per-task", {"1", "2"}, 1, 0.25},
          {"--mem", {"4G", "500"}, 1, 0.3},
          {"--fluidbed", {FLUIDBED_BINARY}, 1, 0.3, true}}};
  expect_both_kinds(fuzz(s));
}

TEST_F(CliFuzz, Export) {
  const std::string dem_run = make_run(dem_, "dem_run");
  const std::string coupled_run = make_run(coupled_, "coupled_run");
  Spec s{"export",
         {{"run_dir", {coupled_run, dem_run}, 1, 0.3, true}},
         {{"--format", {"all", "xdmf", "ovito"}, 1, 0.2},
          {"--ovito-out", {(dir_ / "p.dump").string(), (dir_ / "new_dir/p.dump").string()}, 1, 0.3, true}}};
  expect_both_kinds(fuzz(s));
}

TEST_F(CliFuzz, Plot) {
  const std::string dem_run = make_run(dem_, "dem_run");
  const std::string coupled_run = make_run(coupled_, "coupled_run");
  // Mostly bad snapshots: a good one may start Python and matplotlib (a second or two).
  Spec s{"plot",
         {{"snapshot", {coupled_run + "/final.h5", dem_run + "/final.h5"}, 1, 0.9, true}},
         {{"--color", {"vz", "orientation"}, 1, 0.2},
          {"--out", {(dir_ / "q.png").string()}, 1, 0.3, true},
          {"--slab-y", {"0", "0.01", "0.03", "-1"}, 2, 0.2}}};
  expect_both_kinds(fuzz(s));
}

TEST_F(CliFuzz, Bench) {
  // No usable settled bed is ever offered (the default is relative to the scratch folder, where
  // there is none), so every case stops before the first timing run.
  Spec s{"bench",
         {},
         {{"--config", {dem_, coupled_}, 1, 0.25, true},
          {"--bed", {truncated_h5_, notes_}, 1, 0.25, true},
          {"--output", {(dir_ / "bench_out").string()}, 1, 0.3, true},
          {"--threads", {"1", "2"}, -1, 0.25},
          {"--tiles", {"1", "2", "8", "9"}, -1, 0.25},
          tiny_time("--paper-time"),
          {"--peers", {notes_}, 1, 0.3, true},
          {"--quick", {}, 0}}};
  expect_both_kinds(fuzz(s));
}

TEST_F(CliFuzz, NoSubcommand) {
  Spec s{"",
         {{"subcommand", {"run", "closures", "analyze", "expansion", "sweep", "export", "plot", "bench", "rn", "RUN"}, 1, 0.2}},
         {{"--help", {}, 0}, {"--version", {}, 0}, {"-h", {}, 0}, threads()}};
  expect_both_kinds(fuzz(s));
}

}  // namespace
}  // namespace fluidbed
