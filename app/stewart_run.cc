// stewart-run: runs YAML experiment specs of the Stewart platform and writes
// HDF5 traces. Thin: parse, validate, delegate; the exit codes are
// common/user_error.h's (0 success; 2 bad input; 3 numerical failure; 1
// anything else; 130/143 interrupted by SIGINT/SIGTERM).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "exit_codes.h"
#include "sanitizers.h"

#include "estimate_command.h"
#include "stewart/common/status.h"
#include "stewart/common/user_error.h"
#include "stewart/experiment/analysis_report.h"
#include "stewart/experiment/consistency_warning.h"
#include "stewart/experiment/export_csv.h"
#include "stewart/experiment/merge.h"
#include "stewart/experiment/runner.h"
#include "stewart/experiment/show.h"
#include "stewart/experiment/spec.h"
#include "stewart/io/analysis_writer.h"
#include "stewart/io/hdf5_writer.h"
#include "stewart/version.h"

using stewart_app::WithExitCodes;

namespace {

using stewart::kExitBadInput;
using stewart::kExitNumerical;
using stewart::kExitOk;

std::atomic<bool> g_cancel{false};
std::atomic<int> g_signal{0};

// The first signal asks the run to stop at the next sample (the trace file's
// destructor then removes its temporary); a second one exits at once, after
// removing the temporaries with async-signal-safe calls only.
extern "C" void OnSignal(int sig) {
  if (g_cancel.exchange(true)) {
    stewart::TraceFile::RemoveAllTemporaries();
    _exit(128 + sig);
  }
  g_signal.store(sig);
}

void InstallSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // Past a file-size limit (ulimit -f) a write must fail with EFBIG, which the
  // writer reports as an output error, instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
}

std::string VersionLine() {
  return std::string("stewart-run ") + stewart::kVersion + " (git " + stewart::kGitRevision + ")";
}

std::string DefaultOutput(const stewart::ExperimentSpec& spec) {
  return "results/" + spec.name + ".h5";
}

