// Run checkpoint files: what is written reads back; a damaged, truncated or foreign file is
// refused with its name; a kill while a checkpoint is written leaves the previous one whole.
// And the continued outputs a resumed run relies on: AtomicFile::resume, CsvSeriesWriter at a
// position.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "pierflow/driver/checkpoint.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/csv.hpp"
#include "pierflow/rundir/layout.hpp"
#include "report_scratch_dir.hpp"

using namespace pierflow;
namespace fs = std::filesystem;
using report::test::ScratchDir;

namespace {

// A checkpoint whose every part is derived from `n`, so that a read-back one tells which it was.
driver::RunCheckpoint numbered(long n, std::size_t state_bytes = 4096) {
  driver::RunCheckpoint c;
  c.request.site_file = "sites/flume-case4.yaml";
  c.request.preset = site::Preset::quick;
  c.request.duration_s = 0.5;
  c.request.kernel = site::Kernel::wendland_c2;
  c.request.h_over_dx = 1.5;
  c.request.eta_max_Pa_s = 400.0;
  c.request.closure = site::TurbulenceClosure::off;
  c.request.artificial_viscosity_alpha = 0.0;
  c.request.threads = 2;
  c.steps = n;
  c.time_s = 1e-4 * static_cast<double>(n);
  c.wall_time_s = 12.5;
  c.sampler = probe::PierSampler::State{
      n + 1, {static_cast<std::size_t>(n), static_cast<std::uintmax_t>(1000 + n)}};
  c.snapshots.next_index = 3;
  c.snapshots.written = {{0.0, "snapshots/snapshot_00000.vtu"},
                         {0.1 + 1e-17, "snapshots/snapshot_00001.vtu"}};
  c.solver_state.resize(state_bytes);
  for (std::size_t i = 0; i < state_bytes; ++i) c.solver_state[i] = static_cast<char>(n + i);
  return c;
}

void expect_same(const driver::RunCheckpoint& a, const driver::RunCheckpoint& b) {
  EXPECT_EQ(a.request.site_file, b.request.site_file);
  EXPECT_EQ(a.request.preset, b.request.preset);
  EXPECT_EQ(a.request.dx_m, b.request.dx_m);
  EXPECT_EQ(a.request.duration_s, b.request.duration_s);
  EXPECT_EQ(a.request.kernel, b.request.kernel);
  EXPECT_EQ(a.request.h_over_dx, b.request.h_over_dx);
  EXPECT_EQ(a.request.eta_max_Pa_s, b.request.eta_max_Pa_s);
  EXPECT_EQ(a.request.closure, b.request.closure);
  EXPECT_EQ(a.request.artificial_viscosity_alpha, b.request.artificial_viscosity_alpha);
  EXPECT_EQ(a.request.threads, b.request.threads);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.wall_time_s, b.wall_time_s);
  ASSERT_TRUE(b.sampler.has_value());
  EXPECT_EQ(a.sampler->next_index, b.sampler->next_index);
  EXPECT_EQ(a.sampler->position.rows, b.sampler->position.rows);
  EXPECT_EQ(a.sampler->position.bytes, b.sampler->position.bytes);
  EXPECT_EQ(a.snapshots.next_index, b.snapshots.next_index);
  ASSERT_EQ(a.snapshots.written.size(), b.snapshots.written.size());
  for (std::size_t k = 0; k < a.snapshots.written.size(); ++k) {
    EXPECT_EQ(a.snapshots.written[k].time_s, b.snapshots.written[k].time_s);  // bit for bit
    EXPECT_EQ(a.snapshots.written[k].file, b.snapshots.written[k].file);
  }
  EXPECT_EQ(a.solver_state, b.solver_state);
}

