cmake_minimum_required(VERSION 3.22)
project(chromatag VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "Colour fiducial markers carrying two AprilTag codes on the a* and b* axes")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(CHROMATAG_WERROR "Treat compiler warnings as errors" OFF)
option(CHROMATAG_TESTS "Build the test suite" ON)
option(CHROMATAG_BENCH "Build the benchmarks" OFF)
option(BUILD_SHARED_LIBS "Build libchromatag as a shared library (OFF: static)" ON)
option(CHROMATAG_SANITIZE "Build everything with AddressSanitizer and UBSan; with clang, the fuzz targets too" OFF)

# Sanitizers for every object, the library's included: a report ends the
# run (no recovery), so a test sees it as a failure. With clang the objects
# also carry libFuzzer's coverage hooks, and tests/fuzz/ is built.
set(CHROMATAG_FUZZ OFF)
if(CHROMATAG_SANITIZE)
  set(CHROMATAG_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${CHROMATAG_SANITIZERS})
  add_link_options(${CHROMATAG_SANITIZERS})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_compile_options(-fsanitize=fuzzer-no-link)
    set(CHROMATAG_FUZZ ON)
  else()
    message(STATUS "CHROMATAG_SANITIZE: the fuzz targets need clang (CMAKE_CXX_COMPILER=clang++)")
  endif()
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(apriltag REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
pkg_check_modules(LCMS2 REQUIRED IMPORTED_TARGET lcms2)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-pdf cairo-svg)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(QPDF REQUIRED IMPORTED_TARGET libqpdf)
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0)
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)

# qpdf before 11.4 cannot be compiled by clang in C++20: a header in front
# of every file skips its JSON.hh (cmake/qpdf_clang_cxx20.hpp says why).
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND QPDF_VERSION VERSION_LESS 11.4)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-include${CMAKE_CURRENT_SOURCE_DIR}/cmake/qpdf_clang_cxx20.hpp>)
endif()

