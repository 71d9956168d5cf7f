#include "model/piston_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pistonopt {
namespace {

void add_uniform(std::vector<double>& xi, double a, double b, int intervals) {
  for (int k = 1; k <= intervals; ++k) {
    xi.push_back(a + (b - a) * static_cast<double>(k) / static_cast<double>(intervals));
  }
}

}  // namespace

int default_skirt_land_intervals(int land_intervals) { return (land_intervals + 1) / 2; }

PistonMesh::PistonMesh(const PistonGeometry& piston, const GrooveGeometry& groove,
                       const ModelOptions& model, const MeshOptions& mesh)
    : radius_(0.5 * piston.diameter_m), length_(piston.length_m), groove_depth_(groove.depth_m) {
  const double L = piston.length_m;
  const int intervals = mesh.axial_nodes - 1;
  if (mesh.circumferential_nodes < 3) {
    throw std::invalid_argument("mesh: circumferential_nodes = " +
                                std::to_string(mesh.circumferential_nodes) + ", need >= 3");
  }
  xi_.push_back(0.0);
  if (groove.enabled) {
    const double g0 = groove.edge_from_skirt_m;
    const double g1 = groove.edge_from_skirt_m + groove.width_m;
    if (!(g0 > 0.0 && g1 < L && groove.width_m > 0.0)) {
      throw std::invalid_argument("mesh: groove must lie strictly inside the piston");
    }
    const int land_intervals = intervals - 1;  // one interval spans the groove
    if (land_intervals < 2) {
      throw std::invalid_argument("mesh: axial_nodes = " + std::to_string(mesh.axial_nodes) +
                                  ", need >= 4 with a groove (both ends and both groove edges)");
    }
    // The split depends on the grid keys only, never on the design, so every
    // figure is continuous in every geometric key.
    const int n_skirt = mesh.skirt_land_intervals > 0
                            ? mesh.skirt_land_intervals
                            : default_skirt_land_intervals(land_intervals);
    if (n_skirt > land_intervals - 1) {
      throw std::invalid_argument("mesh: skirt_land_intervals = " + std::to_string(n_skirt) +
                                  ", need <= " + std::to_string(land_intervals - 1) +
                                  " (axial_nodes - 3) to leave the head land an interval");
    }
    add_uniform(xi_, 0.0, g0, n_skirt);
    groove_lo_ = static_cast<int>(xi_.size()) - 1;
    xi_.push_back(g1);
    groove_hi_ = groove_lo_ + 1;
    add_uniform(xi_, g1, L, land_intervals - n_skirt);
    flow_section_ = groove_hi_;
  } else {
    if (intervals < 2) {
      throw std::invalid_argument("mesh: axial_nodes = " + std::to_string(mesh.axial_nodes) +
                                  ", need >= 3");
    }
    add_uniform(xi_, 0.0, L, intervals);
    flow_section_ = (intervals - 1) / 2;
  }
  const int nx = static_cast<int>(xi_.size());
  axial_extent_.assign(static_cast<size_t>(nx), 0.0);
  for (int i = 0; i < nx; ++i) {
    const double lo = i > 0 ? 0.5 * (xi_[i - 1] + xi_[i]) : 0.0;
    const double hi = i + 1 < nx ? 0.5 * (xi_[i] + xi_[i + 1]) : L;
    axial_extent_[static_cast<size_t>(i)] = hi - lo;
  }

  // Circumferential patches on the half domain.
  const int nc = mesh.circumferential_nodes;
  const double pi = std::numbers::pi;
  const bool full = model.patches == PatchLayout::single_patch ||
                    std::abs(model.patch_half_angle_rad - 0.5 * pi) < 1e-12;
  if (full) {
    patches_.push_back({0, 2 * nc - 1, true, true, 0.0, pi / (2.0 * (nc - 1))});
  } else {
    const double tp = model.patch_half_angle_rad;
    if (!(tp > 0.0 && tp < 0.5 * pi)) {
      throw std::invalid_argument("mesh: patch half angle must lie in (0, 90] deg");
    }
    patches_.push_back({0, nc, true, false, 0.0, tp / (nc - 1)});
    patches_.push_back({nx * nc, nc, false, true, pi - tp, tp / (nc - 1)});
  }

  const double head_ramp_start = has_groove() ? xi_[static_cast<size_t>(groove_hi_)] : 0.0;
  for (size_t p = 0; p < patches_.size(); ++p) {
    const Patch& patch = patches_[p];
    for (int i = 0; i < nx; ++i) {
      const double xi = xi_[static_cast<size_t>(i)];
      const bool in_groove = has_groove() && (i == groove_lo_ || i == groove_hi_);
      double land_len = axial_extent_[static_cast<size_t>(i)];
      double groove_len = 0.0;
      if (has_groove() && i == groove_lo_) {
        groove_len = 0.5 * (xi_[i + 1] - xi_[i]);
        land_len -= groove_len;
      } else if (has_groove() && i == groove_hi_) {
        groove_len = 0.5 * (xi_[i] - xi_[i - 1]);
        land_len -= groove_len;
      }
      for (int j = 0; j < patch.n_theta; ++j) {
        const double th = patch.theta0_rad + j * patch.dtheta_rad;
        const double dth = theta_extent(static_cast<int>(p), j);
        node_xi_.push_back(xi);
        theta_.push_back(th);
        cos_theta_.push_back(std::cos(th));
        land_area_.push_back(land_len * radius_ * dth);
        groove_area_.push_back(groove_len * radius_ * dth);
        const bool edge = (j == 0 && !patch.low_edge_is_symmetry) ||
                          (j == patch.n_theta - 1 && !patch.high_edge_is_symmetry);
        bool dir = false;
        double frac = 0.0;
        if (i == 0) {
          dir = true;
        } else if (i == nx - 1) {
          dir = true;
          frac = 1.0;
        } else if (in_groove) {
          dir = true;
        } else if (edge) {
          dir = true;
          if (model.patch_edge == PatchEdgeCondition::linear_head_land && xi > head_ramp_start) {
            frac = (xi - head_ramp_start) / (L - head_ramp_start);
          }
        }
        dirichlet_.push_back(dir);
        dirichlet_fraction_.push_back(frac);
      }
    }
  }
}

double PistonMesh::theta_extent(int patch, int j) const {
  const Patch& p = patches_[static_cast<size_t>(patch)];
  const double full = p.dtheta_rad;
  return (j == 0 || j == p.n_theta - 1) ? 0.5 * full : full;
}

}  // namespace pistonopt
