# The benchmarks (README.md here says what each measures and how to run it):
# chromatag-bench-gen, chromatag-bench-detect, chromatag-bench-robustness,
# chromatag-bench-false, chromatag-bench-calibrate, chromatag-bench-pose and
# chromatag-bench-track.
# Included from the top level with add_subdirectory(bench).

# chromatag-bench-gen: chromatag-gen's speed against a plain OpenCV aruco loop,
# and its peak memory against the number of pages.

# The top level asks only for core, imgproc and imgcodecs; the baseline
# needs aruco (libopencv-contrib-dev on Debian).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs aruco)

add_executable(chromatag-bench-gen gen_bench.cpp)
target_compile_features(chromatag-bench-gen PRIVATE cxx_std_20)
target_include_directories(chromatag-bench-gen SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(chromatag-bench-gen PRIVATE ${OpenCV_LIBS})
if(DEFINED CHROMATAG_WARNINGS)
  target_compile_options(chromatag-bench-gen PRIVATE ${CHROMATAG_WARNINGS})
endif()

# The default generator is the one this build makes (--gen overrides it);
# the path alone does not make the bench depend on it, hence add_dependencies.
target_compile_definitions(chromatag-bench-gen PRIVATE
  CHROMATAG_GEN_PATH="$<TARGET_FILE:chromatag-gen>")
add_dependencies(chromatag-bench-gen chromatag-gen)

# chromatag-bench-detect: the detector against libapriltag on real scenes.
add_executable(chromatag-bench-detect detect_bench.cpp)
target_link_libraries(chromatag-bench-detect PRIVATE chromatag-internal)
target_include_directories(chromatag-bench-detect PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(chromatag-bench-detect PRIVATE ${CHROMATAG_WARNINGS})

# chromatag-bench-robustness: both systems through the same simulated captures.
add_executable(chromatag-bench-robustness robustness_bench.cpp)
target_link_libraries(chromatag-bench-robustness PRIVATE chromatag-internal)
target_compile_options(chromatag-bench-robustness PRIVATE ${CHROMATAG_WARNINGS})

# chromatag-bench-false: both systems on the photographs without tags.
add_executable(chromatag-bench-false false_bench.cpp)
target_link_libraries(chromatag-bench-false PRIVATE chromatag-internal)
target_compile_options(chromatag-bench-false PRIVATE ${CHROMATAG_WARNINGS})

# chromatag-bench-calibrate: a camera calibrated from a ChromaTag board and
# from a ChArUco board of the same size, through the same simulated views.
add_executable(chromatag-bench-calibrate calib_bench.cpp)
target_link_libraries(chromatag-bench-calibrate PRIVATE chromatag-internal ${OpenCV_LIBS})
target_include_directories(chromatag-bench-calibrate SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(chromatag-bench-calibrate PRIVATE ${CHROMATAG_WARNINGS})

# chromatag-bench-pose: per-tag pose accuracy of ChromaTag, AprilTag
# (libapriltag's corners, and refitted) and ArUco on the same simulated views.
add_executable(chromatag-bench-pose pose_bench.cpp)
target_link_libraries(chromatag-bench-pose PRIVATE chromatag-internal ${OpenCV_LIBS})
target_include_directories(chromatag-bench-pose SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(chromatag-bench-pose PRIVATE ${CHROMATAG_WARNINGS})

# chromatag-bench-track: the Tracker against the whole-frame search on simulated video.
add_executable(chromatag-bench-track track_bench.cpp)
target_link_libraries(chromatag-bench-track PRIVATE chromatag-internal)
target_compile_options(chromatag-bench-track PRIVATE ${CHROMATAG_WARNINGS})
