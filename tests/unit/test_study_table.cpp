// The study's ladder and tables (pierflow/study/study.hpp): rungs from the options, the convergence
// of each group, and the CSV, Markdown and SVG files written from a table.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include <fmt/format.h>

#include "pierflow/report/atomic_file.hpp"
#include "pierflow/study/study.hpp"
#include "report_scratch_dir.hpp"

using namespace pierflow;
using namespace pierflow::driver;
using namespace pierflow::study;
namespace fs = std::filesystem;

namespace {

StudyRun run(const std::string& group, double dx, double wall_s, std::optional<double> a,
             std::optional<double> b) {
  StudyRun r;
  r.group = group;
  r.kernel = "cubic-spline";
  r.h_over_dx = 1.3;
  r.dx_m = dx;
  r.fluid = static_cast<std::size_t>(std::lround(1e-3 / (dx * dx * dx)));
  r.boundary = 2 * r.fluid;
  r.steps = static_cast<long>(std::lround(1.0 / dx));
  r.wall_time_s = wall_s;
  r.cpu_time_s = 0.5 * wall_s;
  r.complete = true;
  r.run_dir = "dx" + std::to_string(dx);
  r.figures = {a, b};
  return r;
}

// Group "g1": figure A = 1 + dx^2 (monotone), B alternates. Group "g2, with comma": two runs.
StudyTable table() {
  StudyTable t;
  t.site = "synthetic";
  t.duration_s = 1.0;
  t.threads = 1;
  t.figures = {{"a_N", "figure A"}, {"b_m", "figure B"}};
  const std::string g1 = "g1";
  t.runs = {run(g1, 0.04, 1.0, 1.0016, 5.0), run(g1, 0.02, 8.0, 1.0004, 4.0),
            run(g1, 0.01, 64.0, 1.0001, 4.5), run("g2, with comma", 0.04, 2.0, 3.0, std::nullopt),
            run("g2, with comma", 0.02, 16.0, 2.0, std::nullopt)};
  return t;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    out.push_back(text.substr(start, end - start));
  }
  return out;
}

// The tiny study tank over two spacings, into `study`.
StudyRequest tiny_tank_ladder() {
  StudyRequest r;
  r.site_file = fs::path(PIERFLOW_SOURCE_DIR) / "tests/regression/data/tiny-tank-study.yaml";
  r.out_dir = "study";
  r.dx_m = {0.02, 0.025};
  return r;
}

}  // namespace

// A site of several piers whose governing pier changes with the spacing gives no sequence to
// extrapolate: the finest run's figure stays the reference.
TEST(StudyTable, NoExtrapolationAcrossDifferentPiers) {
  StudyTable t = table();
  for (StudyRun& r : t.runs) r.pier = "pier1";
  EXPECT_EQ(t.convergence()[0].extrapolation.status, ConvergenceStatus::monotone);
  t.runs[2].pier = "pier2";  // governs at dx 0.01 only
  const StudyConvergence c = t.convergence()[0];
  EXPECT_EQ(c.extrapolation.status, ConvergenceStatus::mixed_piers);
  EXPECT_FALSE(c.extrapolation.extrapolated);
  EXPECT_EQ(*c.finest_value, 1.0001);
  EXPECT_FALSE(error_reference(c)->extrapolated);
}

TEST(StudyTable, ConvergencePerGroupAndFigure) {
  const std::vector<StudyConvergence> c = table().convergence();
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].group, "g1");
  EXPECT_EQ(c[0].figure, 0u);
  EXPECT_EQ(c[0].extrapolation.status, ConvergenceStatus::monotone);
  EXPECT_NEAR(*c[0].extrapolation.order, 2.0, 1e-6);
  EXPECT_NEAR(*c[0].extrapolation.extrapolated, 1.0, 1e-9);
  EXPECT_EQ(*c[0].finest_dx_m, 0.01);
  EXPECT_EQ(c[1].extrapolation.status, ConvergenceStatus::not_monotone);
  EXPECT_EQ(*c[1].finest_value, 4.5);
  EXPECT_EQ(c[2].extrapolation.status, ConvergenceStatus::too_few_points);
  EXPECT_EQ(c[2].points, 2u);
  EXPECT_EQ(*c[2].finest_value, 2.0);
  EXPECT_EQ(c[3].points, 0u);
  EXPECT_FALSE(c[3].finest_value);
  EXPECT_FALSE(error_reference(c[3]));
  EXPECT_TRUE(error_reference(c[0])->extrapolated);
  EXPECT_FALSE(error_reference(c[1])->extrapolated);
}

