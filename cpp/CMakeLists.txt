# sphcore: the SPH solver as a plain C++ library (no Python); _core: its pybind11 module.
add_library(sphcore STATIC
  src/particles.cpp
  src/neighbor_search.cpp
  src/solver.cpp
  src/open_boundaries.cpp
)
target_include_directories(sphcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sphcore PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
target_compile_options(sphcore PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-O3 -Wall -Wextra -fno-math-errno -fno-trapping-math -fno-signed-zeros -fassociative-math>)
option(SPHSTUDY_NATIVE "Optimise for the building machine (-march=native)" ON)
if(SPHSTUDY_NATIVE)
  target_compile_options(sphcore PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
endif()

pybind11_add_module(_core
  bindings/module.cpp
  bindings/bind_particles.cpp
  bindings/bind_solver.cpp
)
target_link_libraries(_core PRIVATE sphcore)
install(TARGETS _core LIBRARY DESTINATION sphstudy)