// "1 point", "2 points".
std::string Count(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// The options of a run besides the spec and its overrides.
struct RunArguments {
  std::string output;
  bool force = false;
  bool quiet = false;
  std::string jobs;   // a positive integer; empty: the number of cores
  std::string shard;  // "I/N"; empty: the whole experiment
  bool resume = false;
};

// `--jobs`: a positive integer. Throws UserError otherwise.
int ParseJobs(const std::string& text) {
  if (text.empty()) return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int jobs = 0;
  const bool digits =
      !text.empty() && text.size() <= 6 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (digits) jobs = std::stoi(text);
  if (jobs < 1) throw stewart::UserError("--jobs must be a positive integer, got '" + text + "'");
  return jobs;
}

// The spec's warnings, one stderr line each.
void PrintWarnings(const stewart::ExperimentSpec& spec) {
  for (const std::string& w : stewart::SpecWarnings(spec))
    std::cerr << "stewart-run: warning: " << w << "\n";
}

// A resume folder beside the output that a run without --resume neither
// uses nor removes: one warning line.
void WarnOfStaleResumeFolder(const std::string& output, bool resume) {
  const std::string folder = stewart::ResumeFolder(output);
  std::error_code ec;
  if (resume || !std::filesystem::is_directory(folder, ec)) return;
  std::cerr << "stewart-run: warning: '" << folder << "' holds the points of an interrupted run "
            << "with --resume; this run without --resume neither uses nor removes it (add "
            << "--resume to keep its points, or delete the folder)\n";
}

// Without a sweep as in a sweep, every run runs (a numerical failure ends
// that run only), each failure is reported on stderr, the file is written
// with the failed runs' traces kept up to the failure and marked "failed",
// and the exit code is 3 if any run failed; the closing line says how many.
int Run(const std::string& spec_path, const std::vector<std::string>& sets, RunArguments args) {
  const int jobs = ParseJobs(args.jobs);
  std::optional<stewart::Shard> shard;
  if (!args.shard.empty()) shard = stewart::ParseShard(args.shard);
  const stewart::ExperimentSpec spec = stewart::LoadExperimentSpec(spec_path, sets);
  if (args.output.empty()) {
    args.output = DefaultOutput(spec);
    std::error_code ec;  // a failure shows as the output error below
    std::filesystem::create_directories("results", ec);
  }
  stewart::TraceFile::CheckWritable(args.output, args.force);
  if (!args.quiet) {
    PrintWarnings(spec);
    WarnOfStaleResumeFolder(args.output, args.resume);
  }
  stewart::RunnerOptions options;
  options.output_path = args.output;
  options.overwrite = args.force;
  options.out = args.quiet ? nullptr : &std::cout;
  options.progress = !args.quiet && isatty(STDOUT_FILENO);
  options.version = VersionLine();
  options.jobs = jobs;
  options.shard = shard;
  if (args.resume) options.resume_dir = stewart::ResumeFolder(args.output);
  if (!args.quiet) {
    options.note = [](const std::string& line) { std::cerr << "stewart-run: " << line << "\n"; };
  }
  const stewart::ExperimentOutcome outcome = stewart::RunExperiment(spec, options, &g_cancel);
  if (outcome.interrupted) return 128 + g_signal.load();
  std::size_t failed = 0;
  for (const stewart::RunOutcome& run : outcome.runs) {
    if (run.status.ok()) continue;
    std::cerr << "stewart-run: " << spec_path << ": run '" << run.name << "' "
              << stewart::FormatStatus(run.status) << "\n";
    ++failed;
  }
  if (!args.quiet) {
    if (const auto warning = stewart::InconsistencyWarning(outcome.runs)) {
      std::cerr << "stewart-run: warning: " << *warning << "\n";
    }
    std::cout << "wrote " << args.output;
    if (failed > 0)
      std::cout << " (" << failed << " of " << Count(outcome.runs.size(), "run") << " failed)";
    if (shard && outcome.runs.empty()) {
      std::cout << " (empty shard " << shard->index << "/" << shard->count
                << ": the experiment has " << Count(spec.runs.size(), "point") << ")";
    }
    std::cout << "\n";
  }
  return failed > 0 ? kExitNumerical : kExitOk;
}

int Merge(const std::string& output, const std::vector<std::string>& shards, bool force) {
  const stewart::MergeOutcome outcome = stewart::MergeShards(output, shards, force, &g_cancel);
  if (outcome.interrupted) return 128 + g_signal.load();
  std::cout << "wrote " << output << " (" << Count(outcome.points, "point") << " from "
            << Count(shards.size(), "shard") << ")\n";
  return kExitOk;
}

// `quiet`: nothing on stdout and no warnings, only errors (and the file).
int Analyze(const std::string& spec_path, const std::vector<std::string>& sets,
            const std::string& output, bool force, bool quiet) {
  const stewart::ExperimentSpec spec = stewart::LoadExperimentSpec(spec_path, sets);
  if (!quiet) PrintWarnings(spec);
  if (!output.empty()) stewart::TraceFile::CheckWritable(output, force);
  std::vector<stewart::AnalysisReport> reports;
  for (const stewart::RunSpec& run : spec.runs) {
    reports.push_back(stewart::AnalyzeScenario(run.config));
    if (!quiet) {
      std::cout << "== " << run.name << " ==\n" << stewart::FormatAnalysis(reports.back()) << "\n";
    }
  }
  if (!output.empty()) {
    std::vector<std::string> names;
    for (const stewart::RunSpec& run : spec.runs) names.push_back(run.name);
    stewart::WriteAnalysisFile(output, force, spec.name, VersionLine(), names, reports);
    if (!quiet) std::cout << "wrote " << output << "\n";
  }
  return kExitOk;
}

}  // namespace

// The spec keys as a Markdown table (doc/spec.md's table is checked against it).
int PrintKeys() {
  std::cout << "| key | default | unit | meaning |\n|---|---|---|---|\n";
  for (const stewart::SpecKeyDoc& k : stewart::DocumentSpecKeys()) {
    std::cout << "| `" << k.key << "` | `" << k.default_value << "` | " << k.unit << " | "
              << k.meaning << " |\n";
  }
  return kExitOk;
}

