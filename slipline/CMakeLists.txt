# granpen::slipline: the method of characteristics for a Mohr-Coulomb layer with cohesion,
# surcharge and weight (plane strain and axisymmetric; punches, cones, the stagnant zone), the
# net's triangulation and its field export (VTU, sampled grid, CSV).
granpen_add_library(slipline
  DEPENDS granpen::core granpen::mesh
)
