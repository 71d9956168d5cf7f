// Linear solvers for the Reynolds system A p = f of one film evaluation
// (model/reynolds_solver.h): the matrix of the base case (configs/base.toml,
// half-Sommerfeld, so no unknown is eliminated) at the film benchmark's pose
//   x_cm = 1 um, phi = 0.1 mrad, x_cm' = 0.2 mm/s, phi' = -0.03 rad/s,
//   U = 2.5 m/s, p_head = 3 bar gauge,
// at the thesis grid (17 x 11, 260 unknowns) and at about 2x, 4x and 8x the
// unknowns (23 x 15, 33 x 21 = the default grid, 45 x 29). The pattern analysis
// (ordering, symbolic factorisation) is done once outside the timed loop, as in
// the model; BM_Factorize times the numeric factorisation, BM_Solve one
// right-hand side with it, BM_FactorizeSolve both (one linear solve of a Newton
// step; for the banded solvers 0, 10 and 11 only).
//
// Solvers (range(0)): 0 banded LDL^T (model/banded_ldlt.h, the model's default,
// unknowns in its band numbering), 1 Eigen SimplicialLDLT (AMD), 2 Eigen
// SimplicialLLT (AMD), 3 Eigen SparseLU (COLAMD), 4 CHOLMOD supernodal LL^T,
// 5 CHOLMOD simplicial LDL^T, 6 UMFPACK LU, 7 KLU, 8 CG with incomplete Cholesky
// (Eigen IncompleteCholesky; "factorise" = computing the preconditioner, "solve" =
// the CG iterations to a relative residual of 1e-12), 9 CG preconditioned by the
// banded factorisation of the previous crank step's matrix (the pose moved by
// 0.5 deg of the base case's secondary motion: 1 % of the film change),
// 10 LAPACK banded Cholesky dpbtrf/dpbtrs on the whole matrix as one band
// (kd = its half bandwidth), 11 the same on each independent diagonal block with
// its own kd (the split the banded LDL^T makes, without its SIMD lanes); both in
// the banded LDL^T's numbering, and skipped unless their solution's residual and
// its difference from the banded LDL^T's are at rounding level.
// Solvers 4-7 need SuiteSparse (PISTONOPT_HAVE_SUITESPARSE), 10-11 LAPACK
// (PISTONOPT_HAVE_LAPACK); without them they are skipped with a message.
//
// Counters: unknowns, unknowns_per_s (unknowns x calls per CPU second),
// rel_error (|p - p_ref| / |p_ref|, p_ref the banded LDL^T solution) and, for
// the CG variants, cg_iterations.
//
//   build/reynolds_linear_solver_benchmark --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true   (one command line)
#include <benchmark/benchmark.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "bench/bench_main.h"
#include "model/banded_ldlt.h"
#include "model/piston_film.h"
#include "app/config.h"

#ifdef PISTONOPT_HAVE_SUITESPARSE
#include <Eigen/CholmodSupport>
#include <Eigen/KLUSupport>
#include <Eigen/UmfPackSupport>
#endif

#ifdef PISTONOPT_HAVE_LAPACK
// LAPACK's Fortran 77 interface: 32-bit INTEGER, arrays column-major, and (gfortran
// convention) the hidden length of each CHARACTER argument passed last.
extern "C" {
void dpbtrf_(const char* uplo, const int* n, const int* kd, double* ab, const int* ldab,
             int* info, std::size_t uplo_length);
void dpbtrs_(const char* uplo, const int* n, const int* kd, const int* nrhs, const double* ab,
             const int* ldab, double* b, const int* ldb, int* info, std::size_t uplo_length);
}
#endif

