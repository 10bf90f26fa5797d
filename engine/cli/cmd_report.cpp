// `servolife report DIR`: the reliability report of a run directory (written by
// `servolife run CONFIG --out DIR`): DIR/report.html (self-contained) and DIR/report.md.
#include <filesystem>
#include <iostream>
#include <optional>

#include <fmt/format.h>

#include "engine/cli/cli.hpp"
#include "engine/report/charts.hpp"
#include "engine/report/html.hpp"
#include "engine/report/inputs.hpp"
#include "engine/report/markdown.hpp"
#include "engine/report/studies.hpp"
#include "engine/run/run_dir.hpp"
#include "engine/util/output.hpp"

namespace servolife {

namespace {

struct ReportOptions {
  std::string dir;
  std::optional<std::string> date;
  bool quiet = false;
};

}  // namespace

void write_report(const std::string& dir, const std::optional<std::string>& date, bool quiet) {
  // The files read must be those of the run DIR/manifest.json records (engine/run/run_dir.hpp).
  if (std::filesystem::is_directory(dir)) check_run_dir_for_report(dir);
  const ReportInputs in = load_report_inputs(dir, report_date(date));
  // Both documents are built before either is written: nothing half-done on an error.
  const std::vector<ReportFigure> figures = report_figures(in);  // once for both documents
  const std::vector<StudySection> studies = study_sections(in.studies);
  const std::string html = report_html(in, figures, studies);
  const std::string markdown = report_markdown(in, figures, studies);
  write_file_atomic(in.dir / "report.html", html);
  write_file_atomic(in.dir / "report.md", markdown);
  add_report_to_manifest(in.dir);
  if (!quiet) std::cout << fmt::format("wrote {0}/report.html and {0}/report.md\n", dir);
}

void register_report_command(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Reliability report of a run directory: DIR/report.html (self-contained, offline) and "
      "DIR/report.md");
  cmd->add_option("dir", o->dir, "Run directory (servolife run CONFIG --out DIR)")
      ->type_name("DIR")
      ->required();
  cmd->add_option("--date", o->date,
                  "Report date to print (default: SOURCE_DATE_EPOCH if set, else now, UTC)")
      ->type_name("DATE");
  cmd->add_flag("--quiet", o->quiet, "Print nothing on success");
  cmd->callback([o] {
    // Not while a run writes DIR (refused, naming its pid), nor two reports at once.
    std::optional<RunDirLock> lock;
    if (std::filesystem::is_directory(o->dir)) lock.emplace(o->dir, "report");
    write_report(o->dir, o->date, o->quiet);
  });
}

}  // namespace servolife