TEST(StudyTable, IncompleteRunsDoNotCount) {
  StudyTable t = table();
  t.runs[2].complete = false;  // the finest of g1
  const std::vector<StudyConvergence> c = t.convergence();
  EXPECT_EQ(c[0].points, 2u);
  EXPECT_EQ(*c[0].finest_dx_m, 0.02);
  EXPECT_EQ(c[0].extrapolation.status, ConvergenceStatus::too_few_points);
}

TEST(StudyTable, WritesCsvMarkdownAndSvg) {
  report::test::ScratchDir dir;
  const std::vector<fs::path> files = write_study_tables(table(), dir.path());
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"study.csv", "study.md", "study.svg",
                                                     "study_convergence.csv"}));
  EXPECT_EQ(files.size(), 4u);

  const std::vector<std::string> runs = lines(report::read_file(dir / "study.csv"));
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0],
            "group,kernel,h_over_dx,eta_max_Pa_s,solver_tolerance_g,dx_m,particles_fluid,particles_boundary,steps,"
            "wall_time_s,cpu_time_s,complete,run_dir,a_N,a_N_change_vs_finest,a_N_error_vs_"
            "extrapolated,b_m,"
            "b_m_change_vs_finest,b_m_error_vs_extrapolated");
  // dx 0.04 of g1: A = 1.0016, +0.15 % against the finest 1.0001, +0.16 % against f0 = 1.
  EXPECT_EQ(runs[1].rfind("g1,cubic-spline,1.3,default,,0.04,16,32,25,1.000,0.500,true,", 0), 0u)
      << runs[1];
  EXPECT_NE(runs[1].find(",1.0016,0.00149985,0.0016,5,0.111111,"), std::string::npos) << runs[1];
  // The finest run of g1 against itself: 0; B of the finest: 0 against the finest, no f0.
  EXPECT_NE(runs[3].find(",1.0001,0,0.0001,4.5,0,"), std::string::npos) << runs[3];
  EXPECT_EQ(runs[4].rfind("\"g2, with comma\",", 0), 0u) << runs[4];
  EXPECT_NE(runs[4].find(",3,0.5,,,,"), std::string::npos) << runs[4];

  const std::vector<std::string> conv = lines(report::read_file(dir / "study_convergence.csv"));
  ASSERT_EQ(conv.size(), 5u);
  EXPECT_EQ(conv[0],
            "group,figure,points,status,order,extrapolated,finest_dx_m,finest_value,"
            "finest_error_vs_extrapolated");
  EXPECT_EQ(conv[1].rfind("g1,a_N,3,monotone,2,1,0.01,1.0001,0.0001", 0), 0u) << conv[1];
  EXPECT_EQ(conv[2], "g1,b_m,3,not monotone,,,0.01,4.5,");
  EXPECT_EQ(conv[3], "\"g2, with comma\",a_N,2,fewer than 3 points,,,0.02,2,");

  const std::string md = report::read_file(dir / "study.md");
  EXPECT_NE(md.find("# Resolution study: synthetic"), std::string::npos);
  EXPECT_NE(md.find("| g1 | 0.04 | 16 | 32 | 25 | 1.0 | 0.5 | 1.0016 | +0.15 % | +0.16 % | 5 | "
                    "+11.1 % | - |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| g1 | b_m | 3 | not monotone | - | - | 0.01 | 4.5 | - |"), std::string::npos)
      << md;

  const std::string svg = report::read_file(dir / "study.svg");
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  // a_N of g1 (two points against f0 plus the finest), b_m of g1 (two against the finest),
  // a_N of g2 (one point).
  std::size_t polylines = 0;
  for (std::size_t at = 0; (at = svg.find("<polyline", at)) != std::string::npos; ++at) ++polylines;
  EXPECT_EQ(polylines, 3u);
  EXPECT_NE(svg.find("a_N vs extrapolated"), std::string::npos);
  EXPECT_NE(svg.find("b_m vs finest"), std::string::npos);
}

