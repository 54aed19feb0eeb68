# The Python module of the agility model (issue 35): `import cmgatlas; cmgatlas.AgilityModel("agility.h5")`, built
# into ${build}/python/ for the system Python with Debian's pybind11-dev and python3-dev (scripts/setup.sh puts that
# folder on the system Python's path with a .pth file).

# The system interpreter: the first python3 on PATH may be another one (pyenv) without numpy or headers.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python that the cmgatlas module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

# The library's few sources, compiled again here as position-independent code for the shared module: the project's
# static libraries are not PIC (turning PIC on for them would rebuild everything), and this is all the model needs.
# HDF5 as src/ finds it (pkg-config; the imported target is per directory, the hdf5_hl library a cache entry).
set(src_dir ${PROJECT_SOURCE_DIR}/src)
add_library(cmgatlas_agility_pic OBJECT
  ${src_dir}/agility/agility_file.cpp
  ${src_dir}/agility/agility_model.cpp
  ${src_dir}/cmg/attitude.cpp
  ${src_dir}/io/atomic_file.cpp
  ${src_dir}/io/csv.cpp
  ${src_dir}/io/text_file.cpp)
set_target_properties(cmgatlas_agility_pic PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(cmgatlas_agility_pic PUBLIC ${src_dir})
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
target_link_libraries(cmgatlas_agility_pic PUBLIC Eigen3::Eigen ${HDF5_HL_LIBRARY} PkgConfig::HDF5)

# The module file is cmgatlas.cpython-*.so (the target's name is taken by the CLI). No link-time optimisation (which
# pybind11 adds unless told): the time is spent in the library's objects, which are not LTO objects.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(cmgatlas_python cmgatlas_module.cpp)
target_link_libraries(cmgatlas_python PRIVATE cmgatlas_agility_pic cmgatlas::version)
set_target_properties(cmgatlas_python PROPERTIES
  OUTPUT_NAME cmgatlas LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