set(CHROMATAG_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports std::string concatenation at -O3 as overlapping memcpy
  # (GCC bug 105329): a false positive in the standard library.
  list(APPEND CHROMATAG_WARNINGS -Wno-restrict)
endif()
if(CHROMATAG_WERROR)
  list(APPEND CHROMATAG_WARNINGS -Werror)
endif()

configure_file(include/chromatag/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/chromatag/version.hpp @ONLY)

# The toolkit: one library, one folder per stage. Its objects are compiled
# once, with every symbol hidden but the public API's (CHROMATAG_EXPORT,
# chromatag/export.hpp), into the installed library and into an internal
# static one for the tests, benchmarks and fuzz targets, which also call
# what src/ keeps to itself.
set(CHROMATAG_SOURCES
  src/io/data_dir.cpp
  src/io/filestorage_text.cpp
  src/io/read_text.cpp
  src/tags/family.cpp
  src/tags/chroma_family.cpp
  src/tags/spec.cpp
  src/tags/compose.cpp
  src/tags/mode.cpp
  src/colour/profile.cpp
  src/colour/camera_view.cpp
  src/colour/palette.cpp
  src/layout/units.cpp
  src/layout/sheet.cpp
  src/layout/request.cpp
  src/layout/manifest.cpp
  src/layout/manifest_read.cpp
  src/layout/board.cpp
  src/layout/board_io.cpp
  src/layout/board_sheet.cpp
  src/render/scene.cpp
  src/render/cairo_scene.cpp
  src/render/raster.cpp
  src/render/png.cpp
  src/render/svg.cpp
  src/render/pdf.cpp
  src/render/writer.cpp
  src/render/chart.cpp
  src/detect/channels.cpp
  src/detect/decode.cpp
  src/detect/pose.cpp
  src/detect/refine.cpp
  src/detect/regions.cpp
  src/detect/options.cpp
  src/detect/search.cpp
  src/detect/passes.cpp
  src/detect/accept.cpp
  src/detect/detector.cpp
  src/detect/frames.cpp
  src/detect/track.cpp
  src/detect/image_size.cpp
  src/calibrate/board_pose.cpp
  src/calibrate/calibrate.cpp
  src/calibrate/camera_file.cpp
  src/calibrate/tag_sizes.cpp
  src/simulate/colour.cpp
  src/simulate/geometry.cpp
  src/simulate/sensor.cpp
  src/simulate/capture.cpp
  src/simulate/presets.cpp
  src/simulate/view.cpp
  src/verify/check.cpp
  src/verify/read.cpp
  src/verify/open.cpp
  src/verify/png_file.cpp
  src/verify/svg_file.cpp
  src/verify/svg_markup.cpp
  src/verify/pdf_file.cpp
  src/verify/page_check.cpp
  src/verify/cells.cpp
  src/verify/annotate.cpp
  src/verify/verify.cpp
  src/verify/set.cpp
  src/verify/board_check.cpp
  src/verify/report.cpp
  src/io/atomic.cpp
  src/io/cancel.cpp
  src/io/process.cpp
  src/io/temp_folder.cpp
  src/io/workers.cpp
)
add_library(chromatag-objects OBJECT ${CHROMATAG_SOURCES})
set_target_properties(chromatag-objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
include(GenerateExportHeader)
generate_export_header(chromatag-objects BASE_NAME CHROMATAG
  EXPORT_FILE_NAME ${CMAKE_CURRENT_BINARY_DIR}/generated/chromatag/export.hpp)
target_include_directories(chromatag-objects
  PUBLIC  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/generated
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(chromatag-objects PRIVATE ${CHROMATAG_WARNINGS})
# Data (src/io/data_dir.cpp): the source tree's for a build-tree run, else
# the install's, found from the library's or the program's own folder.
file(RELATIVE_PATH CHROMATAG_LIB_TO_DATA "/p/${CMAKE_INSTALL_LIBDIR}" "/p/${CMAKE_INSTALL_DATADIR}/chromatag")
file(RELATIVE_PATH CHROMATAG_BIN_TO_DATA "/p/${CMAKE_INSTALL_BINDIR}" "/p/${CMAKE_INSTALL_DATADIR}/chromatag")
set_property(SOURCE src/io/data_dir.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  CHROMATAG_SOURCE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  CHROMATAG_LIB_TO_DATA="${CHROMATAG_LIB_TO_DATA}"
  CHROMATAG_BIN_TO_DATA="${CHROMATAG_BIN_TO_DATA}")
set(CHROMATAG_PRIVATE_DEPS apriltag::apriltag PkgConfig::LCMS2 PkgConfig::CAIRO PkgConfig::PNG
    PkgConfig::QPDF PkgConfig::RSVG PkgConfig::ZLIB nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})
target_link_libraries(chromatag-objects PUBLIC ${OpenCV_LIBS} PRIVATE ${CHROMATAG_PRIVATE_DEPS})
target_include_directories(chromatag-objects SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

add_library(chromatag $<TARGET_OBJECTS:chromatag-objects>)
add_library(ChromaTag::chromatag ALIAS chromatag)
# While the major version is 0 a minor release may change the ABI: the
# SONAME carries both (libchromatag.so.0.2).
set_target_properties(chromatag PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(chromatag
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
          $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(chromatag PUBLIC ${OpenCV_LIBS} PRIVATE ${CHROMATAG_PRIVATE_DEPS})
target_include_directories(chromatag SYSTEM PUBLIC $<BUILD_INTERFACE:${OpenCV_INCLUDE_DIRS}>)
if(NOT BUILD_SHARED_LIBS)
  target_compile_definitions(chromatag PUBLIC CHROMATAG_STATIC_DEFINE)
endif()

# The same objects with src/'s headers and every dependency in reach: not
# installed, and not an API.
add_library(chromatag-internal STATIC $<TARGET_OBJECTS:chromatag-objects>)
target_include_directories(chromatag-internal PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(chromatag-internal PUBLIC ${OpenCV_LIBS} ${CHROMATAG_PRIVATE_DEPS})
target_include_directories(chromatag-internal SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Command-line programs: thin layers over the library.
foreach(tool gen detect verify calibrate)
  add_executable(chromatag-${tool} src/cli/${tool}.cpp src/cli/common.cpp)
  target_include_directories(chromatag-${tool} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(chromatag-${tool} PRIVATE ${CHROMATAG_WARNINGS})
  target_link_libraries(chromatag-${tool} PRIVATE chromatag nlohmann_json::nlohmann_json)
  target_link_libraries(chromatag-${tool} PRIVATE CLI11::CLI11)
endforeach()

# Install: programs, library, headers, data, and the CMake and pkg-config
# files that find them (docs/library.md). Relocatable: the programs find
# the library, and both the data, relative to where they are installed.
file(RELATIVE_PATH CHROMATAG_BIN_TO_LIB "/p/${CMAKE_INSTALL_BINDIR}" "/p/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(chromatag-gen chromatag-detect chromatag-verify chromatag-calibrate PROPERTIES INSTALL_RPATH "$ORIGIN/${CHROMATAG_BIN_TO_LIB}")
install(TARGETS chromatag-gen chromatag-detect chromatag-verify chromatag-calibrate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS chromatag EXPORT ChromaTagTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/chromatag DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/chromatag/version.hpp ${CMAKE_CURRENT_BINARY_DIR}/generated/chromatag/export.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/chromatag)
install(DIRECTORY families/ DESTINATION ${CMAKE_INSTALL_DATADIR}/chromatag/families FILES_MATCHING PATTERN "*.json")
install(DIRECTORY profiles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/chromatag/profiles FILES_MATCHING PATTERN "*.json" PATTERN "*.md")

set(CHROMATAG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ChromaTag)
install(EXPORT ChromaTagTargets NAMESPACE ChromaTag:: DESTINATION ${CHROMATAG_CMAKE_DIR})
if(BUILD_SHARED_LIBS)
  set(CHROMATAG_STATIC OFF)
else()
  set(CHROMATAG_STATIC ON)
endif()
configure_package_config_file(cmake/ChromaTagConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/ChromaTagConfig.cmake
  INSTALL_DESTINATION ${CHROMATAG_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ChromaTagConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ChromaTagConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ChromaTagConfigVersion.cmake
  DESTINATION ${CHROMATAG_CMAKE_DIR})
# pkg-config: the prefix is found from the .pc file's own folder.
file(RELATIVE_PATH CHROMATAG_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
string(REGEX REPLACE "/$" "" CHROMATAG_PC_TO_PREFIX "${CHROMATAG_PC_TO_PREFIX}")
configure_file(cmake/chromatag.pc.in ${CMAKE_CURRENT_BINARY_DIR}/chromatag.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/chromatag.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(CHROMATAG_BENCH)
  add_subdirectory(bench)
endif()

if(CHROMATAG_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

option(CHROMATAG_PYTHON "Build the Python module (pybind11)" OFF)
if(CHROMATAG_PYTHON)
  add_subdirectory(src/python)
endif()