namespace {

using Sparse = Eigen::SparseMatrix<double>;
const std::string kBaseConfig = std::string(PISTONOPT_SOURCE_DIR) + "/configs/base.toml";

const pistonopt::Pose kPose{1.0e-6, 1.0e-4};  // x_cm [m], phi [rad]
const pistonopt::Pose kRate{2.0e-4, -0.03};   // x_cm' [m/s], phi' [rad/s]
// The previous crank step's pose for solver 9: kPose minus 0.5 deg of crank
// angle at the rates above (dt = 27.8 us at 3000 rpm) is a change of 5.6e-9 m and
// 8.3e-7 rad; taken 10 x larger here (about 1 % of the film) to be pessimistic.
const pistonopt::Pose kPreviousPose{1.0e-6 - 5.6e-8, 1.0e-4 + 8.3e-6};
constexpr double kSlidingVelocity_m_s = 2.5;
constexpr double kHeadPressure_Pa = 3.0e5;

enum Solver : int {
  banded_ldlt,
  simplicial_ldlt,
  simplicial_llt,
  sparse_lu,
  cholmod_supernodal,
  cholmod_simplicial,
  umfpack,
  klu,
  cg_incomplete_cholesky,
  cg_previous_factor,
  lapack_pbtrf,
  lapack_pbtrf_blocks,
  solver_count
};
const char* const kSolverNames[solver_count] = {
    "banded_ldlt",        "simplicial_ldlt",    "simplicial_llt", "sparse_lu",
    "cholmod_supernodal", "cholmod_simplicial", "umfpack",        "klu",
    "cg_ichol",           "cg_prev_factor",     "lapack_pbtrf",   "lapack_pbtrf_blocks"};

// The Reynolds system of the base case at a pose, in the model's (banded) numbering.
struct System {
  Sparse upper;  // upper triangle
  Sparse full;   // both triangles (for the LU solvers and CG)
  Eigen::VectorXd rhs;
  int unknowns = 0;
};

System reynolds_system(int axial, int circ, const pistonopt::Pose& pose) {
  pistonopt::PistonModelOptions options =
      pistonopt::load_config(kBaseConfig, {"model.cavitation=half_sommerfeld"});
  pistonopt::PistonFilm film(options, pistonopt::MeshOptions{axial, circ, 0});
  film.evaluate(pose, kRate, kSlidingVelocity_m_s, kHeadPressure_Pa, false);
  System s;
  s.upper = film.reynolds().system_matrix();
  s.full = s.upper.selfadjointView<Eigen::Upper>();
  s.full.makeCompressed();
  s.rhs = film.reynolds().system_rhs();
  s.unknowns = film.reynolds().unknowns();
  return s;
}

// Preconditioned conjugate gradients (Saad, Iterative Methods, alg. 9.1) with the
// banded factorisation of another matrix as the preconditioner.
int pcg(const Sparse& A, const pistonopt::BandedLdlt& M, const Eigen::VectorXd& b,
        Eigen::VectorXd& x, Eigen::VectorXd& r, Eigen::VectorXd& z, Eigen::VectorXd& p,
        Eigen::VectorXd& q, double tolerance, int max_iterations) {
  x.setZero();
  r = b;
  z = r;
  M.solve_in_place(z);
  p = z;
  double rz = r.dot(z);
  const double stop = tolerance * b.norm();
  for (int it = 1; it <= max_iterations; ++it) {
    q.noalias() = A * p;
    const double alpha = rz / p.dot(q);
    x += alpha * p;
    r -= alpha * q;
    if (r.norm() <= stop) return it;
    z = r;
    M.solve_in_place(z);
    const double rz_new = r.dot(z);
    p = z + (rz_new / rz) * p;
    rz = rz_new;
  }
  return max_iterations;
}

#ifdef PISTONOPT_HAVE_LAPACK
// A = L L^T by LAPACK's banded Cholesky: dpbtrf factorises, dpbtrs solves with the
// factor. Lower band storage AB(1 + i - j, j) = A(i, j) for j <= i <= j + kd, column by
// column, so that the unblocked kernel (dpbtf2, used for kd below the block size 32)
// scales and updates contiguous columns. Either the whole matrix is one band, or each
// independent diagonal block (found as in BandedLdlt::analyze_pattern) is its own band
// with its own kd.
class LapackBand {
 public:
  // Sizes the storage for the pattern of `upper` (compressed, upper triangle read).
  void analyze_pattern(const Sparse& upper, bool split_blocks) {
    const int n = static_cast<int>(upper.rows());
    const int* outer = upper.outerIndexPtr();
    const int* inner = upper.innerIndexPtr();
    // Unknown k ends a block when no entry (r, c), r <= k < c, couples it onwards.
    std::vector<int> reach(static_cast<std::size_t>(n));
    std::iota(reach.begin(), reach.end(), 0);
    for (int c = 0; c < n; ++c) {
      for (int k = outer[c]; k < outer[c + 1]; ++k) {
        const auto r = static_cast<std::size_t>(inner[k]);
        if (inner[k] < c) reach[r] = std::max(reach[r], c);
      }
    }
    std::vector<int> block_of(static_cast<std::size_t>(n));
    blocks_.clear();
    for (int k = 0, first = 0, end = 0; k < n; ++k) {
      end = std::max(end, reach[static_cast<std::size_t>(k)]);
      block_of[static_cast<std::size_t>(k)] = static_cast<int>(blocks_.size());
      if (split_blocks ? end == k : k == n - 1) {
        blocks_.push_back({first, k - first + 1, 0, 0});
        first = k + 1;
      }
    }
    for (int c = 0; c < n; ++c) {
      Block& block = blocks_[static_cast<std::size_t>(block_of[static_cast<std::size_t>(c)])];
      for (int k = outer[c]; k < outer[c + 1]; ++k) {
        if (inner[k] < c) block.kd = std::max(block.kd, c - inner[k]);
      }
    }
    std::size_t size = 0;
    for (Block& block : blocks_) {
      block.offset = size;
      size += static_cast<std::size_t>(block.kd + 1) * static_cast<std::size_t>(block.rows);
    }
    ab_.assign(size, 0.0);
    // Entry k = (r, c), r <= c, is A(c, r) of the lower triangle: AB(1 + c - r, r).
    slots_.clear();
    for (int c = 0; c < n; ++c) {
      const Block& block = blocks_[static_cast<std::size_t>(block_of[static_cast<std::size_t>(c)])];
      for (int k = outer[c]; k < outer[c + 1]; ++k) {
        const int r = inner[k];
        if (r > c) continue;
        slots_.push_back({k, block.offset + static_cast<std::size_t>(c - r) +
                                 static_cast<std::size_t>(r - block.first) *
                                     static_cast<std::size_t>(block.kd + 1)});
      }
    }
  }

