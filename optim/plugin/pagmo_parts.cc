// pagmo2 for the Pareto front (optim/nsga2_front.cc has the design problem's
// penalised objectives): NSGA-II with a batch evaluator of the host's, and the
// hypervolume of a bi-objective front.
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/config.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/hypervolume.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "optim/plugin/plugin_parts.h"

namespace pistonopt::plugin {
namespace {

// pagmo copies the problem; the copies share the host's callback.
struct BoxProblem {
  const Nsga2Problem* spec = nullptr;
  const BatchFitness* host = nullptr;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return (*host)(x); }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {spec->lower, spec->upper};
  }
  pagmo::vector_double::size_type get_nobj() const { return 2; }
  std::string get_name() const { return "pistonopt design problem"; }
};

// Every batch goes to the host's evaluator in one call (its threads, not TBB's
// pool), so --jobs means what it says.
struct HostBfe {
  pagmo::vector_double operator()(const pagmo::problem& p, const pagmo::vector_double& dvs) const {
    const BoxProblem* udp = p.extract<BoxProblem>();
    if (udp == nullptr) throw std::invalid_argument("HostBfe: not a pistonopt problem");
    return (*udp->host)(dvs);
  }
  std::string get_name() const { return "pistonopt threads"; }
};

}  // namespace

Nsga2Outcome nsga2(const Nsga2Problem& spec, const BatchFitness& fitness, const Nsga2Hooks& hooks) {
  const pagmo::problem prob{BoxProblem{&spec, &fitness}};
  const pagmo::bfe batch{HostBfe{}};
  const double dim = static_cast<double>(spec.lower.size());
  // Deb's usual settings: crossover 0.9 with index 20, one mutated variable per
  // design on average with index 20.
  pagmo::nsga2 algorithm(1u, 0.9, 20.0, 1.0 / dim, 20.0, spec.seed);
  algorithm.set_bfe(batch);
  pagmo::population population(
      prob, batch, static_cast<pagmo::population::size_type>(spec.population), spec.seed);
  population.set_xf(0, spec.first_design, fitness(spec.first_design));
  Nsga2Outcome out;
  for (int g = 0; g < spec.generations; ++g) {
    if (hooks.stop && hooks.stop()) {
      out.stopped = true;
      break;
    }
    population = algorithm.evolve(population);
    out.generations = g + 1;
    if (hooks.generation) hooks.generation(out.generations);
  }
  return out;
}

double hypervolume(const std::vector<std::array<double, 2>>& points,
                   const std::array<double, 2>& ref) {
  std::vector<pagmo::vector_double> front;
  front.reserve(points.size());
  for (const auto& p : points) front.push_back({p[0], p[1]});
  const pagmo::hypervolume hv(front, true);
  return hv.compute({ref[0], ref[1]});
}

std::string pagmo_version() { return PAGMO_VERSION; }

}  // namespace pistonopt::plugin
