// lcform_bench: the benchmarks' main, and the program's allocation counter.
#include <benchmark/benchmark.h>

#include "alloc_counter.hpp"

BENCHMARK_MAIN();