namespace {

// Parses the command line; returns the exit code when parsing ends the
// program (--help, --version: 0 on stdout; a bad command line: 2).
std::optional<int> Parse(CLI::App& app, int argc, char** argv) {
  // The second line names the CVODE linked in (cmake/sundials_from_source.cmake).
  app.set_version_flag("--version", VersionLine() + "\nCVODE: " + STEWART_CVODE_BUILD);
  app.get_formatter()->column_width(34);
  app.allow_extras();  // reported below in command-line order (CLI11 lists them reversed)
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version: on stdout
    std::cerr << "stewart-run: " << e.what() << " (see --help)\n";
    return kExitBadInput;
  }
  if (const std::vector<std::string> extra = app.remaining(); !extra.empty()) {
    std::cerr << "stewart-run: unexpected argument" << (extra.size() == 1 ? "" : "s") << ":";
    for (const std::string& a : extra) std::cerr << " " << a;
    std::cerr << " (see --help)\n";
    return kExitBadInput;
  }
  return std::nullopt;
}

int MergeMain(int argc, char** argv) {
  CLI::App app{
      "Join the shard files of one experiment (stewart-run SPEC.yaml --shard I/N) into "
      "the file the unsharded run would have written",
      "stewart-run merge"};
  std::string output;
  std::vector<std::string> shards;
  bool force = false;
  app.add_option("output", output, "merged trace (HDF5)")->required();
  app.add_option("shards", shards, "the shard files (HDF5), in any order")->required();
  app.add_flag("--force", force, "overwrite an existing output file (default: refuse)");
  if (const std::optional<int> done = Parse(app, argc, argv)) return *done;
  return WithExitCodes("", [&] { return Merge(output, shards, force); });
}

int ShowMain(int argc, char** argv) {
  CLI::App app{
      "Print what a run would do: the resolved spec, the table of runs and sweep "
      "points (index → swept values) and the output path; runs nothing",
      "stewart-run show"};
  std::string spec_path, output;
  std::vector<std::string> sets;
  bool diff = false;
  app.add_option("spec", spec_path, "experiment spec (YAML)")->required();
  app.add_option("--set", sets, "override a spec key, as for a run; repeatable");
  app.add_option("-o,--output", output,
                 "the output the run would write; default results/<name>.h5");
  app.add_flag("--diff", diff,
               "instead of each run's resolved spec, only its keys that differ from the defaults "
               "(design.* from the run's platform.*)");
  if (const std::optional<int> done = Parse(app, argc, argv)) return *done;
  return WithExitCodes(spec_path, [&] {
    const stewart::ExperimentSpec spec = stewart::LoadExperimentSpec(spec_path, sets);
    PrintWarnings(spec);
    std::cout << stewart::FormatShow(spec, output.empty() ? DefaultOutput(spec) : output, !diff);
    if (diff) std::cout << stewart::FormatKeyDiffs(spec);
    return static_cast<int>(kExitOk);
  });
}

int ExportMain(int argc, char** argv) {
  CLI::App app{
      "Write the runs of a trace as CSV files (one per run, a header naming every "
      "column and unit) plus summary.csv",
      "stewart-run export"};
  std::string trace, run, dir;
  bool force = false;
  app.add_option("trace", trace, "trace file (HDF5) written by stewart-run")->required();
  app.add_option("--run", run, "export only this run (e.g. with-feedforward or sw/3)");
  app.add_option("--csv", dir, "folder for the CSV files (created if missing)")->required();
  app.add_flag("--force", force, "replace existing CSV files (default: refuse, writing none)");
  if (const std::optional<int> done = Parse(app, argc, argv)) return *done;
  return WithExitCodes("", [&] {
    const std::vector<std::string> files = stewart::ExportCsv(trace, run, dir, force);
    std::cout << "wrote " << Count(files.size(), "CSV file") << " to " << dir << "\n";
    return static_cast<int>(kExitOk);
  });
}

// The subcommand that `word` (not a file) likely misspells, or "".
std::string MistypedCommand(const std::string& word) {
  std::error_code ec;
  if (word.empty() || word[0] == '-' || std::filesystem::exists(word, ec)) return "";
  for (const char* command : {"keys", "merge", "analyze", "show", "export", "estimate"}) {
    if (word == command) return "";
    if (stewart::EditDistance(word, command) <= 2) return command;
  }
  return "";
}

}  // namespace

