# A program that uses an installed wrinkle as a library, as another project would: built by the
# test consumer.install_build_run against a temporary install prefix (tests/consumer/run.sh).
cmake_minimum_required(VERSION 3.25)
project(wrinkle_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(wrinkle 0.1 CONFIG REQUIRED)

add_executable(render-compare main.cpp)
target_link_libraries(render-compare PRIVATE wrinkle::engine)
