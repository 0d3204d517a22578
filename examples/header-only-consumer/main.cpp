// SPDX-License-Identifier: BSD-3-Clause
// Header-only use: the model templates instantiated for long double, with no libkfb linked.
// Expected: N = 36 and total mass 7 (body 3 × 2 × ρ t = 6, gripper 1); exits 1 otherwise.
#include <cmath>
#include <cstdio>

#include <kfb/fem/gst-model.hpp>

int main() {
  const kfb::GstModelTpl<long double> model;
  const long double mass = model.totalMass();
  std::printf("N = %d, total mass = %.15Lf\n", model.stateDim(), mass);
  return model.stateDim() == 36 && std::fabs(mass - 7.0L) < 1e-12L ? 0 : 1;
}
