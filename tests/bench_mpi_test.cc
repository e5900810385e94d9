// `carrt bench --mpi` on a build without MPI (tools/bench_mpi.cc compiled without
// CARRT_HAVE_MPI), the launcher detection and the options. The MPI runs themselves
// are the bench_mpi_* CTest cases (tests/bench_mpi_test.py).
#include "bench_mpi.hpp"

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <optional>
#include <string>

#include "carrt/engine/errors.hpp"

namespace carrt::bench {
namespace {

const char* const kLauncherVars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"};

/// Clears the launcher variables for one test and restores them afterwards.
class LauncherEnv : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* v : kLauncherVars) {
      const char* old = std::getenv(v);
      saved_.push_back(old ? std::optional<std::string>(old) : std::nullopt);
      unsetenv(v);
    }
  }
  void TearDown() override {
    for (std::size_t i = 0; i < saved_.size(); ++i) {
      if (saved_[i])
        setenv(kLauncherVars[i], saved_[i]->c_str(), 1);
      else
        unsetenv(kLauncherVars[i]);
    }
  }
  std::vector<std::optional<std::string>> saved_;
};

template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST_F(LauncherEnv, WorldSizeFromTheLaunchersVariables) {
  EXPECT_EQ(launcher_world_size(), 1);
  setenv("OMPI_COMM_WORLD_SIZE", "1", 1);
  EXPECT_EQ(launcher_world_size(), 1);
  setenv("OMPI_COMM_WORLD_SIZE", "4", 1);
  EXPECT_EQ(launcher_world_size(), 4);
  unsetenv("OMPI_COMM_WORLD_SIZE");
  setenv("PMI_SIZE", "3x", 1);  // not a number: ignored
  EXPECT_EQ(launcher_world_size(), 1);
  setenv("SLURM_STEP_NUM_TASKS", "8", 1);
  EXPECT_EQ(launcher_world_size(), 8);
}

TEST_F(LauncherEnv, MpiFlagOnABuildWithoutMpiIsAnInputError) {
  EXPECT_FALSE(mpi_built());
  CliOptions o;
  o.run.out_dir = "unused";
  MpiOptions m;
  m.mpi = true;
  const std::string what = input_error_of([&] { run_bench_cli(o, m, {}); });
  EXPECT_NE(what.find("built without MPI"), std::string::npos) << what;
  EXPECT_NE(what.find("libopenmpi-dev"), std::string::npos) << what;
}

TEST_F(LauncherEnv, SeveralLaunchedProcessesNeedTheMpiFlag) {
  setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
  CliOptions o;
  o.run.out_dir = "unused";
  const std::string what = input_error_of([&] { run_bench_cli(o, MpiOptions{}, {}); });
  EXPECT_NE(what.find("one of 2 MPI processes without --mpi"), std::string::npos) << what;
}

TEST_F(LauncherEnv, MpiOptionsWithoutTheFlagAreInputErrors) {
  CliOptions o;
  MpiOptions m;
  m.master_jobs = 0;
  EXPECT_NE(input_error_of([&] { run_bench_cli(o, m, {}); }).find("need --mpi"), std::string::npos);
  m = MpiOptions{};
  m.timeout_s = 10;
  EXPECT_NE(input_error_of([&] { run_bench_cli(o, m, {}); }).find("need --mpi"), std::string::npos);
  m = MpiOptions{};
  m.mpi = true;
  m.timeout_s = -5;
  EXPECT_NE(input_error_of([&] { run_bench_cli(o, m, {}); }).find("--mpi-timeout"),
            std::string::npos);
}

TEST(BenchMpiCli, OptionsParseAndTheTestHookIsHidden) {
  CLI::App app("t");
  MpiOptions m;
  add_mpi_cli_options(app, m);
  const char* argv[] = {
      "t", "--mpi", "--mpi-master-jobs", "0", "--mpi-timeout", "7.5", "--mpi-test-fail", "hang"};
  app.parse(8, const_cast<char**>(argv));
  EXPECT_TRUE(m.mpi);
  EXPECT_EQ(m.master_jobs, 0);
  EXPECT_DOUBLE_EQ(m.timeout_s, 7.5);
  EXPECT_EQ(m.test_fail, "hang");
  EXPECT_EQ(app.help().find("mpi-test-fail"), std::string::npos);
  EXPECT_NE(app.help().find("--mpi-timeout"), std::string::npos);

  CLI::App bad("t");
  MpiOptions m2;
  add_mpi_cli_options(bad, m2);
  const char* argv2[] = {"t", "--mpi-test-fail", "sometimes"};
  EXPECT_THROW(bad.parse(3, const_cast<char**>(argv2)), CLI::ValidationError);
}

}  // namespace
}  // namespace carrt::bench