  // false if LAPACK reports a non-positive leading minor (A not SPD).
  bool factorize(const Sparse& upper) {
    std::fill(ab_.begin(), ab_.end(), 0.0);  // the band's zeros fill in
    const double* values = upper.valuePtr();
    for (const Slot& slot : slots_) ab_[slot.band] = values[slot.value];
    for (const Block& block : blocks_) {
      const int ldab = block.kd + 1;
      int info = 0;
      dpbtrf_("L", &block.rows, &block.kd, ab_.data() + block.offset, &ldab, &info, 1);
      if (info != 0) return false;
    }
    return true;
  }

  void solve_in_place(Eigen::VectorXd& x) const {
    const int nrhs = 1;
    for (const Block& block : blocks_) {
      const int ldab = block.kd + 1;
      int info = 0;
      dpbtrs_("L", &block.rows, &block.kd, &nrhs, ab_.data() + block.offset, &ldab,
              x.data() + block.first, &block.rows, &info, 1);
    }
  }

 private:
  struct Block {
    int first = 0, rows = 0, kd = 0;
    std::size_t offset = 0;  // of its (kd + 1) x rows band in ab_
  };
  struct Slot {
    int value = 0;          // index in the compressed matrix's values
    std::size_t band = 0;   // index in ab_
  };
  std::vector<Block> blocks_;
  std::vector<Slot> slots_;
  std::vector<double> ab_;
};
#endif

// One solver set up on a system: factorise() and solve() are the timed parts.
class Runner {
 public:
  Runner(Solver solver, const System& system, const System& previous)
      : solver_(solver), s_(system) {
    x_.setZero(s_.unknowns);
    switch (solver_) {
      case banded_ldlt:
        band_.analyze_pattern(s_.upper);
        break;
      case simplicial_ldlt:
        ldlt_.analyzePattern(s_.full);
        break;
      case simplicial_llt:
        llt_.analyzePattern(s_.full);
        break;
      case sparse_lu:
        lu_.analyzePattern(s_.full);
        break;
      case cg_incomplete_cholesky:
        cg_.setTolerance(1e-12);
        break;
      case cg_previous_factor:
        band_.analyze_pattern(previous.upper);
        band_.factorize(previous.upper);  // from the previous step: not timed
        break;
#ifdef PISTONOPT_HAVE_SUITESPARSE
      case cholmod_supernodal:
        chol_super_.analyzePattern(s_.full);
        break;
      case cholmod_simplicial:
        chol_simp_.analyzePattern(s_.full);
        break;
      case umfpack:
        umf_.analyzePattern(s_.full);
        break;
      case klu:
        klu_.analyzePattern(s_.full);
        break;
#endif
#ifdef PISTONOPT_HAVE_LAPACK
      case lapack_pbtrf:
        lapack_.analyze_pattern(s_.upper, false);
        break;
      case lapack_pbtrf_blocks:
        lapack_.analyze_pattern(s_.upper, true);
        break;
#endif
      default:
        break;
    }
  }

