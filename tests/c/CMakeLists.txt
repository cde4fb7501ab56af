# The C and C++ tests of the C library, built against an installed sds through find_package
# (tests/test_c.py: cmake -S tests/c -B BUILD -DCMAKE_PREFIX_PATH=PREFIX).
cmake_minimum_required(VERSION 3.16)
project(sds_c_tests C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(sds 0.1 REQUIRED)
find_package(Threads REQUIRED)

add_executable(test_c test_c.c)
target_link_libraries(test_c PRIVATE sds::sds Threads::Threads m)

add_executable(test_cpp test_cpp.cpp)
target_link_libraries(test_cpp PRIVATE sds::sds Threads::Threads)

# the same C program on the static library
add_executable(test_c_static test_c.c)
target_link_libraries(test_c_static PRIVATE sds::sds_static Threads::Threads m)
