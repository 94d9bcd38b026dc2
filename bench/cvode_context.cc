// Linked into every Google Benchmark executable of bench/: the context
// printed above each table (and in --benchmark_format=json) names the CVODE
// the program runs with, SUNDIALS built at -O2 from Debian's source package
// or Debian's unoptimised binary (cmake/sundials_from_source.cmake).
#include <benchmark/benchmark.h>

namespace {

struct CvodeContext {
  CvodeContext() { benchmark::AddCustomContext("cvode", STEWART_CVODE_BUILD); }
};
[[maybe_unused]] const CvodeContext kCvodeContext;

}  // namespace
