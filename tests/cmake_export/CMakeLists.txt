# A program outside the cliffhop tree, built against the installed package only.
cmake_minimum_required(VERSION 3.22)
project(cliffhop_consumer LANGUAGES CXX)
find_package(cliffhop 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE cliffhop::cliffhop)