  // Why a solver is not in this build, or nullptr if it is.
  static const char* unavailable(Solver solver) {
#ifndef PISTONOPT_HAVE_SUITESPARSE
    if (solver >= cholmod_supernodal && solver <= klu) {
      return "built without SuiteSparse (CHOLMOD, UMFPACK, KLU)";
    }
#endif
#ifndef PISTONOPT_HAVE_LAPACK
    if (solver == lapack_pbtrf || solver == lapack_pbtrf_blocks) return "built without LAPACK";
#endif
    (void)solver;
    return nullptr;
  }

  bool factorize() {
    switch (solver_) {
      case banded_ldlt:
        return band_.factorize(s_.upper);
      case simplicial_ldlt:
        ldlt_.factorize(s_.full);
        return ldlt_.info() == Eigen::Success;
      case simplicial_llt:
        llt_.factorize(s_.full);
        return llt_.info() == Eigen::Success;
      case sparse_lu:
        lu_.factorize(s_.full);
        return lu_.info() == Eigen::Success;
      case cg_incomplete_cholesky:
        cg_.compute(s_.full);
        return cg_.info() == Eigen::Success;
      case cg_previous_factor:
        return true;  // the preconditioner is the previous step's factorisation
#ifdef PISTONOPT_HAVE_SUITESPARSE
      case cholmod_supernodal:
        chol_super_.factorize(s_.full);
        return chol_super_.info() == Eigen::Success;
      case cholmod_simplicial:
        chol_simp_.factorize(s_.full);
        return chol_simp_.info() == Eigen::Success;
      case umfpack:
        umf_.factorize(s_.full);
        return umf_.info() == Eigen::Success;
      case klu:
        klu_.factorize(s_.full);
        return klu_.info() == Eigen::Success;
#endif
#ifdef PISTONOPT_HAVE_LAPACK
      case lapack_pbtrf:
      case lapack_pbtrf_blocks:
        return lapack_.factorize(s_.upper);
#endif
      default:
        return false;
    }
  }

