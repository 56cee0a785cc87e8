// `pierflow compare`: several runs side by side.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pierflow/pages/pages.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/svg.hpp"
#include "pierflow/version.hpp"
#include "pierflow/report/quantity.hpp"
#include "summary_rows.hpp"

namespace pierflow::pages {
namespace fs = std::filesystem;
using report::escape_xml;

namespace {
constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                    "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
const char* colour(std::size_t k) {
  return kColours[k % std::size(kColours)];
}

// `text` as one Markdown table cell: `|` escaped, line breaks as <br>.
std::string markdown_cell(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += "<br>";
    } else if (c != '\r') {
      out += c;
    }
  }
  return out;
}

// `text` as HTML: escaped, line breaks as <br>.
std::string html_lines(std::string_view text) {
  std::string out = escape_xml(text);
  for (std::size_t at = out.find('\n'); at != std::string::npos; at = out.find('\n', at)) {
    out.replace(at, 1, "<br>");
  }
  return out;
}
}  // namespace

std::string batch_site_label(const BatchEntry& entry) {
  return entry.site_name.empty() ? entry.site_file
                                 : fmt::format("{} ({})", entry.site_file, entry.site_name);
}

void write_comparison(const std::vector<const assess::Assessment*>& runs,
                      const std::vector<std::string>& names, const fs::path& out_dir) {
  fs::create_directories(out_dir / kFiguresDir);
  report::SvgLinePlot force;
  force.title = "Filtered streamwise force on the impact face, runs overlaid";
  force.x_label = "time t (s)";
  report::SvgLinePlot length, width;
  length.title = "Vacuum-zone length";
  width.title = "Vacuum-zone width";
  length.x_label = width.x_label = "time t (s)";
  length.y_label = "length, streamwise (m)";
  width.y_label = "width, across (m)";
  length.width_px = width.width_px = 480;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const assess::PierAssessment& p = runs[k]->main();
    // a series of format 1 has only the whole pier's force: dashed
    const bool face = p.load_component == assess::LoadComponent::impact_face;
    force.series.push_back({face ? names[k] : names[k] + " (whole pier, net)", p.t_s,
                            p.loads.filtered_N, colour(k), 1.8, !face});
    if (p.loads.reached) {
      force.markers.push_back(
          {p.loads.peak_time_s, p.loads.peak_N, format_force(p.loads.peak_N), colour(k)});
    }
    std::vector<double> t, l, w;
    for (const assess::WakeExtent& e : p.vacuum.history) {
      t.push_back(e.t_s);
      l.push_back(e.length_m);
      w.push_back(e.width_m);
    }
    length.series.push_back({names[k], t, l, colour(k), 1.8, false});
    width.series.push_back({names[k], t, w, colour(k), 1.8, false});
  }
  force.y_label = fmt::format("streamwise force ({})", report::express_y_in(force, "N"));
  const std::string force_svg = report::render_line_plot(force);
  const std::string length_svg = report::render_line_plot(length);
  const std::string width_svg = report::render_line_plot(width);
  report::write_file_atomic(out_dir / kFiguresDir / "compare_force.svg", force_svg);
  report::write_file_atomic(out_dir / kFiguresDir / "compare_vacuum_length.svg", length_svg);
  report::write_file_atomic(out_dir / kFiguresDir / "compare_vacuum_width.svg", width_svg);

  std::vector<std::vector<detail::Row>> rows;
  for (const assess::Assessment* a : runs) rows.push_back(detail::key_rows(*a));
  std::string md = "# pierflow comparison\n\n| figure |";
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<link rel=\"icon\" "
      "href=\"data:,\">\n<title>pierflow comparison</title>\n<style>body{font-family:sans-serif;"
      "max-width:1100px;margin:1em auto;padding:0 "
      "1em}table{border-collapse:collapse;font-size:.9em}"
      "td,th{border:1px solid #ccc;padding:.25em "
      ".5em;text-align:left;vertical-align:top}th{background:"
      "#f0f0f0}svg{max-width:100%;height:auto}.side{display:flex;flex-wrap:wrap;gap:1em}</style>\n"
      "</head>\n<body>\n<h1>pierflow comparison</h1>\n<table>\n<tr><th>figure</th>";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    md += " " + names[k] + " |";
    html += "<th>" + escape_xml(names[k]) + "</th>";
  }
  md += "\n|---|";
  for (std::size_t k = 0; k < runs.size(); ++k) md += "---|";
  md += "\n";
  html += "</tr>\n";
  auto add_row = [&](const std::string& label, auto value_of) {
    md += "| " + label + " |";
    html += "<tr><th>" + escape_xml(label) + "</th>";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const std::string v = value_of(k);
      md += " " + v + " |";
      html += "<td>" + escape_xml(v) + "</td>";
    }
    md += "\n";
    html += "</tr>\n";
  };
  add_row("site", [&](std::size_t k) { return runs[k]->run.site_name; });
  add_row("resolution", [&](std::size_t k) {
    return fmt::format("{} (dx = {:g} m, {} fluid particles)", runs[k]->run.resolution,
                       runs[k]->run.dx_m, runs[k]->run.particles_fluid);
  });
  add_row("debris", [&](std::size_t k) {
    return fmt::format("{}, {:g} kN/m^3, eta_b {:g} Pa s",
                       material::to_string(runs[k]->run.debris_class),
                       runs[k]->run.unit_weight_kN_m3, runs[k]->run.viscosity_Pa_s);
  });
  for (std::size_t r = 0; r < rows.front().size(); ++r) {
    add_row(rows.front()[r].label, [&](std::size_t k) { return rows[k][r].value; });
  }
  add_row("run by", [&](std::size_t k) { return recorded_build_text(runs[k]->run.build); });
  add_row("recommendations", [&](std::size_t k) {
    std::string s;
    for (const assess::Finding& f : runs[k]->main().risk.recommendations) {
      s += (s.empty() ? "" : "; ") + f.rule;
    }
    return s;
  });
  html +=
      "</table>\n<p>Filter of every force: " + escape_xml(runs.front()->settings.filter.kind()) +
      ".</p>\n<h2>Force-time curves</h2>\n" + force_svg +
      "<h2>Vacuum-zone extents</h2>\n<div class=\"side\">" + length_svg + width_svg +
      "</div>\n<p><small>Compared by " + escape_xml(build_text()) +
      ".</small></p>\n</body>\n</html>\n";
  md += "\nFilter of every force: " + runs.front()->settings.filter.kind() +
        ".\n\n![force](figures/compare_force.svg)\n\n![vacuum-zone length](figures/"
        "compare_vacuum_length.svg) ![vacuum-zone width](figures/compare_vacuum_width.svg)\n\n"
        "Compared by " +
        build_text() + ".\n";
  report::write_file_atomic(out_dir / "compare.md", md);
  report::write_file_atomic(out_dir / "compare.html", html);
}

