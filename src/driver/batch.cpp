#include "pierflow/driver/batch.hpp"

#include <algorithm>
#include <charconv>
#include <map>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <nlohmann/json.hpp>

#include "pierflow/pages/pages.hpp"
#include "pierflow/report/json.hpp"
#include "pierflow/report/quantity.hpp"

namespace pierflow::driver {
namespace fs = std::filesystem;

Shard parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  Shard s;
  auto parse = [&](std::string_view part, std::size_t& value) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    return ec == std::errc() && end == part.data() + part.size();
  };
  const std::string_view all(text);
  if (slash == std::string::npos || !parse(all.substr(0, slash), s.index) ||
      !parse(all.substr(slash + 1), s.count) || s.count == 0 || s.index == 0 || s.index > s.count) {
    throw InputError(fmt::format("--shard: expected i/n with 1 <= i <= n, got '{}'", text));
  }
  return s;
}

std::vector<fs::path> shard_sites(std::vector<fs::path> sites, const Shard& shard) {
  std::sort(sites.begin(), sites.end());
  std::vector<fs::path> mine;
  for (std::size_t k = 0; k < sites.size(); ++k) {
    if (k % shard.count + 1 == shard.index) mine.push_back(sites[k]);
  }
  return mine;
}

namespace {

// The run directories that more than one site of the batch would write (two site files with one
// site.name), each with its site files. All the batch's sites are read, not only a shard's, so
// that every shard refuses the same sites; a site file that cannot be read is left to its run.
std::map<std::string, std::vector<fs::path>> shared_run_dirs(const BatchRequest& request) {
  std::map<std::string, std::vector<fs::path>> by_dir;
  for (const fs::path& site : request.sites) {
    RunRequest r = request.overrides;
    r.site_file = site;
    try {
      by_dir[default_run_dir_name(r)].push_back(site);
    } catch (const std::exception&) {
    }
  }
  std::erase_if(by_dir, [](const auto& entry) { return entry.second.size() < 2; });
  return by_dir;
}

// The site's outcome on one line, named as in the index (pages::batch_site_label):
// "   sites/t.yaml (tiny-tank): complete, verdict pass, peak load 12.3 N on the impact face,
// blockage low", "   ...: not assessed (exit code 4): <why>" or "   sites/b.yaml: failed (exit
// code 2): <the error's first line>".
std::string outcome_line(const pages::BatchEntry& e, int code) {
  const std::string name = pages::batch_site_label(e);
  if (e.status == "complete") {
    std::string line = fmt::format("   {}: complete", name);
    if (!e.verdict.empty()) line += fmt::format(", verdict {}", e.verdict);
    if (e.peak_N) {
      line += fmt::format(", peak load {} on the impact face, blockage {}",
                          report::format_force(*e.peak_N), e.blockage);
    }
    return line;
  }
  const std::string error = e.error.substr(0, e.error.find('\n'));
  if (e.status == "interrupted") return fmt::format("   {}: interrupted", name);
  return fmt::format("   {}: {} (exit code {}){}{}", name, e.status, code,
                     error.empty() ? "" : ": ", error);
}

}  // namespace