  const Eigen::VectorXd& solve() {
    switch (solver_) {
      case banded_ldlt:
        x_ = s_.rhs;
        band_.solve_in_place(x_);
        break;
      case simplicial_ldlt:
        x_ = ldlt_.solve(s_.rhs);
        break;
      case simplicial_llt:
        x_ = llt_.solve(s_.rhs);
        break;
      case sparse_lu:
        x_ = lu_.solve(s_.rhs);
        break;
      case cg_incomplete_cholesky:
        x_ = cg_.solve(s_.rhs);
        iterations_ = static_cast<int>(cg_.iterations());
        break;
      case cg_previous_factor:
        iterations_ = pcg(s_.full, band_, s_.rhs, x_, r_, z_, p_, q_, 1e-12, 200);
        break;
#ifdef PISTONOPT_HAVE_SUITESPARSE
      case cholmod_supernodal:
        x_ = chol_super_.solve(s_.rhs);
        break;
      case cholmod_simplicial:
        x_ = chol_simp_.solve(s_.rhs);
        break;
      case umfpack:
        x_ = umf_.solve(s_.rhs);
        break;
      case klu:
        x_ = klu_.solve(s_.rhs);
        break;
#endif
#ifdef PISTONOPT_HAVE_LAPACK
      case lapack_pbtrf:
      case lapack_pbtrf_blocks:
        x_ = s_.rhs;
        lapack_.solve_in_place(x_);
        break;
#endif
      default:
        break;
    }
    return x_;
  }

  int iterations() const { return iterations_; }