void write_batch_index(const std::vector<BatchEntry>& entries, const std::string& shard,
                       const fs::path& out_dir, const std::string& name) {
  std::string md = fmt::format(
      "# pierflow batch{}\n\n| site | status | verdict | peak, impact face | static, impact face "
      "| peak, whole pier (net) | static, whole pier (net) | overturning moment peak | blockage | "
      "report |\n|---|---|---|---|---|---|---|---|---|---|\n",
      shard.empty() ? "" : " (shard " + shard + ")");
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<link rel=\"icon\" "
      "href=\"data:,\">\n<title>pierflow batch</title>\n<style>body{{font-family:sans-serif;"
      "max-width:1000px;margin:1em auto}}table{{border-collapse:collapse}}td,th{{border:1px solid "
      "#ccc;padding:.25em .5em;text-align:left}}th{{background:#f0f0f0}}.fail{{color:#c62828;"
      "font-weight:bold}}.pass{{color:#1a7f37}}</style>\n</head>\n<body>\n"
      "<h1>pierflow batch{}</h1>\n<table>\n<tr><th>site</th><th>status</th><th>verdict</th>"
      "<th>peak load, impact face</th><th>static load, impact face</th><th>peak load, whole pier "
      "(net)</th>"
      "<th>static load, whole pier (net)</th><th>overturning moment peak</th><th>blockage "
      "risk</th><th>report</th></tr>\n",
      shard.empty() ? "" : " (shard " + escape_xml(shard) + ")");
  for (const BatchEntry& e : entries) {
    const std::string site = batch_site_label(e);
    const std::string link = (e.run_dir / "report.html").generic_string();
    const bool has_report = !e.verdict.empty();
    const bool assessed = has_report && e.verdict != "not assessed";
    std::string verdict = e.verdict.empty() ? "-" : e.verdict;
    if (!e.failing.empty()) verdict += fmt::format(" ({})", fmt::join(e.failing, "; "));
    const std::string verdict_class = e.verdict == "fail"   ? " class=\"fail\""
                                      : e.verdict == "pass" ? " class=\"pass\""
                                                            : "";
    const std::string status = e.error.empty() ? e.status : e.status + ": " + e.error;
    // a pier the flow did not reach has no load to list
    const auto force = [&](const std::optional<double>& N) {
      return assessed ? format_force(N) : std::string("-");
    };
    const auto static_text = [&](const std::optional<double>& N) {
      return N && assessed ? format_force(N) : (assessed ? "not settled" : "-");
    };
    const std::string moment =
        e.moment_peak_N_m && assessed ? report::format_moment(*e.moment_peak_N_m) : "-";
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                      markdown_cell(site), markdown_cell(status), markdown_cell(verdict),
                      force(e.peak_N), static_text(e.static_N), force(e.net_peak_N),
                      static_text(e.net_static_N), moment, e.blockage.empty() ? "-" : e.blockage,
                      has_report ? "[report](" + link + ")" : "-");
    html += fmt::format(
        "<tr><td>{}</td><td>{}</td><td{}>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td>{}</td><td>{}</td><td>{}</td></tr>\n",
        escape_xml(site), html_lines(status), verdict_class, escape_xml(verdict), force(e.peak_N),
        escape_xml(static_text(e.static_N)), force(e.net_peak_N),
        escape_xml(static_text(e.net_static_N)), moment,
        escape_xml(e.blockage.empty() ? "-" : e.blockage),
        has_report ? "<a href=\"" + escape_xml(link) + "\">report</a>" : "-");
  }
  html += "</table>\n<p><small>Made by " + escape_xml(build_text()) +
          ".</small></p>\n</body>\n</html>\n";
  md += "\nMade by " + build_text() + ".\n";
  fs::create_directories(out_dir);
  report::write_file_atomic(out_dir / (name + ".md"), md);
  report::write_file_atomic(out_dir / (name + ".html"), html);
}

}  // namespace pierflow::pages