std::string refusal(const fs::path& file) {
  try {
    driver::read_checkpoint(file);
  } catch (const driver::InputError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(RunCheckpoint, ReadsBackWhatWasWritten) {
  ScratchDir dir;
  const driver::RunCheckpoint c = numbered(7);
  driver::write_checkpoint(dir.path(), c);
  expect_same(c, driver::read_checkpoint(dir / rundir::kCheckpointFile));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{rundir::kCheckpointFile});

  driver::RunCheckpoint no_piers = numbered(8);
  no_piers.sampler.reset();
  no_piers.request.preset.reset();
  no_piers.request.dx_m = 0.025;
  no_piers.request.closure = site::TurbulenceClosure::on;
  no_piers.request.artificial_viscosity_alpha.reset();
  driver::write_checkpoint(dir.path(), no_piers);
  const driver::RunCheckpoint back = driver::read_checkpoint(dir / rundir::kCheckpointFile);
  EXPECT_FALSE(back.sampler.has_value());
  EXPECT_FALSE(back.request.preset.has_value());
  EXPECT_EQ(back.request.dx_m, 0.025);
  EXPECT_EQ(back.request.closure, site::TurbulenceClosure::on);
  EXPECT_FALSE(back.request.artificial_viscosity_alpha.has_value());
}

TEST(RunCheckpoint, RefusesDamagedFiles) {
  ScratchDir dir;
  const fs::path file = dir / rundir::kCheckpointFile;
  EXPECT_NE(refusal(file).find("cannot read the checkpoint"), std::string::npos) << refusal(file);
  driver::write_checkpoint(dir.path(), numbered(3));
  const std::string good = report::read_file(file);

  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x10;
  report::write_file_atomic(file, flipped);
  EXPECT_EQ(refusal(file), file.string() + ": not a usable checkpoint: its checksum fails");

  report::write_file_atomic(file, good.substr(0, good.size() - 100));
  EXPECT_NE(refusal(file).find("not a usable checkpoint"), std::string::npos) << refusal(file);

  report::write_file_atomic(file, "site: {name: x}\n");
  EXPECT_EQ(refusal(file), file.string() +
                               ": not a usable checkpoint: it does not start with the checkpoint "
                               "line");
}

// A child writes checkpoints 0, 1, 2, ... of 8 MiB each as fast as it can and is killed with
// SIGKILL, most likely in the middle of one: the file left is always a whole checkpoint.
TEST(RunCheckpoint, KillWhileWritingLeavesThePreviousWhole) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    ScratchDir dir;
    driver::write_checkpoint(dir.path(), numbered(0, 8u << 20));
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (long n = 1;; ++n) driver::write_checkpoint(dir.path(), numbered(n, 8u << 20));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(150 + 70 * attempt));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    const driver::RunCheckpoint back = driver::read_checkpoint(dir / rundir::kCheckpointFile);
    expect_same(numbered(back.steps, 8u << 20), back);
  }
}

TEST(AtomicFileResume, ContinuesAfterTheKeptBytes) {
  ScratchDir dir;
  report::write_file_atomic(dir / "part", "0123456789");
  {
    report::AtomicFile f = report::AtomicFile::resume(dir / "final", dir / "part", 4,
                                                      report::OnAbandon::keep_temporary);
    f.stream() << "abc";
    f.commit();
  }
  EXPECT_EQ(report::read_file(dir / "final"), "0123abc");
  EXPECT_FALSE(fs::exists(dir / "part"));
  report::write_file_atomic(dir / "part", "01");
  EXPECT_THROW(
      report::AtomicFile::resume(dir / "final", dir / "part", 3, report::OnAbandon::keep_temporary),
      std::system_error);
  EXPECT_THROW(report::AtomicFile::resume(dir / "final", dir / "missing", 0,
                                          report::OnAbandon::keep_temporary),
               std::system_error);
}

TEST(CsvSeriesResume, ContinuesAtAPositionFromThePartialOrTheCommittedFile) {
  ScratchDir dir;
  const fs::path path = dir / "series.csv";
  report::CsvSeriesWriter::Position at;
  {
    report::CsvSeriesWriter w(path, {"t_s", "F_N"});
    w.append({0.0, 1.0});
    at = w.position();
    w.append({0.5, 2.0});  // after the checkpoint: cut off on resume
    w.flush();
  }
  EXPECT_EQ(at.rows, 1u);
  EXPECT_EQ(at.bytes, std::string("t_s,F_N\n0,1\n").size());
  {
    report::CsvSeriesWriter w(path, {"t_s", "F_N"}, at);  // from series.csv.partial
    EXPECT_EQ(w.rows(), 1u);
    w.append({0.25, 3.0});
    w.commit();
  }
  EXPECT_EQ(report::read_file(path), "t_s,F_N\n0,1\n0.25,3\n");
  {
    report::CsvSeriesWriter w(path, {"t_s", "F_N"}, at);  // from the committed series.csv
    w.append({0.125, 4.0});
    w.flush();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(report::read_file(dir / "series.csv.partial"), "t_s,F_N\n0,1\n0.125,4\n");
}
