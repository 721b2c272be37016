// test_mpi.fragile: a PD controller (u = kp (q_ref - q) - kd qd) that, on an MPI worker rank,
// kills its own process or hangs when an episode starts. On rank 0 and outside mpirun it is a
// plain PD, so a run whose workers all fail still finishes on rank 0 with known numbers.
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <string>

#include "simtune/simtune.hpp"

namespace {

int mpi_rank() {
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  return rank && *rank ? std::atoi(rank) : 0;
}

class FragileController final : public simtune::Controller {
 public:
  static simtune::Schema schema() {
    simtune::Schema s;
    s.real("kp", 2.0, "proportional gain").make_tunable();
    s.real("kd", 0.5, "derivative gain").make_tunable();
    s.choice("fault", "none", {"none", "die", "hang"},
             "on an MPI worker rank: die = SIGKILL the process, hang = never return, at reset()");
    return s;
  }
  explicit FragileController(const simtune::Parameters& p)
      : kp_(p.real("kp")), kd_(p.real("kd")), fault_(p.string("fault")), rank_(mpi_rank()) {}
  void bind(const simtune::PlantInfo&, std::span<const std::size_t> channels) override {
    channels_.assign(channels.begin(), channels.end());
  }
  void reset() override {
    if (rank_ == 0 || fault_ == "none") return;
    if (fault_ == "die") std::raise(SIGKILL);
    for (;;) ::pause();  // hang: wait for a signal that ends the process
  }
  void update(const simtune::Observation& o, std::span<double> effort) override {
    for (std::size_t c : channels_) effort[c] = kp_ * (o.q_ref[c] - o.q[c]) - kd_ * o.qd[c];
  }

 private:
  double kp_, kd_;
  std::string fault_;
  int rank_;
  std::vector<std::size_t> channels_;
};

}  // namespace

SIMTUNE_REGISTER_CONTROLLER(FragileController, "test_mpi.fragile", "1.0.0",
                            "PD that dies or hangs on MPI worker ranks (for tests)");
SIMTUNE_PLUGIN_LIBRARY("test_mpi_fragile")
