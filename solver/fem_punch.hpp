#pragma once
// The load-stepping driver of the finite-element cross-check: a rigid flat punch (smooth or
// rough) pushed by prescribed displacement into an elasto-plastic Mohr-Coulomb half-space under
// surcharge and self-weight, plane strain (strip, half model) or axial symmetry (circle).
// Each increment is solved by PETSc SNES (Newton with line search); the linear solver is chosen
// by run-time options under the prefix "fem_" (default: direct LU, MUMPS on several processes).
// The same run on several MPI processes assembles each process's share of the elements and
// gives the same load-displacement curve. PETSc must be initialised by the caller.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "mesh/fem_mesh.hpp"
#include "solver/fem_assembly.hpp"

namespace granpen::fem {

struct PunchProblem {
  mesh::FemMeshSpec mesh;
  Symmetry symmetry = Symmetry::kAxisymmetric;
  MohrCoulomb material;
  bool rough = false;          // rough: no radial slip under the punch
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

/// Nodal fields (element averages of the Gauss-point values, averaged at the nodes).
struct NodalFields {
  std::vector<double> u_r, u_z;
  std::vector<double> sigma_rr, sigma_zz, sigma_tt, sigma_rz;
  std::vector<double> plastic_strain;  // equivalent
  std::vector<double> plastic;         // fraction of the adjacent Gauss points that yielded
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
  mesh::FemMesh mesh;           // the mesh (every process has it)
  NodalFields fields;           // filled on rank 0
};

/// Runs the analysis; `progress` (may be empty) is called on rank 0 after each increment.
/// An increment that fails after max_cuts halvings ends the run: the curve up to it is returned
/// with `failure` set. Throws ComputeError if PETSc reports an error.
PunchResult run_punch(const PunchProblem& problem,
                      const std::function<void(const IncrementRecord&)>& progress);

}  // namespace granpen::fem
