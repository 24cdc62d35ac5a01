# A program outside covey's tree that runs an exported team: find_package(covey) on an installed
# covey (cmake --install BUILD --prefix P; then -DCMAKE_PREFIX_PATH=P here). docs/deploy.md.
cmake_minimum_required(VERSION 3.25)
project(covey_deploy_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)

find_package(covey 0.1 REQUIRED)
add_executable(deploy deploy.cpp)
target_link_libraries(deploy PRIVATE covey::policy covey::envs)
