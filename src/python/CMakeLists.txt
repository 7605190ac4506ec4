# The Python module `chromatag`: the library's detector, generator,
# verifier, boards, pose, calibration and simulated views, bound with
# pybind11 (docs/python.md).

# Debian's python3 unless told otherwise: its numpy and pytest are the ones
# apt installs, and lib/python3/dist-packages is where it looks under a
# prefix. -DPython3_EXECUTABLE=... (or an active virtualenv) picks another.
if(NOT DEFINED Python3_EXECUTABLE AND NOT DEFINED ENV{VIRTUAL_ENV} AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

set(CHROMATAG_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE PATH
    "Where the Python module is installed, relative to the prefix")

# NO_EXTRAS: no LTO (the library it links has none) and no strip step.
pybind11_add_module(chromatag_python NO_EXTRAS
  module.cpp
  arrays.cpp
  board.cpp
  calibrate.cpp
  camera.cpp
  detect.cpp
  frames.cpp
  generate.cpp
  simulate.cpp
  verify.cpp
)
set_target_properties(chromatag_python PROPERTIES
  OUTPUT_NAME chromatag
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_compile_options(chromatag_python PRIVATE ${CHROMATAG_WARNINGS})
target_link_libraries(chromatag_python PRIVATE chromatag)

# Installed, a shared libchromatag is found from the module's own folder.
include(GNUInstallDirs)
file(RELATIVE_PATH _chromatag_py_to_lib
     /prefix/${CHROMATAG_PYTHON_INSTALL_DIR} /prefix/${CMAKE_INSTALL_LIBDIR})
set_target_properties(chromatag_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_chromatag_py_to_lib}")
install(TARGETS chromatag_python LIBRARY DESTINATION ${CHROMATAG_PYTHON_INSTALL_DIR})

if(BUILD_TESTING OR CHROMATAG_TESTS)
  # The tests compare the module with the programs on the same inputs.
  add_test(NAME python
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/tests/python)
  set_tests_properties(python PROPERTIES
    LABELS python
    TIMEOUT 900
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;CHROMATAG_SOURCE_DIR=${CMAKE_SOURCE_DIR};CHROMATAG_DETECT=$<TARGET_FILE:chromatag-detect>;CHROMATAG_GEN=$<TARGET_FILE:chromatag-gen>;CHROMATAG_VERIFY=$<TARGET_FILE:chromatag-verify>;CHROMATAG_CALIBRATE=$<TARGET_FILE:chromatag-calibrate>")
endif()
