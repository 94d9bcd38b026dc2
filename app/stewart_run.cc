// stewart-run: runs YAML experiment specs of the Stewart platform and writes
// HDF5 traces. Thin: parse, validate, delegate, map outcomes to exit codes
// (0 success; 2 bad input; 3 numerical failure; 1 anything else;
// 130/143 interrupted by SIGINT/SIGTERM).
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "stewart/experiment/analysis_report.h"
#include "stewart/experiment/runner.h"
#include "stewart/experiment/spec.h"
#include "stewart/io/hdf5_writer.h"
#include "stewart/version.h"

namespace {

enum ExitCode { kOk = 0, kOther = 1, kBadInput = 2, kNumerical = 3 };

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
}

std::string VersionLine() {
  return std::string("stewart-run ") + stewart::kVersion + " (git " + stewart::kGitRevision + ")";
}

std::string DefaultOutput(const stewart::ExperimentSpec& spec) {
  return "results/" + spec.name + ".h5";
}

int Run(const std::string& spec_path, const std::vector<std::string>& sets, std::string output,
        bool force, bool quiet) {
  const stewart::ExperimentSpec spec = stewart::LoadExperimentSpec(spec_path, sets);
  if (output.empty()) output = DefaultOutput(spec);
  stewart::RunnerOptions options;
  options.output_path = output;
  options.overwrite = force;
  options.out = quiet ? nullptr : &std::cout;
  options.progress = !quiet && isatty(STDOUT_FILENO);
  options.version = VersionLine();
  const stewart::ExperimentOutcome outcome = stewart::RunExperiment(spec, options, &g_cancel);
  if (outcome.interrupted) return 128 + g_signal.load();
  for (const stewart::RunOutcome& run : outcome.runs) {
    if (!run.status.ok) {
      std::cerr << "stewart-run: " << spec_path << ": run '" << run.name << "' failed at t = "
                << run.status.time << " s: " << run.status.quantity << ": " << run.status.message
                << "\n";
      return kNumerical;
    }
  }
  if (!quiet) std::cout << "wrote " << output << "\n";
  return kOk;
}

int Analyze(const std::string& spec_path, const std::vector<std::string>& sets,
            const std::string& output, bool force) {
  const stewart::ExperimentSpec spec = stewart::LoadExperimentSpec(spec_path, sets);
  if (!output.empty()) stewart::TraceFile::CheckWritable(output, force);
  std::vector<stewart::AnalysisReport> reports;
  for (const stewart::RunSpec& run : spec.runs) {
    reports.push_back(stewart::AnalyzeScenario(run.config));
    std::cout << "== " << run.name << " ==\n" << stewart::FormatAnalysis(reports.back()) << "\n";
  }
  if (!output.empty()) {
    stewart::TraceFile file(output, force, spec.name, VersionLine());
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const stewart::AnalysisReport& r = reports[i];
      const std::string g = "/" + spec.runs[i].name + "/analysis/";
      Eigen::MatrixXd indices(1, 6), ranks(3, 6), eig(12, 2);
      for (int k = 0; k < 6; ++k) indices(0, k) = r.controllability.indices[k];
      for (int c = 0; c < 6; ++c) {
        for (int k = 0; k < 3; ++k) ranks(k, c) = r.observability[c].rank_added[k];
      }
      for (int k = 0; k < 12; ++k) {
        eig(k, 0) = r.closed_loop_eigenvalues(k).real();
        eig(k, 1) = r.closed_loop_eigenvalues(k).imag();
      }
      file.WriteMatrix(g + "controllability_rank",
                       Eigen::MatrixXd::Constant(1, 1, r.controllability.rank), "1");
      file.WriteMatrix(g + "controllability_indices", indices, "1");
      file.WriteMatrix(g + "K", r.design.K, "N/m, N/rad, N s/m, N s/rad");
      file.WriteMatrix(g + "closed_loop_eigenvalues", eig, "1/s (real, imaginary)");
      file.WriteMatrix(g + "observability_rank_added", ranks, "1");
      file.WriteString(g + "table1", stewart::FormatTable1(r.observability));
    }
    file.Commit();
    std::cout << "wrote " << output << "\n";
  }
  return kOk;
}

}  // namespace

// The spec keys as a Markdown table (the README's table is checked against it).
int PrintKeys() {
  std::cout << "| key | default | unit | meaning |\n|---|---|---|---|\n";
  for (const stewart::SpecKeyDoc& k : stewart::DocumentSpecKeys()) {
    std::cout << "| `" << k.key << "` | `" << k.default_value << "` | " << k.unit << " | "
              << k.meaning << " |\n";
  }
  return kOk;
}

int main(int argc, char** argv) {
  InstallSignalHandlers();
  if (argc == 2 && std::string(argv[1]) == "keys") return PrintKeys();
  const bool analyze = argc > 1 && std::string(argv[1]) == "analyze";
  CLI::App app{analyze ? "Linearise a spec's platform and print controllability, K, the "
                         "closed-loop eigenvalues and the observability table (Table 1)"
                       : "Run Stewart-platform experiments from a YAML spec and write HDF5 traces.\n"
                         "  stewart-run SPEC.yaml [options]\n"
                         "  stewart-run analyze SPEC.yaml [--set KEY=VALUE]... [-o OUT.h5]\n"
                         "  stewart-run keys    (every spec key with its default, unit and meaning)",
               analyze ? "stewart-run analyze" : "stewart-run"};
  std::string spec_path, output;
  std::vector<std::string> sets;
  bool force = false, quiet = false;
  app.add_option("spec", spec_path, "experiment spec (YAML)")->required();
  app.add_option("-o,--output", output,
                 analyze ? "also store the analysis in this HDF5 file"
                         : "output trace (HDF5); default results/<spec name>.h5");
  app.add_option("--set", sets, "override a spec key by dotted path, value parsed as YAML "
                                "(e.g. --set sensors.point_std=0.05); repeatable");
  app.add_flag("--force", force, "overwrite an existing output file (default: refuse)");
  if (!analyze) app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.set_version_flag("--version", VersionLine());
  app.get_formatter()->column_width(34);
  app.option_defaults()->always_capture_default();
  try {
    app.parse(analyze ? argc - 1 : argc, analyze ? argv + 1 : argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version: on stdout
    std::cerr << "stewart-run: " << e.what() << " (see --help)\n";
    return kBadInput;
  }
  try {
    return analyze ? Analyze(spec_path, sets, output, force) : Run(spec_path, sets, output, force, quiet);
  } catch (const stewart::SpecError& e) {
    std::cerr << "stewart-run: " << e.what() << "\n";
    return kBadInput;
  } catch (const stewart::OutputError& e) {
    std::cerr << "stewart-run: " << e.what() << "\n";
    return kBadInput;
  } catch (const stewart::InvalidParameter& e) {
    std::cerr << "stewart-run: " << spec_path << ": " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "stewart-run: " << e.what() << "\n";
    return kOther;
  }
}