namespace {

int Main(int argc, char** argv) {
  InstallSignalHandlers();
  if (argc == 2 && std::string(argv[1]) == "keys") return PrintKeys();
  if (argc > 1 && std::string(argv[1]) == "merge") return MergeMain(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "show") return ShowMain(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "export") return ExportMain(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "estimate") {
    return stewart_app::EstimateMain(argc - 1, argv + 1);
  }
  if (argc > 1) {
    if (const std::string command = MistypedCommand(argv[1]); !command.empty()) {
      std::cerr << "stewart-run: '" << argv[1] << "' is neither a spec file nor a command; did you "
                << "mean '" << command << "'? (see --help)\n";
      return kExitBadInput;
    }
  }
  const bool analyze = argc > 1 && std::string(argv[1]) == "analyze";
  CLI::App app{
      analyze
          ? "Linearise a spec's platform and print controllability, K, the "
            "closed-loop eigenvalues and the observability table (Table 1)"
          : "Run Stewart-platform experiments from a YAML spec and write HDF5 traces.\n"
            "  stewart-run SPEC.yaml [-o OUT.h5] [--set KEY=VALUE]... [--jobs N] [--shard I/N] "
            "[--resume]\n"
            "  stewart-run analyze SPEC.yaml [--set KEY=VALUE]... [-o OUT.h5] [--force] [--quiet]\n"
            "  stewart-run show SPEC.yaml [--set KEY=VALUE]... [-o OUT.h5] [--diff]   (runs "
            "nothing)\n"
            "  stewart-run export OUT.h5 [--run RUN] --csv DIR [--force]\n"
            "  stewart-run estimate SPEC.yaml [--run R] --measurements REC.h5|REC.csv -o OUT.h5\n"
            "  stewart-run merge OUT.h5 SHARD.h5... [--force]\n"
            "  stewart-run keys    (every spec key with its default, unit and meaning)",
      analyze ? "stewart-run analyze" : "stewart-run"};
  std::string spec_path;
  std::vector<std::string> sets;
  RunArguments args;
  app.add_option("spec", spec_path, "experiment spec (YAML)")->required();
  app.add_option("-o,--output", args.output,
                 analyze ? "also store the analysis in this HDF5 file"
                         : "output trace (HDF5); default results/<spec name>.h5");
  app.add_option("--set", sets,
                 "override a spec key by dotted path, value parsed as YAML "
                 "(e.g. --set sensors.point_std=0.05); repeatable");
  app.add_flag("--force", args.force, "overwrite an existing output file (default: refuse)");
  app.add_flag("-q,--quiet", args.quiet, "print nothing but errors");
  if (!analyze) {
    app.add_option("-j,--jobs", args.jobs,
                   "runs / sweep points simulated at once, one thread each (default: the number "
                   "of cores); the numbers do not depend on it");
    app.add_option("--shard", args.shard,
                   "I/N: run only the runs and sweep points whose position in the whole "
                   "experiment is I mod N, into a shard file for `stewart-run merge`");
    app.add_flag("--resume", args.resume,
                 "keep each finished point in a folder next to the output (.OUT.h5.resume); "
                 "rerun with --resume after an interruption to simulate only the rest");
  }
  if (const std::optional<int> done =
          Parse(app, analyze ? argc - 1 : argc, analyze ? argv + 1 : argv)) {
    return *done;
  }
  return WithExitCodes(spec_path, [&] {
    return analyze ? Analyze(spec_path, sets, args.output, args.force, args.quiet)
                   : Run(spec_path, sets, args);
  });
}

// The teardown that exit() runs after main, skipped when it has nothing to
// do: the runtime's and HDF5's freeing of memory the process gives back
// anyway, a tenth of the process of a short run. It runs when an HDF5 file
// is still open (HDF5 would flush and close it) and under the sanitizers
// (whose leak check runs at exit). Every file the command wrote is closed,
// renamed into place and synced by now.
int Exit(int code) {
#ifndef STEWART_SANITIZED
  std::cout.flush();
  std::cerr.flush();
  if (std::fflush(nullptr) == 0 && !stewart::TraceFile::AnyFileOpen()) std::_Exit(code);
#endif
  return code;
}

}  // namespace

int main(int argc, char** argv) { return Exit(Main(argc, argv)); }
