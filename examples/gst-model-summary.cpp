// SPDX-License-Identifier: BSD-3-Clause
// Teaches: assembling the GST benchmark model and reading its structure.
//
// Builds the default 3 × 2 mesh (docs/benchmark.md), prints the state dimension N = 36, the total
// mass 7 (checked against ρ·t·Lx·Ly + m_s) and the elastic eigenfrequency range 6.089…/40.587…
//   ./kfb-example-gst-model-summary
#include <cmath>
#include <cstdio>

#include <kfb/fem/gst-model.hpp>
#include <kfb/fem/modal-spectrum.hpp>

int main() {
  kfb::GstParameters parameters;  // every number of the spec, as defaults
  const kfb::GstModel model(parameters);
  const auto spectrum = kfb::ModalSpectrum::compute(model.stiffnessGS(), model.massGS());
  const double expected_mass = parameters.material.density * parameters.mesh.thickness *
                                   parameters.mesh.Lx * parameters.mesh.Ly +
                               parameters.gripper.mass;
  std::printf("N = %d, free nodes = %d, nnz(A) = %ld\n", model.stateDim(), model.numFreeNodes(),
              static_cast<long>(model.A().nonZeros()));
  std::printf("total mass = %.12f (expected %.12f)\n", model.totalMass(), expected_mass);
  std::printf("omega in [%.6f, %.6f], %d rigid modes\n", spectrum.omega_min, spectrum.omega_max,
              spectrum.num_rigid_modes);
  return std::fabs(model.totalMass() - expected_mass) < 1e-12 && spectrum.num_rigid_modes == 2 ? 0
                                                                                               : 1;
}
