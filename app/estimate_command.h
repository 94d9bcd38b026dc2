// `stewart-run estimate SPEC.yaml [--run R] --measurements REC -o OUT.h5`:
// the filter of a run alone on a recording (sim/replay.h,
// experiment/recording.h), into a trace of the filter (doc/cli.md).
#pragma once

namespace stewart_app {

/// The subcommand, argv[0] being "estimate". Returns the exit code: 0; 2
/// for bad input (the spec, the recording, the output); 3 when the filter
/// failed (the trace is written up to the failure, marked "failed"); 1 for
/// anything else.
int EstimateMain(int argc, char** argv);

}  // namespace stewart_app
