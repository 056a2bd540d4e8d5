// bench_sph: google-benchmark cases for the SPH loops, with --table the whole-case table of
// speed against error (see sph_table.cpp), or with --trials random trials of hard set-ups
// (sph_trials.cpp).
#include <benchmark/benchmark.h>

#include <cstring>

int sph_table_main(int argc, char** argv);
int sph_trials_main(int argc, char** argv);

int main(int argc, char** argv) {
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--table") == 0) return sph_table_main(argc, argv);
    if (std::strcmp(argv[k], "--trials") == 0) return sph_trials_main(argc, argv);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