int run_batch(const BatchRequest& request, std::ostream& out, std::ostream& err,
              const std::atomic<int>* stop_signal) {
  const std::vector<fs::path> sites =
      request.shard ? shard_sites(request.sites, *request.shard) : request.sites;
  const std::map<std::string, std::vector<fs::path>> shared = shared_run_dirs(request);
  const std::string shard_label =
      request.shard ? fmt::format("{}/{}", request.shard->index, request.shard->count) : "";
  fmt::print(out, "pierflow batch: {} site(s){}\n", sites.size(),
             shard_label.empty() ? "" : " in shard " + shard_label);
  std::vector<pages::BatchEntry> entries;
  int code = kExitOk;
  for (const fs::path& site : sites) {
    pages::BatchEntry e;
    e.site_file = site.string();
    if (stop_signal && stop_signal->load() != 0) {
      e.status = "not run";
      e.error = "the batch was interrupted";
      fmt::print(out, "   {}: not run: the batch was interrupted\n", site.string());
      entries.push_back(e);
      if (code == kExitOk) code = kExitInterrupted;
      continue;
    }
    int site_code = kExitOk;
    try {
      RunRequest r = request.overrides;
      r.site_file = site;
      r.out_dir.reset();
      PreparedRun prepared = prepare_run(r);
      prepared.run_dir = request.out_dir / prepared.run_dir.filename();
      if (const auto s = shared.find(prepared.run_dir.filename().string()); s != shared.end()) {
        std::vector<std::string> files;
        for (const fs::path& f : s->second) files.push_back(f.string());
        throw InputError(fmt::format(
            "{}: site.name '{}' gives the run directory {}, which the batch's sites {} would all "
            "write; give each site a name of its own",
            site.string(), prepared.site.name, prepared.run_dir.string(), fmt::join(files, ", ")));
      }
      e.site_name = prepared.site.name;
      e.run_dir = prepared.run_dir.filename();
      fmt::print(out, "== {} ({}) -> {}\n", prepared.site.name, site.string(),
                 prepared.run_dir.string());
      out.flush();
      RunControl control;
      control.progress = &err;
      control.progress_style = ProgressStyle::lines;
      control.stop_signal = stop_signal;
      const RunOutcome outcome = execute_run(prepared, control);
      site_code = exit_code(outcome);
      e.status = outcome.status == RunStatus::complete ? "complete" : "failed";
      e.error = outcome.error;
      if (outcome.status == RunStatus::interrupted) e.status = "interrupted";
      if (outcome.verdict == assess::Outcome::not_assessed) {
        e.status = "not assessed";
        e.error = outcome.verdict_why;
      }
      if (outcome.status == RunStatus::complete && outcome.verdict) {
        // execute_run() assessed the completed run; the index takes its figures from there.
        const nlohmann::json summary = report::read_json_file(outcome.summary_path);
        e.verdict = summary.at("verdict").at("outcome").get<std::string>();
        for (const nlohmann::json& c : summary.at("verdict").at("failing")) {
          e.failing.push_back(c.at("check").get<std::string>() + ", " +
                              c.at("pier").get<std::string>());
        }
        const auto number = [](const nlohmann::json& v) {
          return v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt;
        };
        e.peak_N = summary.at("loads").at("peak_N").get<double>();
        e.static_N = number(summary.at("loads").at("static_N"));
        e.net_peak_N = summary.at("net_loads").at("peak_N").get<double>();
        e.net_static_N = number(summary.at("net_loads").at("static_N"));
        const nlohmann::json& pier_loads = summary.at("pier_loads");
        if (pier_loads.at("available").get<bool>()) {
          e.moment_peak_N_m = pier_loads.at("overturning_moment").at("peak_N_m").get<double>();
        }
        e.blockage = summary.at("risk").at("blockage").get<std::string>();
      }
    } catch (const site::SiteError& ex) {
      e.status = "failed";
      e.error = "bad site file";  // then its diagnostics, a line each
      for (const site::Diagnostic& d : ex.diagnostics()) {
        err << site::to_string(d) << '\n';
        e.error += "\n" + site::to_string(d);
      }
      site_code = kExitBadInput;
    } catch (const InputError& ex) {
      fmt::print(err, "pierflow: error: {}\n", ex.what());
      e.status = "failed";
      e.error = ex.what();
      site_code = kExitBadInput;
    } catch (const std::exception& ex) {
      fmt::print(err, "pierflow: error: {}\n", ex.what());
      e.status = "failed";
      e.error = ex.what();
      site_code = kExitFailure;
    }
    if (code == kExitOk) code = site_code;
    fmt::print(out, "{}\n", outcome_line(e, site_code));
    out.flush();
    entries.push_back(std::move(e));
  }
  fs::create_directories(request.out_dir);
  const std::string index =
      request.shard ? fmt::format("index-{}-of-{}", request.shard->index, request.shard->count)
                    : "index";
  pages::write_batch_index(entries, shard_label, request.out_dir, index);
  fmt::print(out, "index: {}\n", (request.out_dir / (index + ".html")).string());
  return code;
}

}  // namespace pierflow::driver
