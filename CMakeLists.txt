cmake_minimum_required(VERSION 3.18)
project(sphstudy LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# Eigen comes from the cmeel-eigen build requirement; its CMake package sits in the
# cmeel.prefix folder next to the `cmeel` module of the (isolated) build environment.
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c
          "import cmeel, pathlib; print(pathlib.Path(cmeel.__file__).resolve().parents[1] / 'cmeel.prefix')"
  OUTPUT_VARIABLE SPHSTUDY_CMEEL_PREFIX
  OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET)
if(SPHSTUDY_CMEEL_PREFIX)
  list(APPEND CMAKE_PREFIX_PATH "${SPHSTUDY_CMEEL_PREFIX}")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)

add_subdirectory(cpp)

# The campaign's snakemake workflow ships inside the package, so that `sphstudy campaign` works
# from a plain (non-editable) install too; a checkout's ./workflow is preferred when present.
install(DIRECTORY workflow/ DESTINATION sphstudy/workflow)