TEST(StudyTable, EmptyTableStillGivesValidFiles) {
  report::test::ScratchDir dir;
  StudyTable t;
  t.site = "empty & <odd>";
  t.figures = {{"a_N", "figure A"}};
  write_study_tables(t, dir.path());
  EXPECT_EQ(lines(report::read_file(dir / "study.csv")).size(), 1u);
  const std::string svg = report::read_file(dir / "study.svg");
  EXPECT_NE(svg.find("empty &amp; &lt;odd&gt;"), std::string::npos);
  EXPECT_NE(svg.find("no error to plot"), std::string::npos);
}

TEST(StudyRungs, EveryCombinationCoarseToFine) {
  StudyRequest r;
  r.site_file = "site.yaml";
  r.dx_m = {0.02, 0.04, 0.03};
  r.kernels = {site::Kernel::cubic_spline, site::Kernel::wendland_c2};
  r.h_over_dx = {1.3};
  r.duration_s = 0.5;
  r.threads = 2;
  const std::vector<RunRequest> rungs = study_rungs(r);
  ASSERT_EQ(rungs.size(), 6u);
  EXPECT_EQ(*rungs[0].dx_m, 0.04);
  EXPECT_EQ(*rungs[2].dx_m, 0.02);
  EXPECT_EQ(*rungs[0].kernel, site::Kernel::cubic_spline);
  EXPECT_EQ(*rungs[3].kernel, site::Kernel::wendland_c2);
  EXPECT_EQ(*rungs[5].h_over_dx, 1.3);
  EXPECT_FALSE(rungs[0].eta_max_Pa_s);
  EXPECT_EQ(*rungs[0].duration_s, 0.5);
  EXPECT_EQ(rungs[0].threads, 2);
}

TEST(StudyRungs, RejectsLaddersThatCannotBeRun) {
  StudyRequest r;
  r.dx_m = {0.02};
  EXPECT_THROW(study_rungs(r), InputError);
  r.dx_m = {0.02, 0.02};
  EXPECT_THROW(study_rungs(r), InputError);
  r.dx_m = {0.02, -0.01};
  EXPECT_THROW(study_rungs(r), InputError);
  r.dx_m = {0.02, 0.03};
  r.eta_max_Pa_s = {100.0, 100.0};
  EXPECT_THROW(study_rungs(r), InputError);
}

