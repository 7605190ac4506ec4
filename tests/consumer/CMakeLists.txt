# A project that uses an installed ChromaTag toolkit, as a user's would:
#   cmake -S tests/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.22)
project(chromatag_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ChromaTag 0.2 REQUIRED)
add_executable(detect_sheet detect_sheet.cpp)
target_link_libraries(detect_sheet PRIVATE ChromaTag::chromatag)
