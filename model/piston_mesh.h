// The structured finite-volume grid of the lubricated patches (docs/model.md section 1).
//
// Axial coordinate xi in [0, L] from the skirt end; circumferential angle theta
// from the thrust-side generatrix. Only the half domain theta in [0, pi] is
// meshed (the problem is symmetric about the x-z plane); integrals over the
// whole piston are twice the half-domain sums.
//
// Axial grid: nodes exactly on xi = 0, on both groove edges and on xi = L, uniform
// spacing inside each land. How many intervals each land gets depends on the
// grid only (MeshOptions), never on the geometry: a design change stretches the
// intervals and never moves a node from one land to the other, so every result
// is continuous in every geometric input. The groove itself is one interval: its nodes are
// Dirichlet p = 0 and it carries neither load nor contact; its shear is
// integrated with the film plus the groove depth over its area.
//
// Circumferential grid: double patch = thrust patch [0, theta_p] and anti-thrust
// patch [pi - theta_p, pi], `circumferential_nodes` each; single patch = [0, pi]
// with 2 (circumferential_nodes - 1) intervals. A double patch with
// theta_p = 90 deg covers the whole half circumference and is merged into the
// single patch (no edge condition at theta = 90 deg).
//
// Boundary conditions (gauge pressure): p = 0 at xi = 0 and in the groove,
// p = p_head at xi = L, dp/dtheta = 0 on the symmetry lines theta = 0 and pi; on
// the circumferential patch edges p = 0 on the skirt-side land and, on the head
// land, a linear rise from 0 at the groove's head-side edge (or the skirt end when
// there is no groove) to p_head at the head; or p = 0 on the whole edge (ambient).
// Every Dirichlet value is `dirichlet_fraction * p_head`.
#pragma once

#include <vector>

#include "model/piston_options.h"

namespace pistonopt {

struct MeshOptions {
  int axial_nodes = 33;            // whole length, groove edges included
  int circumferential_nodes = 21;  // per patch
  // Number of axial intervals on the skirt-side land; 0 = half of the land
  // intervals (default_skirt_land_intervals), whatever the land lengths.
  int skirt_land_intervals = 0;
};

// The skirt land's share of `land_intervals` (axial intervals minus the groove's)
// when MeshOptions::skirt_land_intervals = 0: half, the odd one to the skirt land.
int default_skirt_land_intervals(int land_intervals);

class PistonMesh {
 public:
  PistonMesh(const PistonGeometry& piston, const GrooveGeometry& groove, const ModelOptions& model,
             const MeshOptions& mesh);

  struct Patch {
    int first_node = 0;                 // index of node (i = 0, j = 0) in the node arrays
    int n_theta = 0;                    // circumferential nodes of the patch
    bool low_edge_is_symmetry = true;   // theta_j=0 is a symmetry line (else Dirichlet edge)
    bool high_edge_is_symmetry = true;  // theta_j=n-1 is a symmetry line
    double theta0_rad = 0.0;
    double dtheta_rad = 0.0;
  };

  // Node index of axial i, circumferential j in patch p.
  int node(int patch, int i, int j) const {
    return patches_[static_cast<size_t>(patch)].first_node +
           i * patches_[static_cast<size_t>(patch)].n_theta + j;
  }

  int axial_count() const { return static_cast<int>(xi_.size()); }
  int node_count() const { return static_cast<int>(theta_.size()); }
  const std::vector<Patch>& patches() const { return patches_; }
  const std::vector<double>& xi() const { return xi_; }  // axial node positions [m]

  // Per node (all patches, half domain):
  const std::vector<double>& node_xi() const { return node_xi_; }  // [m]
  const std::vector<double>& theta() const { return theta_; }      // [rad]
  const std::vector<double>& cos_theta() const { return cos_theta_; }
  const std::vector<double>& land_area() const {
    return land_area_;
  }  // control-volume area on the land [m^2]
  const std::vector<double>& groove_area() const {
    return groove_area_;
  }  // part inside the groove [m^2]
  const std::vector<bool>& is_dirichlet() const { return dirichlet_; }
  const std::vector<double>& dirichlet_fraction() const { return dirichlet_fraction_; }

  // Axial control-volume extent [m] and circumferential one [rad] of a node.
  double axial_extent(int i) const { return axial_extent_[static_cast<size_t>(i)]; }
  double theta_extent(int patch, int j) const;

  double radius_m() const { return radius_; }
  double length_m() const { return length_; }
  bool has_groove() const { return groove_lo_ >= 0; }
  int groove_low_index() const {
    return groove_lo_;
  }  // axial index of the skirt-side edge, -1 without groove
  int groove_high_index() const { return groove_hi_; }  // head-side edge
  double groove_depth_m() const { return groove_depth_; }
  // Axial index of the face (i, i+1) across which the head-land flow is reported:
  // the first face of the head land, or the middle face without a groove.
  int flow_section_index() const { return flow_section_; }

 private:
  std::vector<double> xi_, axial_extent_;
  std::vector<Patch> patches_;
  std::vector<double> node_xi_, theta_, cos_theta_, land_area_, groove_area_, dirichlet_fraction_;
  std::vector<bool> dirichlet_;
  double radius_ = 0.0, length_ = 0.0, groove_depth_ = 0.0;
  int groove_lo_ = -1, groove_hi_ = -1, flow_section_ = 0;
};

}  // namespace pistonopt