// `--closure on,off`: two groups of the same spacings, each rung labelled and requesting its
// closure, each group holding the default cap of its own finest spacing, and group names that
// tell the closures apart (the scene is built, nothing is run).
TEST(StudyRungs, ClosureAxisMakesAGroupPerClosure) {
  StudyRequest r = tiny_tank_ladder();
  r.h_over_dx = {1.3, 1.5};
  r.closures = {site::TurbulenceClosure::on, site::TurbulenceClosure::off};
  std::vector<RunRequest> rungs = study_rungs(r);
  ASSERT_EQ(rungs.size(), 8u);
  const char* labels[] = {"dx0.025-h1.3-closure-on",  "dx0.02-h1.3-closure-on",
                          "dx0.025-h1.3-closure-off", "dx0.02-h1.3-closure-off",
                          "dx0.025-h1.5-closure-on",  "dx0.02-h1.5-closure-on",
                          "dx0.025-h1.5-closure-off", "dx0.02-h1.5-closure-off"};
  for (std::size_t k = 0; k < rungs.size(); ++k) {
    EXPECT_EQ(rungs[k].out_dir, fs::path("study") / labels[k]);
    EXPECT_EQ(*rungs[k].closure,
              (k / 2) % 2 == 0 ? site::TurbulenceClosure::on : site::TurbulenceClosure::off);
    EXPECT_FALSE(rungs[k].eta_max_Pa_s);
  }

  hold_caps_within_groups(r, rungs);
  std::vector<std::string> groups;
  for (std::size_t k = 0; k < rungs.size(); ++k) {
    const PreparedRun prepared = prepare_run(rungs[k]);
    EXPECT_EQ(prepared.scene.settings.smagorinsky_cs > 0.0,
              *rungs[k].closure == site::TurbulenceClosure::on)
        << labels[k];
    const std::string group = study_group_name(r, prepared);
    if (groups.empty() || groups.back() != group) groups.push_back(group);
    // Within a group the cap is that of its finest rung.
    RunRequest finest = rungs[k - k % 2 + 1];
    finest.eta_max_Pa_s.reset();
    EXPECT_EQ(*rungs[k].eta_max_Pa_s, prepare_run(finest).scene.settings.eta_max_Pa_s) << labels[k];
  }
  ASSERT_EQ(groups.size(), 4u);
  EXPECT_NE(groups[0].find(", closure on"), std::string::npos) << groups[0];
  EXPECT_NE(groups[1].find(", closure off"), std::string::npos) << groups[1];
  EXPECT_EQ(groups[0].substr(0, groups[0].find(", closure")),
            groups[1].substr(0, groups[1].find(", closure")));
  // The implicit step's cap does not follow h: every group has the same one.
  EXPECT_EQ(*rungs[1].eta_max_Pa_s, *rungs[5].eta_max_Pa_s);

  // Without the axis the names and labels stay as they were.
  r.closures.clear();
  r.h_over_dx.clear();
  const std::vector<RunRequest> plain = study_rungs(r);
  ASSERT_EQ(plain.size(), 2u);
  EXPECT_EQ(plain[0].out_dir, fs::path("study") / "dx0.025");
  EXPECT_FALSE(plain[0].closure);
  const std::string name = study_group_name(r, prepare_run(plain[1]));
  EXPECT_EQ(name.find("closure"), std::string::npos) << name;
  r.closures = {site::TurbulenceClosure::on, site::TurbulenceClosure::on};
  EXPECT_THROW(study_rungs(r), InputError);
}

// Caps that agree to four digits are two groups, not one: the names give the numbers in full.
TEST(StudyRungs, GroupNamesTellCloseCapsApart) {
  StudyRequest r = tiny_tank_ladder();
  r.eta_max_Pa_s = {1000.2, 1000.4};
  const std::vector<RunRequest> rungs = study_rungs(r);
  ASSERT_EQ(rungs.size(), 4u);
  std::set<std::string> groups;
  for (const RunRequest& rung : rungs) groups.insert(study_group_name(r, prepare_run(rung)));
  EXPECT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups.count("cubic-spline, h/dx 1.3, eta_max 1000.2 Pa s"), 1u);
}

// `--solver-tolerance 1e-3,1e-5`: a group per tolerance, each rung labelled and requesting its
// tolerance, group names that give it; a tolerance given twice is refused.
TEST(StudyRungs, SolverToleranceAxisMakesAGroupPerTolerance) {
  StudyRequest r = tiny_tank_ladder();
  r.implicit_tolerance = {1e-3, 1e-5};
  std::vector<RunRequest> rungs = study_rungs(r);
  ASSERT_EQ(rungs.size(), 4u);
  hold_caps_within_groups(r, rungs);
  const char* labels[] = {"dx0.025-tol0.001", "dx0.02-tol0.001", "dx0.025-tol1e-05",
                          "dx0.02-tol1e-05"};
  std::set<std::string> groups;
  for (std::size_t k = 0; k < rungs.size(); ++k) {
    EXPECT_EQ(rungs[k].out_dir, fs::path("study") / labels[k]);
    EXPECT_EQ(*rungs[k].implicit_tolerance, k < 2 ? 1e-3 : 1e-5);
    const PreparedRun prepared = prepare_run(rungs[k]);
    EXPECT_EQ(prepared.scene.settings.implicit_tolerance, k < 2 ? 1e-3 : 1e-5);
    groups.insert(study_group_name(r, prepared));
  }
  EXPECT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups.count("cubic-spline, h/dx 1.3, eta_max " +
                         fmt::format("{}", prepare_run(rungs[0]).scene.settings.eta_max_Pa_s) +
                         " Pa s, solver tolerance 1e-05 g"),
            1u);
  r.implicit_tolerance = {1e-4, 1e-4};
  EXPECT_THROW(study_rungs(r), InputError);
}
