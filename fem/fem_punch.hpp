#pragma once
// The load-stepping driver of the finite-element cross-check: a rigid flat punch (smooth or
// rough) or a pre-embedded rigid cone (mesh.cone_half_angle > 0; its face smooth, rough, or with
// Coulomb wall friction tan(delta) in full sliding) pushed by prescribed displacement into an
// elasto-plastic Mohr-Coulomb half-space under surcharge and self-weight, plane strain (strip or
// wedge, half model) or axial symmetry (circle or cone).
// Each increment is solved by PETSc SNES (Newton with line search); the linear solver is chosen
// by run-time options under the prefix "fem_" (default: direct LU, MUMPS on several processes).
// The same run on several MPI processes assembles each process's share of the elements and
// gives the same load-displacement curve. PETSc must be initialised by the caller.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "fem/fem_mesh.hpp"
#include "fem/fem_assembly.hpp"

namespace granpen::fem {

struct PunchProblem {
  mesh::FemMeshSpec mesh;
  Symmetry symmetry = Symmetry::kAxisymmetric;
  MohrCoulomb material;
  bool rough = false;          // rough: no slip on the intruder surface (full adhesion)
  // Cone face, when not rough: Coulomb friction in full sliding, tangential force = wall_friction
  // x normal force at every face node, opposing the soil's slip up the face relative to the
  // descending cone (the slip-line wall law); 0 is the smooth face. Checked afterwards
  // (ContactCheck).
  double wall_friction = 0.0;
  double surcharge = 0.0;      // q [Pa]
  double unit_weight = 0.0;    // gamma [N/m^3]
  double k0 = -1.0;            // K0; negative: 1 - sin(phi) (Jaky)
  double displacement = 0.0;   // final punch settlement [m]
  int increments = 20;         // nominal number of equal increments
  int quadrature = 6;          // Gauss points per element: 3 or 6
  int max_cuts = 8;            // halvings of a failed increment before giving up
  double plateau_tolerance = 1e-3;  // relative force rise per nominal increment: a plateau
  int plateau_increments = 2;       // consecutive such increments that end the run
  std::string options_prefix = "fem_";
};

/// Checks ranges; throws InputError naming the parameter.
void validate(const PunchProblem& p);

struct IncrementRecord {
  int index = 0;
  double displacement = 0.0;  // settlement [m]
  double force = 0.0;         // punch force [N] (strip: per unit length of the half model) 
  double pressure = 0.0;      // average pressure under the punch [Pa]
  int newton_iterations = 0;
  int linear_iterations = 0;
  int cuts = 0;               // halvings needed before this increment converged
  std::size_t plastic_points = 0;
  double seconds = 0.0;
};

/// The contact on the cone face at the last increment (flat intruders: all zero). Nodal contact
/// forces F = f_int - f_ext of the face nodes, split into the normal N (compression > 0) and the
/// tangential T (on the soil, down the face towards the tip > 0); slip = tangential displacement
/// of the soil relative to the cone (up the face > 0).
struct ContactCheck {
  std::size_t face_nodes = 0;
  std::size_t tension_nodes = 0;       // N < 0: the bilateral contact holds the soil (separation)
  std::size_t reverse_slip_nodes = 0;  // slip < 0: sliding against the assumed direction
  double normal_force = 0.0;           // sum of N [N]
  double tangential_force = 0.0;       // sum of T [N]; = wall_friction x normal_force when sliding
};

/// Nodal fields (element averages of the Gauss-point values, averaged at the nodes).
struct NodalFields {
  std::vector<double> u_r, u_z;
  std::vector<double> sigma_rr, sigma_zz, sigma_tt, sigma_rz;
  std::vector<double> plastic_strain;  // equivalent
  std::vector<double> plastic;         // fraction of the adjacent Gauss points that yielded
  // Equivalent plastic strain increment of the last increment x a / (its settlement increment):
  // the plastic strain rate of the collapse mechanism per unit settlement / a (0 in rigid zones).
  std::vector<double> plastic_rate;
};

struct PunchResult {
  std::vector<IncrementRecord> curve;  // the initial state (index 0) first
  double limit_pressure = 0.0;  // pressure at the last increment [Pa]
  double limit_force = 0.0;
  bool plateau = false;         // the plateau criterion was met before the final displacement
  std::size_t nodes = 0, elements = 0, dofs = 0;
  double min_edge = 0.0;
  int processes = 1;
  int newton_iterations = 0;
  double seconds = 0.0;
  std::string failure;           // why the run stopped early (an increment failed), else empty
  std::string linear_solver;    // KSP/PC types and the factor package
  ContactCheck contact;         // cone face (zero for a flat intruder)
  mesh::FemMesh mesh;           // the mesh (every process has it)
  NodalFields fields;           // filled on rank 0
};

/// Runs the analysis; `progress` (may be empty) is called on rank 0 after each increment.
/// An increment that fails after max_cuts halvings ends the run: the curve up to it is returned
/// with `failure` set. Throws ComputeError if PETSc reports an error.
PunchResult run_punch(const PunchProblem& problem,
                      const std::function<void(const IncrementRecord&)>& progress);

/// The rigid (non-flowing) zone under a cone or punch on the axis: the depth below the tip
/// (flat: below the base) down to which every axis node has plastic_rate <= threshold, and the
/// half-angle atan(a / depth of that point below the surface) of the cone through the edge
/// (a, 0) with that apex (compare with the slip-line beta = pi/4 - phi/2). Axial symmetry or
/// plane strain alike; needs result.fields (rank 0).
struct StagnantZone {
  double tip_depth = 0.0;   // depth of the intruder tip below the surface [m]
  double apex_depth = 0.0;  // depth of the last non-flowing axis point below the surface [m]
  double half_angle = 0.0;  // atan(a / apex_depth) [rad]
  double threshold = 0.0;
};
StagnantZone stagnant_zone(const PunchProblem& problem, const PunchResult& result,
                           double threshold = 0.05);

}  // namespace granpen::fem
