#pragma once
// Subcommands of the prefpush executable. Each returns the process exit code: 0 on success, 2 on
// bad arguments (after one line on stderr), 1 on a runtime failure.
namespace prefpush::cli {

int run_simulate(int argc, char** argv);  // argv[0] is "simulate"
int run_bench(int argc, char** argv);     // argv[0] is "bench"
int run_serve(int argc, char** argv);     // argv[0] is "serve"

}  // namespace prefpush::cli