 private:
  Solver solver_;
  const System& s_;
  Eigen::VectorXd x_, r_, z_, p_, q_;
  int iterations_ = 0;
  pistonopt::BandedLdlt band_;
  Eigen::SimplicialLDLT<Sparse, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt_;
  Eigen::SimplicialLLT<Sparse, Eigen::Lower, Eigen::AMDOrdering<int>> llt_;
  Eigen::SparseLU<Sparse, Eigen::COLAMDOrdering<int>> lu_;
  Eigen::ConjugateGradient<Sparse, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>
      cg_;
#ifdef PISTONOPT_HAVE_SUITESPARSE
  Eigen::CholmodSupernodalLLT<Sparse, Eigen::Lower> chol_super_;
  Eigen::CholmodSimplicialLDLT<Sparse, Eigen::Lower> chol_simp_;
  Eigen::UmfPackLU<Sparse> umf_;
  Eigen::KLU<Sparse> klu_;
#endif
#ifdef PISTONOPT_HAVE_LAPACK
  LapackBand lapack_;
#endif
};

enum class Timed { factorization, solve, factorization_and_solve };

void run(benchmark::State& state, Timed timed) {
  const auto solver = static_cast<Solver>(state.range(0));
  const int axial = static_cast<int>(state.range(1));
  const int circ = static_cast<int>(state.range(2));
  if (const char* reason = Runner::unavailable(solver)) {
    state.SkipWithError(reason);
    return;
  }
  System system, previous;
  try {
    system = reynolds_system(axial, circ, kPose);
    previous = reynolds_system(axial, circ, kPreviousPose);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  // Reference: the banded factorisation's solution.
  Eigen::VectorXd reference = system.rhs;
  {
    pistonopt::BandedLdlt band;
    band.analyze_pattern(system.upper);
    band.factorize(system.upper);
    band.solve_in_place(reference);
  }
  if (timed != Timed::solve && solver == cg_previous_factor) {
    state.SkipWithError("no factorisation: the preconditioner is the previous step's");
    return;
  }
  Runner runner(solver, system, previous);
  if (!runner.factorize()) {
    state.SkipWithError("factorisation failed");
    return;
  }
  if (solver == lapack_pbtrf || solver == lapack_pbtrf_blocks) {
    // A backward-stable direct solve of this SPD system: |A p - f| / |f| and
    // |p - p_ref| / |p_ref| are at rounding level (the latter, reported as rel_error, is
    // 5e-16 to 2e-15 on these grids); 1e-11 leaves room for another LAPACK/BLAS while
    // catching a wrong storage layout or numbering (an O(1) error).
    const Eigen::VectorXd& x = runner.solve();
    const double residual = (system.full * x - system.rhs).norm() / system.rhs.norm();
    const double difference = (x - reference).norm() / reference.norm();
    if (!(residual <= 1e-11 && difference <= 1e-11)) {
      char message[128];
      std::snprintf(message, sizeof message,
                    "LAPACK solution off: relative residual %.3g, difference from banded "
                    "LDL^T %.3g",
                    residual, difference);
      state.SkipWithError(message);
      return;
    }
  }
  switch (timed) {
    case Timed::factorization:
      for (auto _ : state) {
        benchmark::DoNotOptimize(runner.factorize());
        benchmark::ClobberMemory();
      }
      break;
    case Timed::solve:
      for (auto _ : state) {
        benchmark::DoNotOptimize(runner.solve().data());
        benchmark::ClobberMemory();
      }
      break;
    case Timed::factorization_and_solve:
      for (auto _ : state) {
        benchmark::DoNotOptimize(runner.factorize());
        benchmark::DoNotOptimize(runner.solve().data());
        benchmark::ClobberMemory();
      }
      break;
  }
  const Eigen::VectorXd& x = runner.solve();
  state.counters["unknowns"] = system.unknowns;
  state.counters["unknowns_per_s"] = benchmark::Counter(
      static_cast<double>(system.unknowns) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
  state.counters["rel_error"] = (x - reference).norm() / reference.norm();
  if (solver == cg_incomplete_cholesky || solver == cg_previous_factor) {
    state.counters["cg_iterations"] = runner.iterations();
  }
  char label[96];
  std::snprintf(label, sizeof label, "%s %dx%d bandwidth %d", kSolverNames[solver], axial, circ,
                pistonopt::BandedLdlt::bandwidth_of(system.upper));
  state.SetLabel(label);
}

void BM_Factorize(benchmark::State& state) { run(state, Timed::factorization); }
void BM_Solve(benchmark::State& state) { run(state, Timed::solve); }
void BM_FactorizeSolve(benchmark::State& state) { run(state, Timed::factorization_and_solve); }

void grids_of(benchmark::internal::Benchmark* b, const std::vector<int>& solvers) {
  b->ArgNames({"solver", "axial", "circ"});
  for (int s : solvers) {
    for (auto [axial, circ] : {std::pair{17, 11}, {23, 15}, {33, 21}, {45, 29}}) {
      b->Args({s, axial, circ});
    }
  }
  b->Unit(benchmark::kMicrosecond);
}
void grids(benchmark::internal::Benchmark* b) {
  std::vector<int> all(solver_count);
  std::iota(all.begin(), all.end(), 0);
  grids_of(b, all);
}
void banded_grids(benchmark::internal::Benchmark* b) {
  grids_of(b, {banded_ldlt, lapack_pbtrf, lapack_pbtrf_blocks});
}
BENCHMARK(BM_Factorize)->Apply(grids);
BENCHMARK(BM_Solve)->Apply(grids);
BENCHMARK(BM_FactorizeSolve)->Apply(banded_grids);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("config", kBaseConfig + " (model.cavitation=half_sommerfeld)");
  std::string names;
  for (int s = 0; s < solver_count; ++s) {
    names += std::to_string(s) + "=" + kSolverNames[s] + (s + 1 < solver_count ? " " : "");
  }
  benchmark::AddCustomContext("solvers", names);
#ifdef PISTONOPT_HAVE_SUITESPARSE
  benchmark::AddCustomContext("suitesparse", "yes (CHOLMOD, UMFPACK, KLU)");
#else
  benchmark::AddCustomContext("suitesparse", "no: solvers 4-7 skipped");
#endif
#ifdef PISTONOPT_HAVE_LAPACK
  benchmark::AddCustomContext("lapack", "yes (dpbtrf, dpbtrs)");
#else
  benchmark::AddCustomContext("lapack", "no: solvers 10-11 skipped");
#endif
  return pistonopt_bench::run_benchmarks();
}
