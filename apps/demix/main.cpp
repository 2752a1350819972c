// demix — simulate and analyse segregation in dense granular mixtures.
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string_view>

#include "commands.hpp"
#include "demix/core/error.hpp"

namespace {

// OpenMP threads that spin while they wait (libgomp's default) collapse when another process
// shares the cores: two threads of the chute benchmark ran 30x slower beside one busy process,
// sleeping waits kept them at the one-thread rate (docs/performance.md). libgomp reads its
// settings when it is loaded, so the binary restarts itself once with OMP_WAIT_POLICY=passive,
// unless the user chose a policy (OMP_WAIT_POLICY=active: spinning waits on dedicated cores).
// Sleeping waits cost about 20 % on two quiet cores, so `demix bench`, which measures the best
// configuration on a dedicated machine (as the peers' busy-polling MPI ranks do), keeps spinning.
void prefer_sleeping_openmp_waits(int argc, char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  if (argc > 1 && std::string_view(argv[1]) == "bench") return;
  if (setenv("OMP_WAIT_POLICY", "passive", 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only if it failed: go on with the default waits
}

}  // namespace

int main(int argc, char** argv) {
  prefer_sleeping_openmp_waits(argc, argv);
  CLI::App app{"demix: soft-sphere DEM and analysis of shear-induced segregation"};
  demix::app::Action action;
  demix::app::add_all_commands(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;  // bad command lines are bad input: exit code 2
  }
  try {
    return action ? action() : 0;
  } catch (const demix::InputError& e) {
    std::cerr << "demix: error: " << e.what() << '\n';
    return 2;
  } catch (const demix::SimulationError& e) {
    std::cerr << "demix: simulation failed: " << e.what() << '\n';
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "demix: internal error: " << e.what() << '\n';
    return 1;
  }
}
