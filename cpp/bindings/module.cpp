// The private extension module sphstudy._core; each area binds itself in its own file.
#include <pybind11/pybind11.h>
#include <omp.h>

namespace py = pybind11;

void bind_particles(py::module_& m);
void bind_solver(py::module_& m);
namespace sphcore { int simd_bits(); }

PYBIND11_MODULE(_core, m) {
  m.doc() = "sphstudy's compiled SPH core (private: use the sphstudy package)";
  m.def("set_num_threads", [](int n) {
    if (n < 1) throw py::value_error("threads must be >= 1, got " + std::to_string(n));
    omp_set_num_threads(n);
  }, py::arg("n"), "Number of OpenMP threads for every later call (process-wide).");
  m.def("get_max_threads", &omp_get_max_threads);
  m.def("simd_bits", &sphcore::simd_bits,
        "Vector width of the pair loops in bits (512: AVX-512, 256: AVX2, 0: scalar loops).");
  bind_particles(m);
  bind_solver(m);
}
