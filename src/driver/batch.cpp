#include "pierflow/driver/batch.hpp"

#include <algorithm>
#include <charconv>
#include <map>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <nlohmann/json.hpp>

#include "pierflow/driver/assess_dir.hpp"
#include "pierflow/pages/pages.hpp"
#include "pierflow/report/json.hpp"
#include "pierflow/report/quantity.hpp"
#include "pierflow/rundir/layout.hpp"
#include "pierflow/rundir/run_dir.hpp"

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

// The file of `site` as the batch reads it: against the directory the batch was started in.
fs::path site_file(const BatchRequest& request, const fs::path& site) {
  return site.is_relative() && !request.base_dir.empty() ? request.base_dir / site : site;
}

// The run directories that more than one site of the batch would write (two site files with one
// site.name), each with its site files. All the batch's sites are read, not only a shard's, so
// that every shard refuses the same sites; a site file that cannot be read is left to its run.
std::map<std::string, std::vector<fs::path>> shared_run_dirs(const BatchRequest& request) {
  std::map<std::string, std::vector<fs::path>> by_dir;
  for (const fs::path& site : request.sites) {
    RunRequest r = request.overrides;
    r.site_file = site_file(request, site);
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

// The index's figures of a completed, assessed run from its summary.json.
void entry_from_summary(pages::BatchEntry& e, const nlohmann::json& summary) {
  e.status = "complete";
  if (!summary.contains("verdict")) return;  // a scene without piers: nothing assessed
  e.verdict = summary.at("verdict").at("outcome").get<std::string>();
  if (e.verdict == "not assessed") {
    e.status = "not assessed";
    e.error = summary.at("verdict").value("why", std::string());
    return;
  }
  for (const nlohmann::json& c : summary.at("verdict").at("failing")) {
    e.failing.push_back(c.at("check").get<std::string>() + ", " + c.at("pier").get<std::string>());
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

// Runs one site of the batch and fills its entry; returns the site's exit code.
int run_one(const PreparedRun& prepared, std::ostream& err, const std::atomic<int>* stop_signal,
            pages::BatchEntry& e) {
  RunControl control;
  control.progress = &err;
  control.progress_style = ProgressStyle::lines;
  control.stop_signal = stop_signal;
  const RunOutcome outcome = execute_run(prepared, control);
  e.status = outcome.status == RunStatus::complete ? "complete" : "failed";
  e.error = outcome.error;
  if (outcome.status == RunStatus::interrupted) e.status = "interrupted";
  if (outcome.status == RunStatus::complete && outcome.verdict) {
    // execute_run() assessed the completed run; the index takes its figures from there.
    entry_from_summary(e, report::read_json_file(outcome.summary_path));
  }
  return exit_code(outcome);
}

nlohmann::json overrides_json(const RunRequest& r) {
  const auto optional = [](const auto& v) { return v ? nlohmann::json(*v) : nlohmann::json(); };
  return {
      {"preset",
       r.preset ? nlohmann::json(std::string(site::to_string(*r.preset))) : nlohmann::json()},
      {"dx_m", optional(r.dx_m)},
      {"duration_s", optional(r.duration_s)},
      {"closure",
       r.closure ? nlohmann::json(std::string(site::to_string(*r.closure))) : nlohmann::json()},
      {"artificial_viscosity_alpha", optional(r.artificial_viscosity_alpha)},
      {"threads", r.threads},
      {"force", r.force},
      {"confirmed", r.confirmed},
  };
}

RunRequest overrides_from_json(const nlohmann::json& j) {
  RunRequest r;
  const auto optional = [&](const char* key, std::optional<double>& v) {
    if (j.at(key).is_number()) v = j.at(key).get<double>();
  };
  if (j.at("preset").is_string()) r.preset = parse_preset(j.at("preset"), "preset");
  optional("dx_m", r.dx_m);
  optional("duration_s", r.duration_s);
  if (j.at("closure").is_string()) r.closure = parse_closure(j.at("closure"), "closure");
  optional("artificial_viscosity_alpha", r.artificial_viscosity_alpha);
  r.threads = j.at("threads").get<int>();
  r.force = j.at("force").get<bool>();
  r.confirmed = j.at("confirmed").get<bool>();
  return r;
}

constexpr int kBatchFileFormat = 1;

// The batch file: every site of the batch as given (a shard finds its own again by sharding
// them), the directory they are read against, the shard, the overrides and the run directories
// completed so far; what `--resume` continues. Rewritten after every site that completes.
void write_batch_file(const BatchRequest& request, const std::string& shard_label) {
  nlohmann::json list = nlohmann::json::array();
  for (const fs::path& s : request.sites) list.push_back(s.string());
  const nlohmann::json batch = {
      {"format", kBatchFileFormat},
      {"base_dir", (request.base_dir.empty() ? fs::current_path() : request.base_dir).string()},
      {"sites", list},
      {"shard", shard_label.empty() ? nlohmann::json() : nlohmann::json(shard_label)},
      {"overrides", overrides_json(request.overrides)},
      {"completed", request.completed}};
  report::write_json_file(request.out_dir / batch_file_name(request.shard), batch);
}

// A completed run in `run_dir` that the resumed batch keeps: with --force only one this batch
// completed, not one from before it, which is replaced.
bool kept_on_resume(const BatchRequest& request, const fs::path& run_dir) {
  if (!rundir::holds_completed_run(run_dir)) return false;
  return !request.overrides.force ||
         std::find(request.completed.begin(), request.completed.end(),
                   run_dir.filename().string()) != request.completed.end();
}

// The entry of a kept run, from its own files (not the site file, which may have changed since);
// assessed again when its assessment had failed. Returns the site's exit code.
int keep_completed(const fs::path& run_dir, pages::BatchEntry& e) {
  e.site_name = rundir::read_parameters(run_dir).at("site").at("name").get<std::string>();
  e.run_dir = run_dir.filename();
  nlohmann::json summary = rundir::read_summary(run_dir);
  if (summary.at("run").value("stopped", std::string()) == "error") {
    assess_directory(run_dir, nullptr);  // what it throws lists the site as failed
    summary = rundir::read_summary(run_dir);
  }
  entry_from_summary(e, summary);
  return e.verdict == "not assessed" ? kExitNotAssessed : kExitOk;
}

}  // namespace

std::string batch_file_name(const std::optional<Shard>& shard) {
  return shard ? fmt::format("batch-{}-of-{}.json", shard->index, shard->count) : "batch.json";
}

int run_batch(const BatchRequest& given, std::ostream& out, std::ostream& err,
              const std::atomic<int>* stop_signal) {
  BatchRequest request = given;
  const std::vector<fs::path> sites =
      request.shard ? shard_sites(request.sites, *request.shard) : request.sites;
  const std::map<std::string, std::vector<fs::path>> shared = shared_run_dirs(request);
  const std::string shard_label =
      request.shard ? fmt::format("{}/{}", request.shard->index, request.shard->count) : "";
  fmt::print(out, "pierflow batch: {} site(s){}{}\n", sites.size(),
             shard_label.empty() ? "" : " in shard " + shard_label,
             request.resume ? ", continued" : "");
  fs::create_directories(request.out_dir);
  if (!request.resume) {
    request.base_dir = fs::current_path();
    write_batch_file(request, shard_label);
  }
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
      r.site_file = site_file(request, site);
      r.out_dir.reset();
      const fs::path run_dir = request.out_dir / default_run_dir_name(r);
      const auto shared_dir = shared.find(run_dir.filename().string());
      if (shared_dir != shared.end()) {
        std::vector<std::string> files;
        for (const fs::path& f : shared_dir->second) files.push_back(f.string());
        throw InputError(fmt::format(
            "{}: site.name '{}' gives the run directory {}, which the batch's sites {} would "
            "all write; give each site a name of its own",
            site.string(), requested_site(r).name, run_dir.string(), fmt::join(files, ", ")));
      }
      if (request.resume && kept_on_resume(request, run_dir)) {
        // done before the batch stopped: its figures as its summary has them
        site_code = keep_completed(run_dir, e);
        fmt::print(out, "== {} ({}) -> {}: completed before, kept\n", e.site_name, site.string(),
                   run_dir.string());
      } else {
        const bool continued = request.resume && fs::exists(run_dir / rundir::kCheckpointFile);
        PreparedRun prepared =
            continued ? prepare_resume(run_dir, request.overrides) : prepare_run(r);
        prepared.run_dir = run_dir;
        e.site_name = prepared.site.name;
        e.run_dir = run_dir.filename();
        fmt::print(out, "== {} ({}) -> {}{}\n", prepared.site.name, site.string(), run_dir.string(),
                   continued ? ", resumed from its checkpoint" : "");
        out.flush();
        site_code = run_one(prepared, err, stop_signal, e);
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
    if (e.status == "complete" || e.status == "not assessed") {
      const std::string name = e.run_dir.string();
      if (std::find(request.completed.begin(), request.completed.end(), name) ==
          request.completed.end()) {
        request.completed.push_back(name);
        write_batch_file(request, shard_label);
      }
    }
    fmt::print(out, "{}\n", outcome_line(e, site_code));
    out.flush();
    entries.push_back(std::move(e));
  }
  const std::string index =
      request.shard ? fmt::format("index-{}-of-{}", request.shard->index, request.shard->count)
                    : "index";
  pages::write_batch_index(entries, shard_label, request.out_dir, index);
  fmt::print(out, "index: {}\n", (request.out_dir / (index + ".html")).string());
  if (stop_signal && stop_signal->load() != 0) {
    fmt::print(err, "to resume the batch: pierflow batch --resume {}{}\n",
               shell_word(request.out_dir.string()),
               shard_label.empty() ? "" : " --shard " + shard_label);
  }
  return code;
}

BatchRequest resume_batch(const fs::path& dir, const std::optional<Shard>& shard, int threads) {
  const fs::path file = dir / batch_file_name(shard);
  if (!fs::is_regular_file(file)) {
    throw InputError(fmt::format("{}: holds no {}, so there is no batch{} to resume", dir.string(),
                                 file.filename().string(), shard ? " shard" : ""));
  }
  try {
    const nlohmann::json j = report::read_json_file(file);
    if (j.at("format").get<int>() != kBatchFileFormat) {
      throw InputError(fmt::format(
          "{}: a batch file of format {}, which this pierflow does not continue; start the batch "
          "again",
          file.string(), j.at("format").get<int>()));
    }
    BatchRequest request;
    request.resume = true;
    request.out_dir = dir;
    request.base_dir = j.at("base_dir").get<std::string>();
    for (const nlohmann::json& s : j.at("sites")) request.sites.emplace_back(s.get<std::string>());
    request.shard = shard;
    request.overrides = overrides_from_json(j.at("overrides"));
    request.completed = j.at("completed").get<std::vector<std::string>>();
    if (threads > 0) request.overrides.threads = threads;
    return request;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(
        fmt::format("{}: not a batch file this pierflow reads ({})", file.string(), e.what()));
  }
}

}  // namespace pierflow::driver
