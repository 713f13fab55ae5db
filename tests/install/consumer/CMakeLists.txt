# A project of its own that uses the installed ecgtwin libraries through
# find_package(ecgtwin), as another project would (tests/install/install_check.py).
cmake_minimum_required(VERSION 3.22)
project(ecgtwin_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ecgtwin 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE ecgtwin::core ecgtwin::io ecgtwin::geometry ecgtwin::analysis)
