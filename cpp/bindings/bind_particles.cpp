// Kernels and the particle-kind constants, exposed for tests and scene building.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "sphcore/kernels.hpp"
#include "sphcore/types.hpp"

namespace py = pybind11;
using namespace sphcore;

namespace {
template <class K>
py::array_t<double> apply(const K& k, py::array_t<double, py::array::c_style> r, bool gradient) {
  auto out = py::array_t<double>(r.request().shape);
  const double* in = r.data();
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < r.size(); ++i) o[i] = gradient ? k.dW_over_r(in[i]) : k.W(in[i]);
  return out;
}
}  // namespace

void bind_particles(py::module_& m) {
  py::enum_<Kind>(m, "Kind", "What a particle is")
      .value("FLUID", Kind::Fluid)
      .value("WALL", Kind::Wall)
      .value("SLIP_WALL", Kind::SlipWall)
      .value("INFLOW", Kind::Inflow)
      .value("OUTFLOW", Kind::Outflow);
  py::enum_<KernelKind>(m, "KernelKind")
      .value("QUINTIC", KernelKind::Quintic)
      .value("WENDLAND_C2", KernelKind::WendlandC2);

  m.def("kernel_values", [](KernelKind kind, double support, py::array_t<double, py::array::c_style> r,
                            bool gradient) {
    if (kind == KernelKind::Quintic) return apply(QuinticSpline(support), r, gradient);
    return apply(WendlandC2(support), r, gradient);
  }, py::arg("kind"), py::arg("support"), py::arg("r").noconvert(), py::arg("gradient") = false,
        "W(r), or (1/r) dW/dr with gradient=True, of a 2D kernel of the given support radius.");
}
